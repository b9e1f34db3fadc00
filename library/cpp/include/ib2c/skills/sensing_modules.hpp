// Sensing modules of ib2c.library.sensing.skills, .skills_inertial and .skills_ranges,
// header-only C++17.
//
// Encoder distance (book 3.2.1), compass heading (3.2.2), inclinometer (3.2.3), gyro
// heading (3.3.2, eq. 3.1), the simplified strapdown with gravity correction (4.2.1-4.2.2),
// infrared (3.4.1), ultrasonic (3.4.2) and laser (3.4.4) ranges and laser scan points
// (eqs. 4.34-4.35). Same operations in the same order as the Python modules, so doubles
// agree with them; params are read each step, so live tuning takes effect at once. Inputs
// and outputs are flat arrays, the ports in signature order. Non-finite inputs give NaN
// outputs and never trap. Nothing allocates, nothing throws.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/math.hpp"
#include "ib2c/skills/sensing.hpp"
#include "ib2c/skills/strapdown.hpp"

namespace ib2c {
namespace skills {

namespace sensing_detail {

template <class T>
constexpr T nan() noexcept {
  return std::numeric_limits<T>::quiet_NaN();
}

template <class T>
constexpr T infinity() noexcept {
  return std::numeric_limits<T>::infinity();
}

}  // namespace sensing_detail

/// sensing.encoder_distance: (ticks) -> (wheel_angle [rad], distance [m]) since the reset.
template <class T>
struct EncoderDistanceModule {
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
    reference_ = T(0);
    started_ = false;
  }

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    const T ticks = in[0];
    if (!std::isfinite(ticks)) {
      out[0] = sensing_detail::nan<T>();
      out[1] = sensing_detail::nan<T>();
      return;
    }
    if (!started_) {
      reference_ = ticks;
      started_ = true;
    }
    const T counted = ticks - reference_;
    out[0] = ticks_to_angle(counted, params.ticks_per_revolution);
    out[1] = ticks_to_distance(counted, params.ticks_per_revolution, params.wheel_radius);
  }

 private:
  T reference_ = T(0);
  bool started_ = false;
};

/// sensing.compass_heading: (field_x, field_y [T]) -> (heading [rad], field_strength [T]).
template <class T>
struct CompassHeadingModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T hard_iron_x = T(0);  // [T]
    T hard_iron_y = T(0);  // [T]
    T declination = T(0);  // [rad], positive east
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const T field_x = in[0] - params.hard_iron_x;
    const T field_y = in[1] - params.hard_iron_y;
    if (!(std::isfinite(field_x) && std::isfinite(field_y)) ||
        (field_x == T(0) && field_y == T(0))) {
      out[0] = sensing_detail::nan<T>();
      out[1] = sensing_detail::nan<T>();
      return;
    }
    const T magnetic = heading_from_field(field_x, field_y);
    out[0] = true_heading_from_magnetic(magnetic, params.declination);
    out[1] = std::hypot(field_x, field_y);
  }
};

/// sensing.inclinometer: (force_x, force_y, force_z [m/s^2]) -> (roll, pitch [rad]).
template <class T>
struct InclinometerModule {
  static constexpr std::size_t kInputs = 3;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {};
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    if (!(std::isfinite(in[0]) && std::isfinite(in[1]) && std::isfinite(in[2])) ||
        (in[0] == T(0) && in[1] == T(0) && in[2] == T(0))) {
      out[0] = sensing_detail::nan<T>();
      out[1] = sensing_detail::nan<T>();
      return;
    }
    const Tilt<T> tilt = tilt_from_specific_force(in[0], in[1], in[2]);
    out[0] = tilt.roll;
    out[1] = tilt.pitch;
  }
};

/// sensing.gyro_heading: (rate [rad/s]) -> (heading [rad], yaw_rate [rad/s]), trapezoid rule.
template <class T>
struct GyroHeadingModule {
  static constexpr std::size_t kInputs = 1;
  static constexpr std::size_t kOutputs = 2;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T bias = T(0);             // [rad/s]
    T scale_factor = T(0);     // relative error k of the reading (1 + k) w + b
    T initial_heading = T(0);  // [rad]
  };
  Params params{};

  void reset() noexcept {
    heading_ = math::wrap_angle(params.initial_heading);
    rate_ = T(0);
    elapsed_ = T(0);
    started_ = false;
  }

  void step(const Inputs& in, T dt, Outputs& out) noexcept {
    elapsed_ += dt;
    const T reading = in[0];
    if (!std::isfinite(reading)) {
      out[0] = sensing_detail::nan<T>();
      out[1] = sensing_detail::nan<T>();
      return;
    }
    const T rate = (reading - params.bias) / (T(1) + params.scale_factor);
    if (started_ && elapsed_ > T(0)) {
      heading_ = math::wrap_angle(heading_ + T(0.5) * elapsed_ * (rate_ + rate));
    }
    rate_ = rate;
    elapsed_ = T(0);
    started_ = true;
    out[0] = heading_;
    out[1] = rate;
  }

 private:
  T heading_ = T(0);
  T rate_ = T(0);
  T elapsed_ = T(0);
  bool started_ = false;
};

/// sensing.strapdown: (rate[3] [rad/s], specific_force[3] [m/s^2]) -> (roll, pitch, yaw
/// [rad], velocity[3] [m/s], position[3] [m], correction [rad]).
template <class T>
struct StrapdownModule {
  static constexpr std::size_t kRate = 0;
  static constexpr std::size_t kSpecificForce = 3;
  static constexpr std::size_t kInputs = 6;
  static constexpr std::size_t kRoll = 0;
  static constexpr std::size_t kPitch = 1;
  static constexpr std::size_t kYaw = 2;
  static constexpr std::size_t kVelocity = 3;
  static constexpr std::size_t kPosition = 6;
  static constexpr std::size_t kCorrection = 9;
  static constexpr std::size_t kOutputs = 10;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  using Vector = strapdown::Vector3<T>;
  struct Params {
    T initial_roll = T(0);   // [rad]
    T initial_pitch = T(0);  // [rad]
    T initial_yaw = T(0);    // [rad]
    T gravity = strapdown::Constants<T>::kStandardGravity;  // [m/s^2]
    T correction_weight = T(1);
    T correction_tolerance = T(0.2);                              // [m/s^2]
    T correction_minimum_angle = T(0.002);                        // [rad]
    T correction_fluctuation = std::numeric_limits<T>::infinity();  // [m/s^2]
  };
  Params params{};

  void reset() noexcept {
    attitude_ = strapdown::attitude_from_euler(params.initial_roll, params.initial_pitch,
                                               params.initial_yaw);
    velocity_ = Vector{};
    position_ = Vector{};
    elapsed_ = T(0);
    started_ = false;
  }

  void step(const Inputs& in, T dt, Outputs& out) noexcept {
    elapsed_ += dt;
    bool finite = true;
    for (std::size_t k = 0; k < kInputs; ++k) finite = finite && std::isfinite(in[k]);
    if (!finite) {
      out.fill(sensing_detail::nan<T>());
      return;
    }
    const Vector rate = {in[kRate], in[kRate + 1], in[kRate + 2]};
    const Vector force = {in[kSpecificForce], in[kSpecificForce + 1], in[kSpecificForce + 2]};
    const T elapsed = elapsed_;
    if (started_) {
      const T half = T(0.5) * elapsed;
      const Vector increment = {(rate[0] + rate_[0]) * half, (rate[1] + rate_[1]) * half,
                                (rate[2] + rate_[2]) * half};
      const T angle = strapdown::norm(increment);
      if (angle > T(0)) {
        const Vector world_axis = strapdown::multiply(attitude_, increment);
        attitude_ = strapdown::multiply(strapdown::rotation_about_axis(world_axis, angle),
                                        attitude_);
        strapdown::orthonormalise(attitude_);
      }
    }
    const T correction = correct(force);
    const Vector measured = strapdown::multiply(attitude_, force);
    const Vector gravity = {T(0), T(0), params.gravity};
    Vector acceleration{};
    for (std::size_t i = 0; i < 3; ++i) acceleration[i] = measured[i] - gravity[i];
    if (started_) {
      const Vector previous_velocity = velocity_;
      const T half = T(0.5) * elapsed;
      for (std::size_t i = 0; i < 3; ++i) {
        velocity_[i] += half * (acceleration[i] + acceleration_[i]);
      }
      for (std::size_t i = 0; i < 3; ++i) {
        position_[i] += half * (velocity_[i] + previous_velocity[i]);
      }
    }
    rate_ = rate;
    force_ = force;
    acceleration_ = acceleration;
    elapsed_ = T(0);
    started_ = true;
    const strapdown::Euler<T> euler = strapdown::euler_from_attitude(attitude_);
    out[kRoll] = euler.roll;
    out[kPitch] = euler.pitch;
    out[kYaw] = euler.yaw;
    for (std::size_t i = 0; i < 3; ++i) {
      out[kVelocity + i] = velocity_[i];
      out[kPosition + i] = position_[i];
    }
    out[kCorrection] = correction;
  }

 private:
  // Gravity correction (eqs. 4.26-4.29 with f_w = B a_b); returns the angle turned [rad].
  T correct(const Vector& force) noexcept {
    const T weight = params.correction_weight;
    if (!(weight > T(0))) return T(0);
    if (started_) {
      const Vector change = {force[0] - force_[0], force[1] - force_[1], force[2] - force_[2]};
      if (strapdown::norm(change) > params.correction_fluctuation) return T(0);
    }
    const Vector force_world = strapdown::multiply(attitude_, force);
    const T magnitude = strapdown::norm(force_world);
    if (magnitude == T(0) || std::fabs(magnitude - params.gravity) > params.correction_tolerance)
      return T(0);
    const T cosine = force_world[2] / magnitude;
    const T angle = std::acos(std::max(T(-1), std::min(T(1), cosine)));
    if (!(angle > params.correction_minimum_angle)) return T(0);
    const T turn = weight * angle;
    const Vector axis = {force_world[1], -force_world[0], T(0)};
    attitude_ = strapdown::multiply(strapdown::rotation_about_axis(axis, turn), attitude_);
    return turn;
  }

  strapdown::Matrix3<T> attitude_ = strapdown::identity<T>();
  Vector velocity_{};
  Vector position_{};
  Vector rate_{};
  Vector force_{};
  Vector acceleration_{};
  T elapsed_ = T(0);
  bool started_ = false;
};

/// Range of one ultrasonic echo, L = c t / 2; +inf at or beyond max_range, NaN for a
/// non-finite or negative time or a speed that is not finite and positive.
template <class T>
T sonar_range(T time_of_flight, T speed, T max_range) noexcept {
  if (!(std::isfinite(time_of_flight) && time_of_flight >= T(0) && std::isfinite(speed) &&
        speed > T(0)))
    return sensing_detail::nan<T>();
  const T distance = range_from_time_of_flight(time_of_flight, speed);
  return distance >= max_range ? sensing_detail::infinity<T>() : distance;
}

/// sensing.infrared_range: (spot_position [m]) -> (range [m]).
template <class T>
struct InfraredRangeModule {
  static constexpr std::size_t kInputs = 1;
  static constexpr std::size_t kOutputs = 1;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T focal_length = T(0.01);  // [m]
    T baseline = T(0.02);      // [m]
    T max_range = T(0.8);      // [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const T spot = in[0];
    if (!std::isfinite(spot)) {
      out[0] = sensing_detail::nan<T>();
      return;
    }
    const T distance = triangulation_range(spot, params.focal_length, params.baseline);
    out[0] = distance >= params.max_range ? sensing_detail::infinity<T>() : distance;
  }
};

/// sensing.sonar_range: (time_of_flight [s], temperature [degC]) -> (range [m]).
template <class T>
struct SonarRangeModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 1;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T max_range = T(10.5);  // [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    out[0] = sonar_range(in[0], speed_of_sound(in[1]), params.max_range);
  }
};

/// sensing.sonar_ring: (times_of_flight[Count] [s], temperature [degC]) -> (ranges[Count]).
template <class T, std::size_t Count>
struct SonarRingModule {
  static constexpr std::size_t kTimesOfFlight = 0;
  static constexpr std::size_t kTemperature = Count;
  static constexpr std::size_t kInputs = Count + 1;
  static constexpr std::size_t kOutputs = Count;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T max_range = T(10.5);  // [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const T speed = speed_of_sound(in[kTemperature]);
    for (std::size_t k = 0; k < Count; ++k) {
      out[k] = sonar_range(in[kTimesOfFlight + k], speed, params.max_range);
    }
  }
};

/// sensing.laser_range: (time_of_flight [s]) -> (range [m]).
template <class T>
struct LaserRangeModule {
  static constexpr std::size_t kInputs = 1;
  static constexpr std::size_t kOutputs = 1;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T max_range = T(8);  // [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const T time_of_flight = in[0];
    if (!(std::isfinite(time_of_flight) && time_of_flight >= T(0))) {
      out[0] = sensing_detail::nan<T>();
      return;
    }
    const T distance = range_from_pulse_time(time_of_flight);
    out[0] = distance >= params.max_range ? sensing_detail::infinity<T>() : distance;
  }
};

/// sensing.scan_points: (ranges[Beams] [m]) -> (x[Beams], y[Beams] [m]) in the body frame.
template <class T, std::size_t Beams>
struct ScanPointsModule {
  static constexpr std::size_t kInputs = Beams;
  static constexpr std::size_t kX = 0;
  static constexpr std::size_t kY = Beams;
  static constexpr std::size_t kOutputs = 2 * Beams;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T first_angle = -T(0.5) * SensingConstants<T>::kPi;          // [rad]
    T angle_increment = SensingConstants<T>::kPi / T(360);       // [rad]
    T mount_x = T(0);                                            // [m]
    T mount_y = T(0);                                            // [m]
    T mount_yaw = T(0);                                          // [rad]
    T max_range = T(8);                                          // [m]
  };
  Params params{};

  void reset() noexcept {}

  void step(const Inputs& in, T /*dt*/, Outputs& out) const noexcept {
    const T cosine = std::cos(params.mount_yaw);
    const T sine = std::sin(params.mount_yaw);
    for (std::size_t i = 0; i < Beams; ++i) {
      const T range = in[i];
      if (!(std::isfinite(range) && range >= T(0) && range < params.max_range)) {
        out[kX + i] = sensing_detail::nan<T>();
        out[kY + i] = sensing_detail::nan<T>();
        continue;
      }
      const T angle = static_cast<T>(i) * params.angle_increment + params.first_angle;
      const T scan_x = range * std::cos(angle);
      const T scan_y = range * std::sin(angle);
      out[kX + i] = (scan_x * cosine - scan_y * sine) + params.mount_x;
      out[kY + i] = (scan_x * sine + scan_y * cosine) + params.mount_y;
    }
  }
};

}  // namespace skills
}  // namespace ib2c
