// Filter modules of ib2c.library.localization.skills_pose and .skills_filters, header-only C++17.
//
// localization.ekf (PoseEkfModule), localization.kalman (LinearKalmanModule) and
// localization.corridor_filter (CorridorFilterModule), with the same operations in the same
// order as the Python modules. Params are read every step, so live tuning takes effect at
// once; the initial values are taken on the first step after reset(). Nothing allocates.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/skills/ekf.hpp"
#include "ib2c/skills/kalman.hpp"

namespace ib2c {
namespace skills {

namespace localization_detail {

/// An array with every element `value` (a vector param's scalar default).
template <class T, std::size_t N>
constexpr std::array<T, N> filled(T value) noexcept {
  std::array<T, N> result{};
  for (std::size_t i = 0; i < N; ++i) result[i] = value;
  return result;
}

}  // namespace localization_detail

/// Network module localization.ekf:
/// (v, omega, heading, fix_x, fix_y, landmark_x, landmark_y, landmark_range,
///  landmark_bearing, start_x, start_y, start_theta, fix_sigma) -> (x, y, theta, sigma_x,
///  sigma_y, sigma_theta). Fixes apply only when all their inputs are finite and d2 <= gate
/// (the position fix with sigma fix_sigma when positive and finite, else position_sigma, and
/// with considered_heading >= 0.5 correcting x and y alone, the Schmidt update); a
/// non-finite v or omega holds the pose; the start pose is taken on the first step after
/// reset (NaN outputs while it is not finite).
template <class T>
struct PoseEkfModule {
  static constexpr std::size_t kInputs = 13;
  static constexpr std::size_t kOutputs = 6;
  static constexpr std::size_t kSpeed = 0, kTurnRate = 1, kHeading = 2, kFixX = 3, kFixY = 4,
                               kLandmarkX = 5, kLandmarkY = 6, kLandmarkRange = 7,
                               kLandmarkBearing = 8, kStartX = 9, kStartY = 10,
                               kStartTheta = 11, kFixSigma = 12;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T speed_sigma = T(0.05);             // [m/s]
    T turn_rate_sigma = T(0.05);         // [rad/s]
    T heading_sigma = T(0.05);           // [rad]
    T position_sigma = T(1.0);           // [m]
    T range_sigma = T(0.1);              // [m]
    T bearing_sigma = T(0.05);           // [rad]
    T initial_position_sigma = T(0.5);   // [m]
    T initial_heading_sigma = T(0.2);    // [rad]
    T position_process_sigma = T(0);     // [m] per prediction
    T heading_process_sigma = T(0);      // [rad] per prediction
    T considered_heading = T(1);         // 1: a position fix leaves theta alone [1]
    T gate = std::numeric_limits<T>::infinity();
  };
  Params params{};

  void reset() noexcept { started_ = false; }

  void step(const Inputs& in, T dt, Outputs& out) noexcept {
    if (!started_) {
      if (!(std::isfinite(in[kStartX]) && std::isfinite(in[kStartY]) &&
            std::isfinite(in[kStartTheta]))) {
        for (std::size_t k = 0; k < kOutputs; ++k)
          out[k] = std::numeric_limits<T>::quiet_NaN();
        return;
      }
      const T position = params.initial_position_sigma;
      const T heading = params.initial_heading_sigma;
      filter_.reset(in[kStartX], in[kStartY], in[kStartTheta], position * position,
                    heading * heading);
      started_ = true;
    } else if (std::isfinite(in[kSpeed]) && std::isfinite(in[kTurnRate])) {
      filter_.speed_sigma = params.speed_sigma;
      filter_.turn_rate_sigma = params.turn_rate_sigma;
      const T slip = params.position_process_sigma;
      const T drift = params.heading_process_sigma;
      filter_.process_noise[0][0] = slip * slip;
      filter_.process_noise[1][1] = slip * slip;
      filter_.process_noise[2][2] = drift * drift;
      filter_.predict(in[kSpeed], in[kTurnRate], dt);
    }
    const T gate = params.gate;
    if (std::isfinite(in[kHeading]))
      filter_.update_heading(in[kHeading], params.heading_sigma, gate);
    if (std::isfinite(in[kFixX]) && std::isfinite(in[kFixY])) {
      T sigma = in[kFixSigma];
      if (!(std::isfinite(sigma) && sigma > T(0))) sigma = params.position_sigma;
      const Matrix<T, 2, 2> fix{{{sigma * sigma, T(0)}, {T(0), sigma * sigma}}};
      filter_.update_position(in[kFixX], in[kFixY], fix, gate,
                              params.considered_heading >= T(0.5));
    }
    if (std::isfinite(in[kLandmarkX]) && std::isfinite(in[kLandmarkY]) &&
        std::isfinite(in[kLandmarkRange]) && std::isfinite(in[kLandmarkBearing]))
      filter_.update_landmark(in[kLandmarkX], in[kLandmarkY], in[kLandmarkRange],
                              in[kLandmarkBearing], params.range_sigma, params.bearing_sigma,
                              gate);
    out[0] = filter_.state[0];
    out[1] = filter_.state[1];
    out[2] = filter_.state[2];
    out[3] = std::sqrt(filter_.covariance[0][0]);
    out[4] = std::sqrt(filter_.covariance[1][1]);
    out[5] = std::sqrt(filter_.covariance[2][2]);
  }

 private:
  OdometryEkf<T> filter_{};
  bool started_ = false;
};

/// Network module localization.kalman: (u[Controls], z[Measurements]) -> (x[States],
/// sigma[States]). Matrices row-major; Q and R diagonal. Per step: initial values on the
/// first step after reset, correction with z (all finite, d2 <= gate), outputs, prediction
/// with u (all finite) for the next step.
template <class T, std::size_t States, std::size_t Controls, std::size_t Measurements,
          std::size_t TransitionElements, std::size_t ControlElements,
          std::size_t ObservationElements>
struct LinearKalmanModule {
  static_assert(TransitionElements == States * States,
                "transition_elements must equal states * states");
  static_assert(ControlElements == States * Controls,
                "control_elements must equal states * controls");
  static_assert(ObservationElements == Measurements * States,
                "observation_elements must equal measurements * states");
  static constexpr int kStates = static_cast<int>(States);
  static constexpr int kControls = static_cast<int>(Controls);
  static constexpr int kMeasurements = static_cast<int>(Measurements);
  static constexpr std::size_t kInputs = Controls + Measurements;
  static constexpr std::size_t kOutputs = 2 * States;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  template <std::size_t N>
  static constexpr std::array<T, N> filled(T value) noexcept {
    return localization_detail::filled<T, N>(value);
  }
  struct Params {
    std::array<T, TransitionElements> transition = filled<TransitionElements>(T(0));
    std::array<T, ControlElements> control = filled<ControlElements>(T(0));
    std::array<T, ObservationElements> observation = filled<ObservationElements>(T(0));
    std::array<T, States> process_variance = filled<States>(T(1e-5));
    std::array<T, Measurements> measurement_variance = filled<Measurements>(T(1));
    std::array<T, States> initial_state = filled<States>(T(0));
    std::array<T, States> initial_variance = filled<States>(T(1));
    T gate = std::numeric_limits<T>::infinity();
  };
  Params params{};

  void reset() noexcept { started_ = false; }

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    if (!started_) {
      filter_.covariance = Matrix<T, kStates, kStates>{};
      for (std::size_t i = 0; i < States; ++i) {
        filter_.state[i] = params.initial_state[i];
        filter_.covariance[i][i] = params.initial_variance[i];
      }
      started_ = true;
    }
    load_model();
    bool measured = true;
    for (std::size_t i = 0; i < Measurements; ++i) {
      z_[i] = in[Controls + i];
      if (!std::isfinite(z_[i])) measured = false;
    }
    if (measured) filter_.update(z_, filter_.measurement_noise, params.gate);
    for (std::size_t i = 0; i < States; ++i) {
      out[i] = filter_.state[i];
      out[States + i] = std::sqrt(filter_.covariance[i][i]);
    }
    bool controlled = true;
    for (std::size_t i = 0; i < Controls; ++i) {
      u_[i] = in[i];
      if (!std::isfinite(u_[i])) controlled = false;
    }
    if (controlled) filter_.predict(u_);
  }

 private:
  void load_model() noexcept {
    for (std::size_t i = 0; i < States; ++i) {
      for (std::size_t j = 0; j < States; ++j)
        filter_.transition[i][j] = params.transition[i * States + j];
      for (std::size_t j = 0; j < Controls; ++j)
        filter_.control[i][j] = params.control[i * Controls + j];
      filter_.process_noise[i][i] = params.process_variance[i];
    }
    for (std::size_t i = 0; i < Measurements; ++i) {
      for (std::size_t j = 0; j < States; ++j)
        filter_.observation[i][j] = params.observation[i * States + j];
      filter_.measurement_noise[i][i] = params.measurement_variance[i];
    }
  }

  KalmanFilter<T, kStates, kMeasurements, kControls> filter_{};
  Vector<T, kMeasurements> z_{};
  Vector<T, kControls> u_{};
  bool started_ = false;
};

/// Network module localization.corridor_filter: (position, visible) -> (position, speed,
/// sigma_position, sigma_speed); A = [[1, dt], [0, 1]], H = [1 0] (book 4.72-4.76).
template <class T>
struct CorridorFilterModule {
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kOutputs = 4;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params {
    T measurement_variance = T(1);          // [m^2]
    T hidden_variance = T(10);              // [m^2]
    T position_process_variance = T(1e-5);  // [m^2]
    T speed_process_variance = T(1e-5);     // [m^2/s^2]
    T initial_position = T(0);              // [m]
    T initial_speed = T(0);                 // [m/s]
    T initial_position_variance = T(1);     // [m^2]
    T initial_speed_variance = T(1);        // [m^2/s^2]
    T gate = std::numeric_limits<T>::infinity();
  };
  Params params{};

  void reset() noexcept { started_ = false; }

  void step(const Inputs& in, T dt, Outputs& out) noexcept {
    if (!started_) {
      filter_.transition = {{{T(1), dt}, {T(0), T(1)}}};
      filter_.observation = {{{T(1), T(0)}}};
      filter_.state = {params.initial_position, params.initial_speed};
      filter_.covariance = {{{params.initial_position_variance, T(0)},
                             {T(0), params.initial_speed_variance}}};
      started_ = true;
    }
    filter_.transition[0][1] = dt;
    filter_.process_noise[0][0] = params.position_process_variance;
    filter_.process_noise[1][1] = params.speed_process_variance;
    if (std::isfinite(in[0])) {
      const Matrix<T, 1, 1> noise{
          {{in[1] >= T(0.5) ? params.measurement_variance : params.hidden_variance}}};
      const Vector<T, 1> measurement{in[0]};
      filter_.update(measurement, noise, params.gate);
    }
    out[0] = filter_.state[0];
    out[1] = filter_.state[1];
    out[2] = std::sqrt(filter_.covariance[0][0]);
    out[3] = std::sqrt(filter_.covariance[1][1]);
    filter_.predict();
  }

 private:
  KalmanFilter<T, 2, 1, 1> filter_{};
  bool started_ = false;
};

}  // namespace skills
}  // namespace ib2c
