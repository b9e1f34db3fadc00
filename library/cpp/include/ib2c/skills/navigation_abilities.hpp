// The basic abilities of book 7.2.8 (ib2c.library.navigation.skills_abilities) as manoeuvre
// behaviour skills, header-only C++17.
//
// Each skill runs one manoeuvre along a progress variable from 0 to `end` (idle while
// end = 0); commit starts it on the trigger (iota reaching start_threshold) and advances it.
// The operations are those of the Python classes in the same order
// (ib2c.library.mathfn <-> ib2c/math.hpp). Nothing allocates.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/math.hpp"

namespace ib2c {
namespace skills {
namespace abilities {

template <class T>
struct Constants {
  static constexpr T kPi = T(3.141592653589793238462643383279502884L);
  static constexpr T kMaxHalfAngle = T(1.4);  // [rad], tan grows without bound toward pi/2
};

template <class T>
inline T sign_of(T value) noexcept {
  return value < T(0) ? T(-1) : T(1);
}

/// The state and cycle shared by the manoeuvres; Derived supplies start, rate, advanced and
/// remaining (CRTP, no virtual calls).
template <class T, class Derived>
struct Manoeuvre {
  static constexpr std::size_t kInputs = 1;
  static constexpr std::size_t kOutputs = 2;  // v [m/s], omega [rad/s]
  static constexpr std::size_t kDerived = 0;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;

  T progress = T(0);
  T end = T(0);
  T sign = T(1);
  bool armed = true;

  bool running() const noexcept { return progress < end; }

  void reset_manoeuvre() noexcept {
    progress = end = T(0);
    sign = T(1);
    armed = true;
  }
  void transfer(const Inputs& /*in*/, T /*iota*/, T dt, Outputs& out) const noexcept {
    out[0] = self().params.speed;
    out[1] = running() ? self().rate(dt) : T(0);
  }
  T target_rating(const Inputs& /*in*/) const noexcept {
    return running() ? math::clamp(self().remaining(), T(0), T(1)) : T(0);
  }
  T activity(const Inputs& /*in*/, T iota, T /*rating*/) const noexcept { return iota; }
  void commit(const Inputs& in, T iota, T dt) noexcept {
    const bool stimulated = iota >= self().params.start_threshold;
    if (running()) {
      progress = self().advanced(dt);
      if (!(progress < end)) progress = end = T(0);
    } else if (stimulated && (armed || !Derived::kRisingEdge)) {
      progress = T(0);
      end = static_cast<Derived&>(*this).start(in, dt);
    }
    armed = !stimulated;
  }

  // defaults of a manoeuvre in time with a heading schedule
  T advanced(T dt) const noexcept { return progress + dt; }
  T remaining() const noexcept { return T(1) - math::div(progress, end); }
  T rate(T dt) const noexcept {
    const T after = math::minimum(progress + dt, end);
    return math::div(self().heading(after) - self().heading(progress), dt);
  }

 private:
  const Derived& self() const noexcept { return static_cast<const Derived&>(*this); }
};

}  // namespace abilities

/// Change of direction by a commanded angle with the smooth profile (C19.1, eqs. 7.18-7.21).
template <class T>
struct ChangeDirection : abilities::Manoeuvre<T, ChangeDirection<T>> {
  using Base = abilities::Manoeuvre<T, ChangeDirection<T>>;
  using typename Base::Inputs;
  static constexpr bool kRisingEdge = true;
  struct Params {
    T speed = T(0.3);             // [m/s]
    T max_acceleration = T(1.0);  // [rad/s^2]
    T start_threshold = T(0.5);   // [1]
  };
  Params params{};
  T amplitude = T(0);  // omega_0 = angle / T [rad/s]

  void reset() noexcept {
    this->reset_manoeuvre();
    amplitude = T(0);
  }
  T start(const Inputs& in, T /*dt*/) noexcept {
    const T angle = in[0];
    // a turn of at most 1e-9 rad is none (SMALLEST_TURN in skills_abilities.py): its duration
    // would underflow
    if (!(math::absolute(angle) > T(1e-9) &&
          math::absolute(angle) < std::numeric_limits<T>::infinity()))
      return T(0);
    const T duration = math::sqrt(T(2) * abilities::Constants<T>::kPi * math::absolute(angle) /
                                  params.max_acceleration);
    amplitude = angle / duration;
    return duration;
  }
  T heading(T time) const noexcept {
    const T phase = T(2) * abilities::Constants<T>::kPi / this->end;
    return amplitude * (time - math::sin(phase * time) / phase);
  }
  T remaining() const noexcept {
    return T(1) - math::div(heading(this->progress), amplitude * this->end);
  }
};

/// S-curve and docking: a lateral offset by two opposite arcs of r = v/omega_0 (C19.2).
template <class T>
struct SCurve : abilities::Manoeuvre<T, SCurve<T>> {
  using Base = abilities::Manoeuvre<T, SCurve<T>>;
  using typename Base::Inputs;
  static constexpr bool kRisingEdge = true;
  struct Params {
    T speed = T(0.3);            // [m/s], negative docks backwards
    T rate = T(0.5);             // [rad/s]
    T start_threshold = T(0.5);  // [1]
  };
  Params params{};

  void reset() noexcept { this->reset_manoeuvre(); }
  T start(const Inputs& in, T /*dt*/) noexcept {
    const T radius = math::div(math::absolute(params.speed), params.rate);
    const T offset = math::clamp(in[0], T(-4) * radius, T(4) * radius);
    if (!(math::absolute(offset) > T(0))) return T(0);
    this->sign = abilities::sign_of(offset);
    const T inclination = std::acos(
        math::clamp(T(1) - math::absolute(offset) / (T(2) * radius), T(-1), T(1)));
    return T(2) * inclination / params.rate;
  }
  T heading(T time) const noexcept {
    const T half = T(0.5) * this->end;
    return this->sign * params.rate * (time <= half ? time : this->end - time);
  }
};

/// Curvature-steady turn between two legs along the trigonometric curve (C19.4, 7.22-7.31).
template <class T>
struct CurvatureTurn : abilities::Manoeuvre<T, CurvatureTurn<T>> {
  using Base = abilities::Manoeuvre<T, CurvatureTurn<T>>;
  using typename Base::Inputs;
  static constexpr bool kRisingEdge = true;
  struct Params {
    T speed = T(0.3);            // [m/s]
    T radius = T(1.0);           // [m]
    T start_threshold = T(0.5);  // [1]
  };
  Params params{};
  T amplitude = T(0);   // A = R tan^2(alpha) [m]
  T wavenumber = T(0);  // pi / (2 x0) [1/m]

  void reset() noexcept {
    this->reset_manoeuvre();
    amplitude = wavenumber = T(0);
  }
  T start(const Inputs& in, T /*dt*/) noexcept {
    using C = abilities::Constants<T>;
    const T half_angle = math::minimum(T(0.5) * math::absolute(in[0]), C::kMaxHalfAngle);
    if (!(half_angle > T(0.5e-9))) return T(0);  // half of SMALLEST_TURN: none
    this->sign = abilities::sign_of(in[0]);
    const T tangent = math::tan(half_angle);
    const T half_width = T(0.5) * C::kPi * params.radius * tangent;
    amplitude = params.radius * tangent * tangent;
    wavenumber = T(0.5) * C::kPi / half_width;
    return T(2) * half_width;
  }
  T rate(T /*dt*/) const noexcept {
    const T phase = wavenumber * (this->progress - T(0.5) * this->end);
    const T y1 = slope();
    const T second = -amplitude * wavenumber * wavenumber * math::cos(phase);
    const T curvature = second / std::pow(T(1) + y1 * y1, T(1.5));
    return this->sign * params.speed * math::absolute(curvature);
  }
  T advanced(T dt) const noexcept {
    const T y1 = slope();
    return this->progress + params.speed * dt / math::sqrt(T(1) + y1 * y1);
  }

 private:
  T slope() const noexcept {
    const T phase = wavenumber * (this->progress - T(0.5) * this->end);
    return -amplitude * wavenumber * math::sin(phase);
  }
};

/// Avoiding a wall ahead by a 90-degree turn at a constant rate (C19.3, Fig. 7.46).
template <class T>
struct AvoidWall : abilities::Manoeuvre<T, AvoidWall<T>> {
  using Base = abilities::Manoeuvre<T, AvoidWall<T>>;
  using typename Base::Inputs;
  static constexpr bool kRisingEdge = false;
  struct Params {
    T speed = T(0.3);            // [m/s]
    T rate = T(0.5);             // [rad/s]
    T margin = T(0.2);           // [m]
    T side = T(1.0);             // [1], >= 0: left
    T start_threshold = T(0.5);  // [1]
  };
  Params params{};

  void reset() noexcept { this->reset_manoeuvre(); }
  T reach() const noexcept { return params.speed / params.rate + params.margin; }
  T start(const Inputs& in, T dt) noexcept {
    if (!(in[0] - params.speed * dt <= reach())) return T(0);
    this->sign = abilities::sign_of(params.side);
    return T(0.5) * abilities::Constants<T>::kPi / params.rate;
  }
  T heading(T time) const noexcept { return this->sign * params.rate * time; }
};

}  // namespace skills
}  // namespace ib2c
