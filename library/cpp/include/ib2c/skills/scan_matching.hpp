// Scan matching in the loop, header-only C++17: odometry corrected by point-to-point ICP
// against a keyframe scan (book 6.2.2, eqs. 6.16-6.30, the 2-D closed form).
//
// Mirrors ib2c.library.slam.skills_scan_matching operation for operation, so doubles agree
// with the Python class to rounding (its docstring states the algorithm). Nearest neighbours
// come from a k-d tree over the keyframe, built in place by nth_element when the keyframe is
// replaced; it is exact, and of equally near points it returns the lowest index, as the
// Python class does. Every buffer has the capacity Beams; nothing allocates, every function
// is noexcept.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/skills/feature_modules.hpp"
#include "ib2c/skills/scan_modules.hpp"

namespace ib2c {
namespace skills {

namespace slam {

/// Exact nearest neighbour among up to Capacity planar points, a k-d tree split alternately
/// on x and y at the median of each range; ties go to the lowest point index. The tree holds
/// only the point order, so the caller passes the same coordinate arrays to build and query
/// (and a copied module stays valid).
template <class T, std::size_t Capacity>
class KdTree2 {
 public:
  /// Build over the points (x[i], y[i]), i < count.
  void build(const std::array<T, Capacity>& x, const std::array<T, Capacity>& y,
             std::size_t count) noexcept {
    count_ = count;
    for (std::size_t i = 0; i < count; ++i) index_[i] = i;
    build_range(x, y, 0, count, 0);
  }

  std::size_t size() const noexcept { return count_; }

  /// Index of the point of (x, y) nearest (qx, qy); the tree must hold a point.
  std::size_t nearest(const std::array<T, Capacity>& x, const std::array<T, Capacity>& y, T qx,
                      T qy) const noexcept {
    T best = std::numeric_limits<T>::infinity();
    std::size_t best_index = Capacity;
    search(x, y, 0, count_, 0, qx, qy, best, best_index);
    return best_index;
  }

 private:
  void build_range(const std::array<T, Capacity>& x, const std::array<T, Capacity>& y,
                   std::size_t low, std::size_t high, int axis) noexcept {
    if (high - low <= 1) return;
    const std::size_t middle = low + (high - low) / 2;
    const std::array<T, Capacity>& key = axis == 0 ? x : y;
    std::nth_element(index_.begin() + low, index_.begin() + middle, index_.begin() + high,
                     [&key](std::size_t a, std::size_t b) {
                       return key[a] < key[b] || (key[a] == key[b] && a < b);
                     });
    build_range(x, y, low, middle, 1 - axis);
    build_range(x, y, middle + 1, high, 1 - axis);
  }

  void search(const std::array<T, Capacity>& x, const std::array<T, Capacity>& y,
              std::size_t low, std::size_t high, int axis, T qx, T qy, T& best,
              std::size_t& best_index) const noexcept {
    if (low >= high) return;
    const std::size_t middle = low + (high - low) / 2;
    const std::size_t point = index_[middle];
    const T dx = x[point] - qx;
    const T dy = y[point] - qy;
    const T squared = dx * dx + dy * dy;
    if (squared < best || (squared == best && point < best_index)) {
      best = squared;
      best_index = point;
    }
    const T offset = axis == 0 ? qx - x[point] : qy - y[point];
    // the far side may hold an equally near point with a lower index, hence <=
    const bool left_first = offset < T(0);
    if (left_first) {
      search(x, y, low, middle, 1 - axis, qx, qy, best, best_index);
    } else {
      search(x, y, middle + 1, high, 1 - axis, qx, qy, best, best_index);
    }
    if (offset * offset <= best) {
      if (left_first) {
        search(x, y, middle + 1, high, 1 - axis, qx, qy, best, best_index);
      } else {
        search(x, y, low, middle, 1 - axis, qx, qy, best, best_index);
      }
    }
  }

  std::size_t count_ = 0;
  std::array<std::size_t, Capacity> index_{};
};

/// A planar rigid motion m = R(theta) d + (x, y).
template <class T>
struct Motion {
  T theta = T(0);  // [rad]
  T x = T(0);      // [m]
  T y = T(0);      // [m]
};

/// The closed-form 2-D alignment of the paired points (flag[i]) of d onto m[nearest[i]]:
/// theta = atan2(sum(x~ y~' - y~ x~'), sum(x~ x~' + y~ y~')), T = m_mean - R d_mean, with the
/// centred sums expanded as sum(x x') - n x_mean x'_mean, as in Python's planar_alignment.
template <class T, std::size_t Capacity>
Motion<T> planar_alignment(const std::array<T, Capacity>& model_x,
                           const std::array<T, Capacity>& model_y,
                           const std::array<T, Capacity>& data_x,
                           const std::array<T, Capacity>& data_y,
                           const std::array<std::size_t, Capacity>& nearest,
                           const std::array<bool, Capacity>& flag, std::size_t count) noexcept {
  std::size_t n = 0;
  T smx = T(0), smy = T(0), sdx = T(0), sdy = T(0);
  T sxx = T(0), syy = T(0), sxy = T(0), syx = T(0);
  for (std::size_t i = 0; i < count; ++i) {
    if (!flag[i]) continue;
    const T mx = model_x[nearest[i]];
    const T my = model_y[nearest[i]];
    const T dx = data_x[i];
    const T dy = data_y[i];
    smx += mx;
    smy += my;
    sdx += dx;
    sdy += dy;
    sxx += dx * mx;
    syy += dy * my;
    sxy += dx * my;
    syx += dy * mx;
    ++n;
  }
  const T size = T(n);
  const T mx = smx / size, my = smy / size, dx = sdx / size, dy = sdy / size;
  const T cxx = sxx - size * dx * mx;
  const T cyy = syy - size * dy * my;
  const T cxy = sxy - size * dx * my;
  const T cyx = syx - size * dy * mx;
  Motion<T> motion;
  motion.theta = std::atan2(cxy - cyx, cxx + cyy);
  const T c = std::cos(motion.theta), s = std::sin(motion.theta);
  motion.x = mx - (c * dx - s * dy);
  motion.y = my - (s * dx + c * dy);
  return motion;
}

}  // namespace slam

/// Network module slam.scan_matcher: (ranges[Beams], x, y, theta) -> (x, y, theta, mse,
/// matched_fraction); see ib2c.library.slam.skills_scan_matching.
template <class T, std::size_t Beams>
struct ScanMatcherModule {
  static constexpr std::size_t kInputs = Beams + 3;
  static constexpr std::size_t kOutputs = 5;
  static constexpr std::size_t kMinPairs = 3;
  static constexpr std::size_t kMaxIterations = 200;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : scan::ScanGeometry<T> {
    T max_range = ScanConstants<T>::kInfinity;  // [m]
    T max_pair_distance = T(0.3);               // [m]
    T iterations = T(20);                       // [1]
    T mse_threshold = T(1e-6);                  // [m^2]
    T accept_mse = T(0.01);                     // [m^2]
    T accept_fraction = T(0.5);                 // [1]
    T keyframe_distance = T(0.5);               // [m]
    T keyframe_angle = T(0.3);                  // [rad]
  };
  Params params{};

  void reset() noexcept {
    started_ = false;
    pose_ = odometry_ = key_pose_ = Pose{};
    key_count_ = 0;
  }

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    for (std::size_t i = 0; i < Beams; ++i) ranges_[i] = in[i];
    points_.update(ranges_, params.first_angle, params.angle_increment, params.mount_x,
                   params.mount_y, params.mount_yaw, params.max_range);
    std::size_t count = 0;
    for (std::size_t i = 0; i < Beams; ++i) {
      if (!points_.valid[i]) continue;
      body_x_[count] = points_.x[i];
      body_y_[count] = points_.y[i];
      ++count;
    }
    const Pose odometry{in[Beams], in[Beams + 1], in[Beams + 2]};
    T mse = ScanConstants<T>::kNaN;
    T fraction = ScanConstants<T>::kNaN;
    if (!started_) {
      pose_ = odometry;
      started_ = true;
    } else {
      const Pose predicted = predict(odometry);
      std::size_t pairs = 0;
      const Pose aligned = align(predicted, count, pairs, mse);
      if (count > 0) fraction = T(pairs) / T(count);
      const bool good = pairs >= kMinPairs && mse <= params.accept_mse &&
                        fraction >= params.accept_fraction;
      pose_ = good ? aligned : predicted;
    }
    odometry_ = odometry;
    update_keyframe(count);
    out[0] = pose_.x;
    out[1] = pose_.y;
    out[2] = pose_.theta;
    out[3] = mse;
    out[4] = fraction;
  }

 private:
  struct Pose {
    T x = T(0);      // [m]
    T y = T(0);      // [m]
    T theta = T(0);  // [rad]
  };

  Pose predict(const Pose& odometry) const noexcept {
    T c = std::cos(odometry_.theta), s = std::sin(odometry_.theta);
    const T dx = odometry.x - odometry_.x;
    const T dy = odometry.y - odometry_.y;
    const T forward = c * dx + s * dy;
    const T left = -s * dx + c * dy;
    c = std::cos(pose_.theta);
    s = std::sin(pose_.theta);
    return Pose{pose_.x + (c * forward - s * left), pose_.y + (s * forward + c * left),
                pose_.theta + (odometry.theta - odometry_.theta)};
  }

  /// Pair the placed points moved by `motion` with the keyframe; pairs and their MSE.
  void pair(std::size_t count, const slam::Motion<T>& motion, std::size_t& pairs,
            T& mse) noexcept {
    const T c = std::cos(motion.theta), s = std::sin(motion.theta);
    const T limit = params.max_pair_distance * params.max_pair_distance;
    T sum = T(0);
    pairs = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const T mx = c * placed_x_[i] - s * placed_y_[i] + motion.x;
      const T my = s * placed_x_[i] + c * placed_y_[i] + motion.y;
      const std::size_t k = tree_.nearest(key_x_, key_y_, mx, my);
      nearest_[i] = k;
      const T ex = key_x_[k] - mx;
      const T ey = key_y_[k] - my;
      const T squared = ex * ex + ey * ey;
      paired_[i] = squared <= limit;
      if (paired_[i]) {
        sum += squared;
        ++pairs;
      }
    }
    mse = pairs > 0 ? sum / T(pairs) : ScanConstants<T>::kNaN;
  }

  Pose align(const Pose& predicted, std::size_t count, std::size_t& pairs, T& mse) noexcept {
    pairs = 0;
    mse = ScanConstants<T>::kNaN;
    if (count == 0 || key_count_ == 0) return predicted;
    const T c = std::cos(predicted.theta), s = std::sin(predicted.theta);
    for (std::size_t i = 0; i < count; ++i) {
      placed_x_[i] = c * body_x_[i] - s * body_y_[i] + predicted.x;
      placed_y_[i] = s * body_x_[i] + c * body_y_[i] + predicted.y;
    }
    slam::Motion<T> motion{};
    pair(count, motion, pairs, mse);
    const std::size_t cap = scan::whole(params.iterations, 0, kMaxIterations);
    std::size_t done = 0;
    while (pairs >= kMinPairs && !(mse <= params.mse_threshold) && done < cap) {
      motion = slam::planar_alignment(key_x_, key_y_, placed_x_, placed_y_, nearest_, paired_,
                                      count);
      ++done;
      pair(count, motion, pairs, mse);
    }
    const T mc = std::cos(motion.theta), ms = std::sin(motion.theta);
    return Pose{mc * predicted.x - ms * predicted.y + motion.x,
                ms * predicted.x + mc * predicted.y + motion.y, predicted.theta + motion.theta};
  }

  void update_keyframe(std::size_t count) noexcept {
    if (key_count_ >= kMinPairs &&
        !(std::hypot(pose_.x - key_pose_.x, pose_.y - key_pose_.y) > params.keyframe_distance) &&
        !(std::fabs(pose_.theta - key_pose_.theta) > params.keyframe_angle))
      return;
    const T c = std::cos(pose_.theta), s = std::sin(pose_.theta);
    for (std::size_t i = 0; i < count; ++i) {
      key_x_[i] = c * body_x_[i] - s * body_y_[i] + pose_.x;
      key_y_[i] = s * body_x_[i] + c * body_y_[i] + pose_.y;
    }
    key_count_ = count;
    key_pose_ = pose_;
    tree_.build(key_x_, key_y_, count);
  }

  bool started_ = false;
  Pose pose_{};
  Pose odometry_{};
  Pose key_pose_{};
  std::size_t key_count_ = 0;
  std::array<T, Beams> ranges_{};
  scan::ScanPoints<T, Beams> points_{};
  std::array<T, Beams> body_x_{};
  std::array<T, Beams> body_y_{};
  std::array<T, Beams> placed_x_{};
  std::array<T, Beams> placed_y_{};
  std::array<T, Beams> key_x_{};
  std::array<T, Beams> key_y_{};
  std::array<std::size_t, Beams> nearest_{};
  std::array<bool, Beams> paired_{};
  slam::KdTree2<T, Beams> tree_{};
};

}  // namespace skills
}  // namespace ib2c
