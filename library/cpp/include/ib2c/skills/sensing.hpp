// Sensing conversions of ib2c.library.sensing for control loops, header-only C++17.
//
// Encoder ticks to angles, distances and speeds (book 3.2.1), compass heading (3.2.2),
// tilt from the specific force (3.2.3), time of flight to range and back (3.4.2, 3.4.4),
// and stereo depth from disparity (3.5.3). The operations follow the Python functions in
// the same order, so doubles agree with them. Nothing allocates.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace ib2c {
namespace skills {

template <class T>
struct SensingConstants {
  static constexpr T kPi = T(3.141592653589793238462643383279502884L);
  static constexpr T kTwoPi = T(2) * kPi;
  static constexpr T kBookSpeedOfSound = T(330);     // [m/s]
  static constexpr T kSpeedOfLight = T(299792458);   // [m/s]
};

/// Wheel angle 2*pi*n/n0 [rad].
template <class T>
T ticks_to_angle(T ticks, T ticks_per_revolution) noexcept {
  return SensingConstants<T>::kTwoPi * ticks / ticks_per_revolution;
}

/// Distance rolled 2*pi*r*n/n0 [m].
template <class T>
T ticks_to_distance(T ticks, T ticks_per_revolution, T wheel_radius) noexcept {
  return SensingConstants<T>::kTwoPi * wheel_radius * ticks / ticks_per_revolution;
}

/// Mean wheel spin rate 2*pi*dn/(n0*dt) over one interval [rad/s].
template <class T>
T ticks_to_wheel_speed(T delta_ticks, T dt, T ticks_per_revolution) noexcept {
  return SensingConstants<T>::kTwoPi * delta_ticks / (ticks_per_revolution * dt);
}

/// Counter value of an ideal encoder at a cumulative wheel angle (whole steps, floor).
template <class T>
long long angle_to_ticks(T wheel_angle, T ticks_per_revolution) noexcept {
  // The small epsilon keeps exact multiples of a step from rounding down.
  return static_cast<long long>(
      std::floor(wheel_angle * ticks_per_revolution / SensingConstants<T>::kTwoPi + T(1e-9)));
}

/// Angle wrapped into (-pi, pi] with the IEEE remainder, as ib2c.library.sensing.compass.
template <class T>
T compass_wrap_angle(T angle) noexcept {
  const T wrapped = std::remainder(angle, SensingConstants<T>::kTwoPi);
  return wrapped == -SensingConstants<T>::kPi ? SensingConstants<T>::kPi : wrapped;
}

/// Yaw relative to magnetic north, -atan2(B_y, B_x) wrapped, from the body-frame field [rad].
template <class T>
T heading_from_field(T field_x, T field_y) noexcept {
  return compass_wrap_angle(-std::atan2(field_y, field_x));
}

/// Yaw relative to true north, magnetic heading minus declination (positive east) [rad].
template <class T>
T true_heading_from_magnetic(T magnetic_heading, T declination) noexcept {
  return compass_wrap_angle(magnetic_heading - declination);
}

template <class T>
struct Tilt {
  T roll{}, pitch{};  // [rad]
};

/// Roll atan2(f_y, f_z) and pitch atan2(-f_x, hypot(f_y, f_z)) from a static specific force.
template <class T>
Tilt<T> tilt_from_specific_force(T force_x, T force_y, T force_z) noexcept {
  return {std::atan2(force_y, force_z), std::atan2(-force_x, std::hypot(force_y, force_z))};
}

/// Speed of sound in air 331.3 + 0.606*T [m/s] for a temperature in degrees Celsius.
template <class T>
T speed_of_sound(T temperature) noexcept {
  return T(331.3) + T(0.606) * temperature;
}

/// Range from a round-trip time, L = c*t/2 [m].
template <class T>
T range_from_time_of_flight(T time_of_flight,
                            T speed = SensingConstants<T>::kBookSpeedOfSound) noexcept {
  return T(0.5) * speed * time_of_flight;
}

/// Round-trip time for a range, t = 2L/c [s].
template <class T>
T time_of_flight_from_range(T distance,
                            T speed = SensingConstants<T>::kBookSpeedOfSound) noexcept {
  return T(2) * distance / speed;
}

/// Range of a light pulse from its round-trip time [m].
template <class T>
T range_from_pulse_time(T time_of_flight) noexcept {
  return T(0.5) * SensingConstants<T>::kSpeedOfLight * time_of_flight;
}

/// Infrared triangulation d = f*l/x [m]; +inf when there is no spot (x <= 0).
template <class T>
T triangulation_range(T spot_position, T focal_length, T baseline) noexcept {
  if (spot_position <= T(0)) return std::numeric_limits<T>::infinity();
  return focal_length * baseline / spot_position;
}

/// Stereo depth x = b*f/d [m]; +inf at d = 0, NaN for d < 0.
template <class T>
T depth_from_disparity(T disparity, T baseline, T focal_length) noexcept {
  if (disparity < T(0)) return std::numeric_limits<T>::quiet_NaN();
  if (disparity == T(0)) return std::numeric_limits<T>::infinity();
  return baseline * focal_length / disparity;
}

/// First-order depth uncertainty x^2 * dd / (b*f) [m].
template <class T>
T depth_error(T depth, T disparity_error, T baseline, T focal_length) noexcept {
  return depth * depth * disparity_error / (baseline * focal_length);
}

/// A head-frame point (x forward, y left, z up) from a matched stereo pair.
template <class T>
struct StereoPoint {
  T x{}, y{}, z{};  // [m]
  bool valid = false;
};

/// Triangulation in canonical geometry (eqs. 3.17, 3.20, 3.21); invalid for d <= 0.
template <class T>
StereoPoint<T> triangulate(T left_x, T right_x, T left_y, T baseline, T focal_length) noexcept {
  StereoPoint<T> point;
  const T disparity = left_x - right_x;
  if (!(disparity > T(0))) return point;
  point.x = baseline * focal_length / disparity;
  point.y = -T(0.5) * baseline * (left_x + right_x) / disparity;
  point.z = left_y * baseline / disparity;
  point.valid = true;
  return point;
}

/// Network module sensing.encoder_speed: (ticks) -> (wheel_speed [rad/s], speed [m/s]).
/// A non-finite count gives NaN; the next finite one is differenced over the time since
/// the last finite one.
template <class T>
struct EncoderSpeedModule {
  static constexpr std::size_t kInputs = 1;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T ticks_per_revolution = T(4096);
    T wheel_radius = T(0.1);  // [m]
  };
  Params params{};

  void reset() noexcept {
    previous_ = T(0);
    elapsed_ = T(0);
    started_ = false;
  }

  void step(const Inputs& inputs, T dt, Outputs& outputs) noexcept {
    const T ticks = inputs[0];
    elapsed_ += dt;
    if (!std::isfinite(ticks)) {
      outputs[0] = std::numeric_limits<T>::quiet_NaN();
      outputs[1] = std::numeric_limits<T>::quiet_NaN();
      return;
    }
    T wheel_speed = T(0);
    if (started_ && elapsed_ > T(0)) {
      wheel_speed = SensingConstants<T>::kTwoPi * (ticks - previous_) /
                    (params.ticks_per_revolution * elapsed_);
    }
    outputs[0] = wheel_speed;
    outputs[1] = params.wheel_radius * wheel_speed;
    previous_ = ticks;
    elapsed_ = T(0);
    started_ = true;
  }

 private:
  T previous_ = T(0);
  T elapsed_ = T(0);
  bool started_ = false;
};

}  // namespace skills
}  // namespace ib2c
