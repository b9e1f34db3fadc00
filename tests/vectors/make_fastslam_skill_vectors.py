"""Write the shared vectors of FastSLAM from the formulas, independently of the library.

    .venv/bin/python tests/vectors/make_fastslam_skill_vectors.py [--check]

writes `tests/vectors/skills/slam.fastslam.json` (the skill, run by the interpreter, generated
Python and generated C++) and `tests/vectors/slam/fastslam.update.json` (single EKF updates of
the library). `--check` only compares with the files on disk.

Nothing here imports ib2c. The filter is a plain loop over particles with 2×2 matrices as
nested lists: Jacobian H = [[d1/|d|, d2/|d|], [−d2/|d|², d1/|d|²]] (corrected 6.51),
S = H Σ Hᵀ + R (6.52), K = Σ Hᵀ S⁻¹, Σ' = (I − K H) Σ symmetrised, weight
exp(−½ εᵀ S⁻¹ ε)/(2π √det S) (6.53 with the inverse), new landmarks μ = s + r (cos, sin)(θ + b),
Σ = G R Gᵀ (6.46–6.47). The noise is splitmix64 of (seed, step, particle, k) written on Python
ints, Box–Muller (both outputs) on math.log, math.cos and math.sin. Weights are multiplied as
plain numbers and normalised every cycle. Discrete decisions (resampling, association, the
heaviest particle) must be clear by MARGIN, so rounding differences cannot flip them.
"""

from __future__ import annotations

import json
import math
import random
import sys
from pathlib import Path

from freshness import write_or_check  # beside this script

HERE = Path(__file__).resolve().parent
MASK = (1 << 64) - 1
MARGIN = 1e-6
NAN = float("nan")


def clear_of(value, border, what):
    """Fail when `value` lies within MARGIN (relative beyond 1) of a decision's `border`."""
    if abs(value - border) <= MARGIN * max(1.0, abs(border)):
        raise ValueError(f"fragile vector: {what} {value!r} is at its border {border!r}")


# --- noise --------------------------------------------------------------------------------

def mix(z):
    z = (z + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def uniform(seed, step, particle, k):
    h = mix(mix(mix(mix(seed) ^ step) ^ particle) ^ k)
    return ((h >> 11) + 0.5) / 2.0 ** 53


def normal_pair(seed, step, particle):
    u1, u2 = uniform(seed, step, particle, 0), uniform(seed, step, particle, 1)
    rho = math.sqrt(-2.0 * math.log(u1))
    return rho * math.cos(2.0 * math.pi * u2), rho * math.sin(2.0 * math.pi * u2)


# --- 2×2 algebra --------------------------------------------------------------------------

def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))]
            for i in range(len(a))]


def transpose(a):
    return [list(row) for row in zip(*a, strict=True)]


def inverse(s):
    det = s[0][0] * s[1][1] - s[0][1] * s[1][0]
    return [[s[1][1] / det, -s[0][1] / det], [-s[1][0] / det, s[0][0] / det]], det


def wrap(angle):
    return math.atan2(math.sin(angle), math.cos(angle))


# --- the filter ---------------------------------------------------------------------------

def first_sighting(pose, r, b, sr, sb):
    x, y, theta = pose
    c, s = math.cos(theta + b), math.sin(theta + b)
    g = [[c, -r * s], [s, r * c]]
    sigma = matmul(matmul(g, [[sr * sr, 0.0], [0.0, sb * sb]]), transpose(g))
    off = 0.5 * (sigma[0][1] + sigma[1][0])
    return [x + r * c, y + r * s], [[sigma[0][0], off], [off, sigma[1][1]]]


def innovation(pose, mean, cov, r, b, sr, sb):
    """H, S⁻¹, det S, ε and the likelihood of z for one landmark."""
    x, y, theta = pose
    d1, d2 = mean[0] - x, mean[1] - y
    q = d1 * d1 + d2 * d2
    dist = math.sqrt(q)
    h = [[d1 / dist, d2 / dist], [-d2 / q, d1 / q]]
    s = matmul(matmul(h, cov), transpose(h))
    s[0][0] += sr * sr
    s[1][1] += sb * sb
    s_inv, det = inverse(s)
    eps = [r - dist, wrap(b - (math.atan2(d2, d1) - theta))]
    maha = sum(eps[i] * s_inv[i][j] * eps[j] for i in range(2) for j in range(2))
    log_likelihood = -0.5 * maha - math.log(2.0 * math.pi * math.sqrt(det))
    return h, s_inv, det, eps, math.exp(log_likelihood), log_likelihood


def ekf_update(pose, mean, cov, r, b, sr, sb):
    h, s_inv, _, eps, likelihood, _ = innovation(pose, mean, cov, r, b, sr, sb)
    k = matmul(matmul(cov, transpose(h)), s_inv)
    new_mean = [mean[i] + k[i][0] * eps[0] + k[i][1] * eps[1] for i in range(2)]
    kh = matmul(k, h)
    i_kh = [[(1.0 if i == j else 0.0) - kh[i][j] for j in range(2)] for i in range(2)]
    new = matmul(i_kh, cov)
    off = 0.5 * (new[0][1] + new[1][0])
    return new_mean, [[new[0][0], off], [off, new[1][1]]], likelihood


class Particle:
    def __init__(self, pose, slots):
        self.pose = list(pose)
        self.means = [None] * slots
        self.covs = [None] * slots
        self.weight = 1.0

    def copy(self):
        other = Particle(self.pose, len(self.means))
        other.means = [None if m is None else list(m) for m in self.means]
        other.covs = [None if c is None else [list(r) for r in c] for c in self.covs]
        other.weight = self.weight
        return other


def move(particle, index, v, omega, dt, p, step):
    seed = int(p["seed"])
    first, second = normal_pair(seed, step, index)
    speed = v + p["speed_sigma"] * first
    turn = omega + p["turn_rate_sigma"] * second
    x, y, theta = particle.pose
    if abs(turn) > 1e-9:
        x += speed / turn * (math.sin(theta + turn * dt) - math.sin(theta))
        y += speed / turn * (math.cos(theta) - math.cos(theta + turn * dt))
    else:
        x += speed * dt * math.cos(theta)
        y += speed * dt * math.sin(theta)
    particle.pose = [x, y, wrap(theta + turn * dt)]


def observe_known(particle, slot, r, b, p):
    sr, sb = p["range_sigma"], p["bearing_sigma"]
    if particle.means[slot] is None:
        particle.means[slot], particle.covs[slot] = first_sighting(particle.pose, r, b, sr, sb)
        return
    particle.means[slot], particle.covs[slot], likelihood = ekf_update(
        particle.pose, particle.means[slot], particle.covs[slot], r, b, sr, sb)
    particle.weight *= likelihood


def observe_unknown(particle, r, b, p):
    sr, sb = p["range_sigma"], p["bearing_sigma"]
    threshold = p["new_landmark_likelihood"]
    scores = [(innovation(particle.pose, m, c, r, b, sr, sb)[5], k)
              for k, (m, c) in enumerate(zip(particle.means, particle.covs, strict=True))
              if m is not None]
    scores.sort(key=lambda item: (-item[0], item[1]))
    if scores:
        clear_of(scores[0][0], math.log(threshold), "association threshold")
        if len(scores) > 1:
            clear_of(scores[0][0], scores[1][0], "association")
    if scores and scores[0][0] >= math.log(threshold):
        slot = scores[0][1]
        particle.means[slot], particle.covs[slot], likelihood = ekf_update(
            particle.pose, particle.means[slot], particle.covs[slot], r, b, sr, sb)
        particle.weight *= likelihood
        return
    particle.weight *= threshold
    free = sum(m is not None for m in particle.means)
    if free < len(particle.means):
        particle.means[free], particle.covs[free] = first_sighting(particle.pose, r, b, sr, sb)


def resample_systematic(particles, weights, seed, step):
    count = len(particles)
    u = uniform(seed, step, 0, 2)
    chosen, cumulative, i = [], weights[0], 0
    for m in range(count):
        position = (u + m) / count
        while position > cumulative and i < count - 1:
            clear_of(position, cumulative, "systematic resampling")
            i += 1
            cumulative += weights[i]
        clear_of(position, cumulative, "systematic resampling")
        chosen.append(i)
    return [particles[i].copy() for i in chosen]


def resample_book(particles, weights):
    mean = sum(weights) / len(weights)
    for w in weights:
        clear_of(w, 0.75 * mean, "book survivor rule")
    survivors = [k for k, w in enumerate(weights) if w >= 0.75 * mean]
    replaced = [k for k, w in enumerate(weights) if w < 0.75 * mean]
    total = sum(weights[k] for k in survivors)
    quota = {k: len(replaced) * weights[k] / total for k in survivors}
    copies = {k: math.floor(q) for k, q in quota.items()}
    left = len(replaced) - sum(copies.values())
    by_remainder = sorted(survivors, key=lambda k: (-(quota[k] - copies[k]), k))
    for k in by_remainder[:left]:
        copies[k] += 1
    sources = [k for k in survivors for _ in range(copies[k])]
    result = [p.copy() for p in particles]
    for slot, source in zip(replaced, sources, strict=True):
        result[slot] = particles[source].copy()
    return result


def run_case(case):
    p = {**DEFAULTS, **case["params"]}
    count, slots = case["sizes"]["particles"], case["sizes"]["landmarks"]
    particles = [Particle((p["start_x"], p["start_y"], p["start_theta"]), slots)
                 for _ in range(count)]
    unknown = p["association"] >= 0.5
    for index, step in enumerate(case["steps"]):
        inputs = step["inputs"]
        v, omega = inputs["v"], inputs["omega"]
        if v is not None and omega is not None:
            for m, particle in enumerate(particles):
                move(particle, m, v, omega, case["dt"], p, index)
        for r, b, ident in zip(inputs["ranges"], inputs["bearings"], inputs["ids"], strict=True):
            if r is None or b is None or not 0.0 <= r < math.inf:
                continue
            for particle in particles:
                if unknown:
                    observe_unknown(particle, r, b, p)
                elif ident is not None and 0 <= ident < slots and ident == int(ident):
                    observe_known(particle, int(ident), r, b, p)
        total = sum(q.weight for q in particles)
        weights = [q.weight / total for q in particles]
        for q, w in zip(particles, weights, strict=True):
            q.weight = w
        outputs = {"x": math.fsum(w * q.pose[0] for q, w in zip(particles, weights, strict=True)),
                   "y": math.fsum(w * q.pose[1] for q, w in zip(particles, weights, strict=True)),
                   "theta": math.atan2(
                       math.fsum(w * math.sin(q.pose[2]) for q, w in zip(particles, weights,
                                                                         strict=True)),
                       math.fsum(w * math.cos(q.pose[2]) for q, w in zip(particles, weights,
                                                                         strict=True)))}
        if unknown:
            best = max(range(count), key=lambda m: (weights[m], -m))
            for m in range(count):
                if m != best and weights[m] != weights[best]:  # exact ties: the first
                    clear_of(weights[m], weights[best], "heaviest particle")
            outputs["landmark_x"] = [NAN if mu is None else mu[0] for mu in particles[best].means]
            outputs["landmark_y"] = [NAN if mu is None else mu[1] for mu in particles[best].means]
        else:
            for axis, name in ((0, "landmark_x"), (1, "landmark_y")):
                column = []
                for k in range(slots):
                    pairs = [(w, q.means[k][axis]) for q, w in zip(particles, weights,
                                                                  strict=True)
                             if q.means[k] is not None]
                    total_seen = math.fsum(w for w, _ in pairs)
                    column.append(math.fsum(w * value for w, value in pairs) / total_seen
                                  if pairs else NAN)
                outputs[name] = column
        effective = 1.0 / math.fsum(w * w for w in weights)
        outputs["effective_particles"] = effective
        step["outputs"] = outputs
        if p["resampling"] >= 0.5:
            particles = resample_book(particles, weights)
            for q in particles:
                q.weight = 1.0
        else:
            clear_of(effective, 0.5 * count, "N_eff threshold")
            if effective < 0.5 * count:
                particles = resample_systematic(particles, weights, int(p["seed"]), index + 1)
                for q in particles:
                    q.weight = 1.0
    return case


DEFAULTS = {"range_sigma": 0.1, "bearing_sigma": math.pi / 180.0, "speed_sigma": 0.05,
            "turn_rate_sigma": 0.05, "seed": 0.0, "association": 0.0,
            "new_landmark_likelihood": 1e-3, "resampling": 0.0, "start_x": 0.0,
            "start_y": 0.0, "start_theta": 0.0}


# --- scenarios ----------------------------------------------------------------------------

def scenario(name, params, sizes, landmarks, commands, dt, rng, drop=(), invalid=False,
             max_range=8.0):
    """A case driving the true pose by `commands`, observing the landmarks in range."""
    steps, pose = [], [params.get("start_x", 0.0), params.get("start_y", 0.0),
                       params.get("start_theta", 0.0)]
    slots = sizes["observations"]
    for index, (v, omega) in enumerate(commands):
        if v is not None:
            if abs(omega) > 1e-9:
                pose = [pose[0] + v / omega * (math.sin(pose[2] + omega * dt) - math.sin(pose[2])),
                        pose[1] + v / omega * (math.cos(pose[2]) - math.cos(pose[2] + omega * dt)),
                        wrap(pose[2] + omega * dt)]
            else:
                pose = [pose[0] + v * dt * math.cos(pose[2]), pose[1] + v * dt * math.sin(pose[2]),
                        pose[2]]
        seen = []
        for k, (lx, ly) in enumerate(landmarks):
            dx, dy = lx - pose[0], ly - pose[1]
            r = math.hypot(dx, dy)
            if r < max_range and (index, k) not in drop:
                seen.append((r + rng.gauss(0.0, 0.05), wrap(math.atan2(dy, dx) - pose[2]
                                                            + rng.gauss(0.0, 0.01)), float(k)))
        seen = seen[:slots]
        while len(seen) < slots:
            seen.append((NAN, 0.0, -1.0))
        if invalid and index % 2 == 1:  # observations that name no landmark are ignored
            seen[-1] = (seen[-1][0], seen[-1][1], [-1.0, NAN, 2.5, 99.0][index // 2 % 4])
        steps.append({"inputs": {"v": v, "omega": omega,
                                 "ranges": [s[0] for s in seen],
                                 "bearings": [s[1] for s in seen],
                                 "ids": [s[2] for s in seen]}})
    return run_case({"name": name, "params": params, "sizes": sizes, "dt": dt,
                     "tolerance": 1e-9, "steps": steps})


def make_skill_cases():
    rng = random.Random(6)
    arc = [(0.5, 0.2)] * 10
    book = scenario("book example: 5 particles, one landmark at (28, 24), the book's rule",
                    {"resampling": 1.0, "speed_sigma": 0.03, "turn_rate_sigma": 0.01,
                     "seed": 5.0, "start_theta": 0.35},
                    {"observations": 1, "particles": 5, "landmarks": 1},
                    [(28.0, 24.0)], [(0.7, 0.01)] * 6, 1.0, rng, max_range=40.0)
    known = scenario("known association on an arc, low-variance resampling",
                     {"seed": 42.0, "speed_sigma": 0.1, "turn_rate_sigma": 0.05},
                     {"observations": 3, "particles": 8, "landmarks": 4},
                     [(3.0, 1.0), (2.0, -1.5), (4.5, 2.5)], arc, 1.0, rng, invalid=True)
    held = scenario("odometry missing on some cycles holds the poses",
                    {"seed": 3.0},
                    {"observations": 2, "particles": 4, "landmarks": 2},
                    [(2.0, 0.5), (1.0, -2.0)],
                    [(0.3, 0.0), (None, None), (0.3, 0.1), (None, None), (0.2, 0.0)], 0.5, rng)
    unknown = scenario("unknown association by maximum likelihood",
                       {"association": 1.0, "seed": 11.0, "speed_sigma": 0.02,
                        "turn_rate_sigma": 0.01, "new_landmark_likelihood": 1e-4},
                       {"observations": 2, "particles": 6, "landmarks": 3},
                       [(3.0, 2.0), (3.5, -2.0)], [(0.2, 0.0)] * 6, 1.0, rng)
    return [book, known, held, unknown]


def make_update_cases():
    """Single updates of one particle's landmark from random geometry (library vectors)."""
    rng = random.Random(65)
    cases = []
    for index in range(6):
        pose = [rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-math.pi, math.pi)]
        mean = [pose[0] + rng.uniform(1, 20) * (1 if index % 2 else -1), rng.uniform(-10, 10)]
        a, c = rng.uniform(0.01, 0.5), rng.uniform(0.01, 0.5)
        b = rng.uniform(-0.8, 0.8) * math.sqrt(a * c)
        cov = [[a, b], [b, c]]
        dx, dy = mean[0] - pose[0], mean[1] - pose[1]
        r = math.hypot(dx, dy) + rng.gauss(0, 0.1)
        bearing = wrap(math.atan2(dy, dx) - pose[2] + rng.gauss(0, 0.02))
        sr, sb = rng.uniform(0.05, 0.3), rng.uniform(0.005, 0.05)
        new_mean, new_cov, likelihood = ekf_update(pose, mean, cov, r, bearing, sr, sb)
        init_mean, init_cov = first_sighting(pose, r, bearing, sr, sb)
        cases.append({"pose": pose, "mean": mean, "covariance": cov, "range": r,
                      "bearing": bearing, "range_sigma": sr, "bearing_sigma": sb,
                      "updated_mean": new_mean, "updated_covariance": new_cov,
                      "likelihood": likelihood, "first_mean": init_mean,
                      "first_covariance": init_cov})
    return cases


def _clean(value):
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, list):
        return [_clean(v) for v in value]
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    return value


def outputs():
    skill = {"skill": "slam.fastslam",
             "source": "tests/vectors/make_fastslam_skill_vectors.py: a per-particle loop of "
                       "FastSLAM 1.0 (book 6.46–6.53, corrected Jacobian and inverse in the "
                       "weight), splitmix64 counter noise on Python ints",
             "cases": _clean(make_skill_cases())}
    update = {"name": "fastslam.update",
              "source": "tests/vectors/make_fastslam_skill_vectors.py: 2×2 matrix products "
                        "of the EKF (6.48–6.52), weight 6.53 with S⁻¹, G R Gᵀ (6.47)",
              "cases": make_update_cases()}
    return {HERE / "skills" / "slam.fastslam.json": skill,
            HERE / "slam" / "fastslam.update.json": update}


def main(argv):
    return write_or_check({path: json.dumps(data, indent=1, ensure_ascii=False) + "\n"
                           for path, data in outputs().items()}, argv)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
