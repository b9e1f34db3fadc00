"""FastSLAM 1.0 as a `sensing:` skill: odometry and range–bearing observations in, pose and map out.

Each cycle of `slam.fastslam`:

1. on the first cycle after a reset every particle is put at (start_x, start_y, start_theta)
   without landmarks;
2. the particles are moved by the velocity motion model with (v, omega) over the module's dt,
   the noise drawn from the counter-based generator of `counter_draws` at the current step
   (a non-finite v or omega holds the poses; the step counter advances either way);
3. every observation j with a finite range ≥ 0 and a finite bearing is fused in order: with
   `association` 0 the landmark is ids[j] (a finite whole number in [0, landmarks), others
   ignored), with 1 it is found per particle by maximum likelihood (ids ignored);
4. the outputs, from the normalised weights: the weighted mean pose, the heading by the
   circular mean, N_eff = 1/Σw², and the map — under known association the mean of each
   landmark over the particles that have seen it, weighted and renormalised over them (NaN
   while none has); under unknown association the landmarks of the heaviest particle (the
   first of equal weights) in slot order;
5. resampling: with `resampling` 0 low-variance resampling when N_eff < particles/2, with 1
   the rule of the book's example every cycle (`ListFastSlam.resample_book`).

Params are read every cycle (live tuning), the start pose on the first cycle after a reset.
The filter is `fastslam_lists.ListFastSlam`, plain Python lists with the operations of the
C++ class `ib2c::skills::FastSlamModule` (`ib2c/skills/fastslam.hpp`) in their order, so both
give the same particles and outputs to the last bit; the vector ports are lists in a
generated controller (`numpy_ports` False) and the module imports no numpy. The numpy filter
`fastslam.FastSlam` computes the same step to rounding.

>>> slam = FastSlamSkill({"observations": 1, "particles": 4, "landmarks": 2,
...                       "speed_sigma": 0.0, "turn_rate_sigma": 0.0})
>>> out = [0.0, 0.0, 0.0, [0.0, 0.0], [0.0, 0.0], 0.0]
>>> slam.step([1.0, 0.0, [5.0], [0.0], [1.0]], 1.0, out)
>>> out[0], out[3], out[4], out[5]
(1.0, [nan, 6.0], [nan, 0.0], 4.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, MutableSequence, Sequence

from ib2c.library.registry import register
from ib2c.library.signature import Param, Port, Signature, Size, SkillKind
from ib2c.library.skill import Module
from ib2c.library.slam.fastslam_lists import LANDMARK_FIELDS, ListFastSlam

_MODULE = "ib2c.library.slam.skills_fastslam"
_HEADER = "ib2c/skills/fastslam.hpp"
LARGEST_SEED = 2.0 ** 53
"""Seeds are whole numbers a double holds exactly [1]."""


def _landmark_index(value: float, slots: int) -> int:
    """The slot of a known-association id, or −1 when it names none.

    >>> _landmark_index(2.0, 4), _landmark_index(2.5, 4), _landmark_index(math.nan, 4)
    (2, -1, -1)
    """
    if not (0.0 <= value < slots) or value != math.floor(value):
        return -1
    return int(value)


@register
class FastSlamSkill(Module):
    """FastSLAM 1.0 with known or unknown association (see the module doc)."""

    numpy_ports = False

    signature = Signature(
        name="slam.fastslam",
        kind=SkillKind.SENSING,
        doc="FastSLAM 1.0 (book §6.3.2–6.3.5, eqs. 6.46–6.53 with the corrected range row of "
            "the Jacobian and the inverse in the weight): a particle filter over the path, "
            "one 2-D EKF per landmark and particle; velocity motion model with seeded "
            "counter-based noise, range–bearing observations with known ids or associated "
            "by maximum likelihood, low-variance resampling when N_eff < particles/2 or the "
            "book's rule (keep ≥ ¾ of the mean weight); outputs the weighted mean pose and "
            "the landmark estimates.",
        inputs=(
            Port("v", unit="m/s", doc="speed over ground of this cycle (NaN: hold the poses)"),
            Port("omega", unit="rad/s", doc="turn rate of this cycle, CCW positive (NaN: hold)"),
            Port("ranges", unit="m", range=(0.0, math.inf), shape=("observations",),
                 doc="range of every observation; NaN or negative: no observation"),
            Port("bearings", unit="rad", shape=("observations",),
                 doc="bearing of every observation in the vehicle frame, CCW positive"),
            Port("ids", unit="1", shape=("observations",),
                 doc="landmark slot of every observation (known association); negative or "
                     "NaN: no observation; ignored under unknown association"),
        ),
        outputs=(
            Port("x", unit="m", doc="weighted mean x of the particles"),
            Port("y", unit="m", doc="weighted mean y of the particles"),
            Port("theta", unit="rad", range=(-math.pi, math.pi),
                 doc="circular weighted mean heading"),
            Port("landmark_x", unit="m", shape=("landmarks",),
                 doc="estimated x of every landmark slot (NaN: not seen yet)"),
            Port("landmark_y", unit="m", shape=("landmarks",),
                 doc="estimated y of every landmark slot (NaN: not seen yet)"),
            Port("effective_particles", unit="1", range=(1.0, math.inf),
                 doc="N_eff = 1/Σw² of the normalised weights before resampling"),
        ),
        params=(
            Param("range_sigma", 0.1, range=(1e-6, 100.0), unit="m",
                  doc="σ₁, standard deviation of a range (book: 0.1 m)"),
            Param("bearing_sigma", math.pi / 180.0, range=(1e-6, math.pi), unit="rad",
                  doc="σ₂, standard deviation of a bearing (book: 1°)"),
            Param("speed_sigma", 0.05, range=(0.0, 10.0), unit="m/s",
                  doc="standard deviation of the speed in the motion model"),
            Param("turn_rate_sigma", 0.05, range=(0.0, 10.0), unit="rad/s",
                  doc="standard deviation of the turn rate in the motion model"),
            Param("seed", 0.0, range=(0.0, LARGEST_SEED), unit="1",
                  doc="seed of the counter-based noise, a whole number"),
            Param("association", 0.0, range=(0.0, 1.0), unit="1",
                  doc="0: known association by ids, 1: unknown (maximum likelihood)"),
            Param("new_landmark_likelihood", 1e-3, range=(1e-300, 1e300), unit="1/(m·rad)",
                  doc="p₀: below this likelihood an observation starts a new landmark "
                      "(unknown association)"),
            Param("resampling", 0.0, range=(0.0, 1.0), unit="1",
                  doc="0: low-variance when N_eff < particles/2, 1: the book's ¾-of-mean rule"),
            Param("start_x", 0.0, unit="m", doc="x of every particle after a reset"),
            Param("start_y", 0.0, unit="m", doc="y of every particle after a reset"),
            Param("start_theta", 0.0, range=(-math.pi, math.pi), unit="rad",
                  doc="heading of every particle after a reset"),
        ),
        sizes=(
            Size("observations", doc="observation slots per cycle", range=(1, 64)),
            Size("particles", doc="M, the number of particles", range=(1, 2048)),
            Size("landmarks", doc="landmark slots of every particle", range=(1, 128)),
        ),
        python=f"{_MODULE}:FastSlamSkill",
        cpp_header=_HEADER,
        cpp_class="ib2c::skills::FastSlamModule",
    )

    def __init__(self, params: Mapping[str, float]) -> None:
        assert self.signature is not None
        merged = {**self.signature.param_defaults(), **params}
        missing = [z.name for z in self.signature.sizes if z.name not in merged]
        if missing:
            raise ValueError(f"slam.fastslam needs the sizes {missing}")
        self._filter = ListFastSlam(int(merged["particles"]), int(merged["landmarks"]))
        count = int(merged["observations"])
        self._distances = [0.0] * count
        self._bearings = [0.0] * count
        self._slots = [0] * count
        self._taken = bytearray(self._filter.landmarks)
        self._none_taken = bytes(self._filter.landmarks)
        super().__init__(merged)

    def reset(self) -> None:
        """Forget the particles; the next cycle starts them at the start pose."""
        self._started = False

    def step(self, inputs: Sequence, dt: float, outputs: MutableSequence) -> None:
        """Write (x, y, theta, landmark_x, landmark_y, effective_particles) for the inputs."""
        params, slam = self.params, self._filter
        slam.range_sigma = params["range_sigma"]
        slam.bearing_sigma = params["bearing_sigma"]
        slam.speed_sigma = params["speed_sigma"]
        slam.turn_rate_sigma = params["turn_rate_sigma"]
        slam.seed = int(params["seed"])
        slam.new_landmark_likelihood = params["new_landmark_likelihood"]
        if not self._started:
            slam.reset(params["start_x"], params["start_y"], params["start_theta"])
            self._started = True
        v, omega = float(inputs[0]), float(inputs[1])
        if math.isfinite(v) and math.isfinite(omega):
            slam.predict(v, omega, dt)
        else:
            slam.step += 1
        unknown = params["association"] >= 0.5
        if unknown:
            self._observe_unknown(inputs[2], inputs[3])
        else:
            self._observe_known(inputs[2], inputs[3], inputs[4])
        weights = slam.normalise()
        outputs[0], outputs[1], outputs[2] = slam.estimate(weights)
        self._write_map(unknown, weights, outputs[3], outputs[4])
        effective = slam.effective_particles(weights)
        outputs[5] = effective
        if params["resampling"] >= 0.5:
            slam.resample_book(weights)
        elif effective < 0.5 * slam.particles:
            slam.resample_low_variance(weights)

    def _observe_unknown(self, ranges: Sequence[float], bearings: Sequence[float]) -> None:
        """Fuse the valid observations one after another, associated per particle."""
        for j in range(len(ranges)):
            distance, bearing = float(ranges[j]), float(bearings[j])
            if 0.0 <= distance < math.inf and math.isfinite(bearing):
                self._filter.observe_unknown(distance, bearing)

    def _observe_known(self, ranges: Sequence[float], bearings: Sequence[float],
                       ids: Sequence[float]) -> None:
        """Fuse the valid observations in batches of distinct landmarks, in input order.

        A batch ends before an observation of a landmark it already holds, so observations
        of one landmark are fused in their order.
        """
        slam, taken = self._filter, self._taken
        distances, bearing_list, slots = self._distances, self._bearings, self._slots
        taken[:] = self._none_taken
        size = 0
        for j in range(len(ranges)):
            distance, bearing = float(ranges[j]), float(bearings[j])
            landmark = _landmark_index(float(ids[j]), slam.landmarks)
            if not (0.0 <= distance < math.inf and math.isfinite(bearing)) or landmark < 0:
                continue
            if taken[landmark]:
                slam.observe_many(distances, bearing_list, slots, size)
                taken[:] = self._none_taken
                size = 0
            distances[size] = distance
            bearing_list[size] = bearing
            slots[size] = landmark
            taken[landmark] = 1
            size += 1
        if size:
            slam.observe_many(distances, bearing_list, slots, size)

    def _write_map(self, unknown: bool, weights: Sequence[float],
                   landmark_x: MutableSequence[float],
                   landmark_y: MutableSequence[float]) -> None:
        """Fill the landmark outputs [m] from the normalised weights [1] (see the module doc)."""
        slam = self._filter
        maps, seen = slam.maps, slam.seen
        if unknown:
            heaviest = 0
            for m in range(1, slam.particles):
                if weights[m] > weights[heaviest]:
                    heaviest = m
            landmarks, known = maps[heaviest], seen[heaviest]
            for k in range(slam.landmarks):
                base = LANDMARK_FIELDS * k
                landmark_x[k] = landmarks[base] if known[k] else math.nan
                landmark_y[k] = landmarks[base + 1] if known[k] else math.nan
            return
        for k in range(slam.landmarks):
            base = LANDMARK_FIELDS * k
            weight = sx = sy = 0.0
            for m in range(slam.particles):
                if not seen[m][k]:
                    continue
                weight += weights[m]
                sx += weights[m] * maps[m][base]
                sy += weights[m] * maps[m][base + 1]
            landmark_x[k] = math.nan if weight == 0.0 else sx / weight
            landmark_y[k] = math.nan if weight == 0.0 else sy / weight
