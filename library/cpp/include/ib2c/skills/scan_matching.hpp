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

/// Exact nearest neighbour among up to Capacity planar points: a k-d tree split at the
/// median of each range, on the axis along which the range spreads more (walls parallel to an
/// axis would make the other split useless), down to buckets of kBucket points; ties go to
/// the lowest point index. The tree keeps its own copy of the points in tree order (contiguous
/// buckets), so a copied module stays valid.
template <class T, std::size_t Capacity>
class KdTree2 {
 public:
  static constexpr std::size_t kBucket = 8;

  /// Build over the points (x[i], y[i]), i < count.
  void build(const std::array<T, Capacity>& x, const std::array<T, Capacity>& y,
             std::size_t count) noexcept {
    count_ = count;
    for (std::size_t i = 0; i < count; ++i) index_[i] = i;
    build_range(x, y, 0, count);
    for (std::size_t j = 0; j < count; ++j) {
      x_[j] = x[index_[j]];
      y_[j] = y[index_[j]];
      position_[index_[j]] = j;
    }
  }

  std::size_t size() const noexcept { return count_; }

  /// Where point `point` sits in tree order: near points have near positions.
  std::size_t position(std::size_t point) const noexcept { return position_[point]; }

  /// Index of the point nearest (qx, qy); the tree must hold a point. A `hint` (e.g. the
  /// previous iteration's neighbour; Capacity for none) with its coordinates only starts the
  /// search with a small bound: the answer is the same, found faster.
  std::size_t nearest(T qx, T qy, std::size_t hint = Capacity, T hint_x = T(0),
                      T hint_y = T(0)) const noexcept {
    T best = std::numeric_limits<T>::infinity();
    std::size_t best_index = Capacity;
    if (hint < count_) {
      const T dx = hint_x - qx;
      const T dy = hint_y - qy;
      best = dx * dx + dy * dy;
      best_index = hint;
    }
    search(0, count_, qx, qy, best, best_index);
    return best_index;
  }

 private:
  void build_range(const std::array<T, Capacity>& x, const std::array<T, Capacity>& y,
                   std::size_t low, std::size_t high) noexcept {
    if (high - low <= kBucket) return;
    const std::size_t middle = low + (high - low) / 2;
    T x_low = x[index_[low]], x_high = x_low, y_low = y[index_[low]], y_high = y_low;
    for (std::size_t j = low + 1; j < high; ++j) {
      const T px = x[index_[j]], py = y[index_[j]];
      if (px < x_low) x_low = px;
      if (px > x_high) x_high = px;
      if (py < y_low) y_low = py;
      if (py > y_high) y_high = py;
    }
    const bool on_x = x_high - x_low >= y_high - y_low;
    const std::array<T, Capacity>& key = on_x ? x : y;
    std::nth_element(index_.begin() + low, index_.begin() + middle, index_.begin() + high,
                     [&key](std::size_t a, std::size_t b) {
                       return key[a] < key[b] || (key[a] == key[b] && a < b);
                     });
    // the children reorder [middle, high), so the split is kept apart; every range split
    // has more than kBucket points, hence a middle of its own
    split_[middle] = key[index_[middle]];
    on_x_[middle] = on_x;
    build_range(x, y, low, middle);
    build_range(x, y, middle, high);
  }

  void search(std::size_t low, std::size_t high, T qx, T qy, T& best,
              std::size_t& best_index) const noexcept {
    if (high - low <= kBucket) {
      for (std::size_t j = low; j < high; ++j) {
        const T dx = x_[j] - qx;
        const T dy = y_[j] - qy;
        const T squared = dx * dx + dy * dy;
        if (squared < best || (squared == best && index_[j] < best_index)) {
          best = squared;
          best_index = index_[j];
        }
      }
      return;
    }
    const std::size_t middle = low + (high - low) / 2;
    // [low, middle) lies at or below the split, [middle, high) at or above it
    const T offset = (on_x_[middle] ? qx : qy) - split_[middle];
    const bool below_first = offset < T(0);
    if (below_first) {
      search(low, middle, qx, qy, best, best_index);
    } else {
      search(middle, high, qx, qy, best, best_index);
    }
    // the far side may hold an equally near point with a lower index, hence <=
    if (offset * offset <= best) {
      if (below_first) {
        search(middle, high, qx, qy, best, best_index);
      } else {
        search(low, middle, qx, qy, best, best_index);
      }
    }
  }

  std::size_t count_ = 0;
  std::array<std::size_t, Capacity> index_{};
  std::array<T, Capacity> x_{};
  std::array<T, Capacity> y_{};
  std::array<T, Capacity> split_{};
  std::array<bool, Capacity> on_x_{};
  std::array<std::size_t, Capacity> position_{};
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

/// Point-to-point ICP of up to Capacity data points onto up to Capacity model points: pair
/// each moved data point with its nearest model point, drop pairs farther than max_distance,
/// solve the closed form from the original data points, until the pairs' MSE is at most
/// mse_threshold or `cap` alignments were made (the loop of
/// ib2c.library.slam.skills_scan_matching and of the book's 6.2.2).
template <class T, std::size_t Capacity>
struct PointIcp {
  static constexpr std::size_t kMinPairs = 3;
  std::array<T, Capacity> model_x{};
  std::array<T, Capacity> model_y{};
  std::size_t model_count = 0;
  std::array<std::size_t, Capacity> nearest{};
  std::array<bool, Capacity> paired{};
  std::array<std::size_t, Capacity> order{};  // data points in the tree order of their pairs
  KdTree2<T, Capacity> tree{};

  /// Index the model after model_x, model_y and model_count were written.
  void build() noexcept { tree.build(model_x, model_y, model_count); }

  /// Pair the data moved by `motion`. `warm` visits the points in `order` and starts each
  /// search at the last neighbour: neighbouring queries then take neighbouring paths through
  /// the tree, which the branch predictor and the caches reward; the pairs are the same.
  void pair(const std::array<T, Capacity>& x, const std::array<T, Capacity>& y,
            std::size_t count, const Motion<T>& motion, T max_distance, bool warm,
            std::size_t& pairs, T& mse) noexcept {
    const T c = std::cos(motion.theta), s = std::sin(motion.theta);
    const T limit = max_distance * max_distance;
    T sum = T(0);
    pairs = 0;
    for (std::size_t r = 0; r < count; ++r) {
      const std::size_t i = warm ? order[r] : r;
      const T mx = c * x[i] - s * y[i] + motion.x;
      const T my = s * x[i] + c * y[i] + motion.y;
      const std::size_t hint = warm ? nearest[i] : Capacity;
      const std::size_t k = hint < model_count
                                ? tree.nearest(mx, my, hint, model_x[hint], model_y[hint])
                                : tree.nearest(mx, my);
      nearest[i] = k;
      const T ex = model_x[k] - mx;
      const T ey = model_y[k] - my;
      const T squared = ex * ex + ey * ey;
      paired[i] = squared <= limit;
      if (paired[i]) {
        sum += squared;
        ++pairs;
      }
    }
    mse = pairs > 0 ? sum / T(pairs) : std::numeric_limits<T>::quiet_NaN();
  }

  /// The motion m = R d + T registering the data on the model; pairs and MSE of the last
  /// pairing, `done` the alignments made. The model must hold a point.
  Motion<T> align(const std::array<T, Capacity>& x, const std::array<T, Capacity>& y,
                  std::size_t count, std::size_t cap, T mse_threshold, T max_distance,
                  std::size_t& pairs, T& mse, std::size_t& done) noexcept {
    Motion<T> motion{};
    pair(x, y, count, motion, max_distance, false, pairs, mse);
    for (std::size_t i = 0; i < count; ++i) order[i] = i;
    std::sort(order.begin(), order.begin() + count, [this](std::size_t a, std::size_t b) {
      return tree.position(nearest[a]) < tree.position(nearest[b]);
    });
    done = 0;
    while (pairs >= kMinPairs && !(mse <= mse_threshold) && done < cap) {
      motion = planar_alignment(model_x, model_y, x, y, nearest, paired, count);
      ++done;
      pair(x, y, count, motion, max_distance, true, pairs, mse);
    }
    return motion;
  }
};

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
    if (!(std::isfinite(pose_.x) && std::isfinite(pose_.y) && std::isfinite(pose_.theta))) {
      // A pose lost to NaN or overflow: start over from the next finite odometry.
      out[0] = odometry.x;
      out[1] = odometry.y;
      out[2] = odometry.theta;
      out[3] = out[4] = ScanConstants<T>::kNaN;
      reset();
      return;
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

  Pose align(const Pose& predicted, std::size_t count, std::size_t& pairs, T& mse) noexcept {
    pairs = 0;
    mse = ScanConstants<T>::kNaN;
    if (count == 0 || key_count_ == 0) return predicted;
    const T c = std::cos(predicted.theta), s = std::sin(predicted.theta);
    for (std::size_t i = 0; i < count; ++i) {
      placed_x_[i] = c * body_x_[i] - s * body_y_[i] + predicted.x;
      placed_y_[i] = s * body_x_[i] + c * body_y_[i] + predicted.y;
    }
    std::size_t done = 0;
    const slam::Motion<T> motion =
        icp_.align(placed_x_, placed_y_, count, scan::whole(params.iterations, 0, kMaxIterations),
                   params.mse_threshold, params.max_pair_distance, pairs, mse, done);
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
      icp_.model_x[i] = c * body_x_[i] - s * body_y_[i] + pose_.x;
      icp_.model_y[i] = s * body_x_[i] + c * body_y_[i] + pose_.y;
    }
    icp_.model_count = count;
    key_count_ = count;
    key_pose_ = pose_;
    icp_.build();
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
  slam::PointIcp<T, Beams> icp_{};  // its model is the keyframe, in the world
};

}  // namespace skills
}  // namespace ib2c
