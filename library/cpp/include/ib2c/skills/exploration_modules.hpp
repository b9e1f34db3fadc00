// Network module choosing where to explore on the occupancy grid built in the loop, header-only
// C++17.
//
// Mirrors ib2c.library.navigation.skills_exploration (and frontiers) operation for operation,
// so the chosen points of interest agree with the Python class (build with -ffp-contract=off,
// as the generated code is). Conventions:
//   - the grid is Columns x Rows cells of edge `resolution`, row-major: element k*Columns + i
//     covers x in [origin_x + i d, origin_x + (i+1) d), y likewise with k;
//   - a cell is free below free_threshold, an obstacle above occupied_threshold, unknown
//     otherwise (NaN included); the cells whose centres lie within robot_radius of the robot's
//     cell's centre are free and not unknown unless they are obstacles; a free cell is
//     passable when no obstacle cell's centre lies within robot_radius of its centre, clear
//     when none lies within `clearance` (grid_growth.hpp);
//   - the flood runs breadth first from the robot's cell over free cells, neighbours in the
//     order E, S, W, N, SE, SW, NW, NE along (row, column) = (0,1), (1,0), (0,-1), (-1,0),
//     (1,1), (1,-1), (-1,-1), (-1,1); into a passable cell from any cell, into a cell that is
//     not passable only from one that is not passable either;
//   - the point of interest is the first cell the flood reaches that is clear, has at least
//     min_unknown unknown cells among its 8 neighbours and lies farther than visited_radius
//     from every visited mark;
//   - with give_up > 0, a choice whose point lies within visited_radius of the one before
//     pursues the same point; give_up such choices in a row without the robot getting one
//     cell edge nearer to it than since the pursuit began mark it like a visited one (not
//     counted in `visited`) and choose again at once.
// Storage is fixed by the template sizes (no heap); step() allocates nothing and throws
// nothing.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "ib2c/math.hpp"
#include "ib2c/skills/grid_growth.hpp"
#include "ib2c/skills/mapping_modules.hpp"

namespace ib2c {
namespace skills {

/// Network module navigation.frontier_explorer: (occupancy[Cells], x, y) -> (goal_x, goal_y,
/// found, explored, visited).
template <class T, std::size_t Columns, std::size_t Rows, std::size_t Cells, std::size_t Points>
struct FrontierExplorerModule {
  static_assert(Cells == Columns * Rows, "cells must be columns * rows");
  static constexpr std::size_t kInputs = Cells + 2;
  static constexpr std::size_t kOutputs = 5;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : mapping::GridPlacement<T> {
    T free_threshold = T(0.45);     // [1]
    T occupied_threshold = T(0.65); // [1]
    T robot_radius = T(0.24);       // footprint and passable cells [m]
    T clearance = T(0.3);           // clear cells [m]
    T min_unknown = T(3);           // unknown neighbours of a frontier cell [1]
    T visited_radius = T(0.5);      // no POI this near a visited one [m]
    T reach = T(0.3);               // the POI is visited this near [m]
    T choose_every = T(1);          // [steps]
    T patience = T(3);              // choices without a frontier before explored [1]
    T give_up = T(0);               // choices without getting nearer to a POI; 0 never [1]
  };
  Params params{};

  void reset() noexcept {
    marks_x_.fill(std::numeric_limits<T>::quiet_NaN());
    marks_y_.fill(std::numeric_limits<T>::quiet_NaN());
    visited_ = 0;
    marked_ = 0;
    nearest_ = std::numeric_limits<T>::infinity();
    stalled_ = 0;
    goal_x_ = std::numeric_limits<T>::quiet_NaN();
    goal_y_ = std::numeric_limits<T>::quiet_NaN();
    misses_ = 0;
    steps_since_choice_ = 0;
  }

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    const T x = in[Cells];
    const T y = in[Cells + 1];
    const long column = cell_of(x, params.origin_x, params.resolution, Columns);
    const long row = cell_of(y, params.origin_y, params.resolution, Rows);
    if (column >= 0 && row >= 0) {
      const bool reached = ib2c::math::hypot(goal_x_ - x, goal_y_ - y) <= params.reach;
      if (reached) {
        mark();
        ++visited_;
      }
      if (steps_since_choice_ == 0 || reached) {
        const std::size_t robot =
            static_cast<std::size_t>(row) * Columns + static_cast<std::size_t>(column);
        const T pursued_x = goal_x_;
        const T pursued_y = goal_y_;
        choose(in, robot);
        if (stalls(pursued_x, pursued_y, x, y)) {
          mark();
          choose(in, robot);
        }
        steps_since_choice_ = 0;
      }
      ++steps_since_choice_;
      if (T(steps_since_choice_) >= params.choose_every) steps_since_choice_ = 0;
    }
    out[0] = goal_x_;
    out[1] = goal_y_;
    out[2] = std::isnan(goal_x_) ? T(0) : T(1);
    out[3] = T(misses_) >= params.patience ? T(1) : T(0);
    out[4] = T(visited_);
  }

 private:
  /// Keep the point of interest among the marks, in place of the oldest once they are full.
  void mark() noexcept {
    marks_x_[marked_ % Points] = goal_x_;
    marks_y_[marked_ % Points] = goal_y_;
    ++marked_;
  }

  /// Whether the point just chosen, after (pursued_x, pursued_y), is to be abandoned.
  bool stalls(T pursued_x, T pursued_y, T x, T y) noexcept {
    const bool same =
        ib2c::math::hypot(goal_x_ - pursued_x, goal_y_ - pursued_y) <= params.visited_radius;
    const T distance = ib2c::math::hypot(goal_x_ - x, goal_y_ - y);
    if (!same || distance < nearest_ - params.resolution) {  // another point, or nearer
      nearest_ = distance;
      stalled_ = 0;
      return false;
    }
    ++stalled_;
    if (params.give_up <= T(0) || T(stalled_) < params.give_up) return false;
    nearest_ = std::numeric_limits<T>::infinity();
    stalled_ = 0;
    return true;
  }

  static constexpr std::size_t kSpan = Columns > Rows ? Columns : Rows;
  static constexpr int kSteps[8][2] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0},
                                       {1, 1}, {1, -1}, {-1, -1}, {-1, 1}};

  /// Column (or row) of a coordinate, -1 outside [0, extent) or for a position beyond 1e6 [m].
  static long cell_of(T value, T origin, T resolution, std::size_t extent) noexcept {
    if (!(std::fabs(value) <= T(1e6))) return -1L;
    const T index = std::floor((value - origin) / resolution);
    return index >= T(0) && index < T(extent) ? static_cast<long>(index) : -1L;
  }

  /// Whether a cell's centre lies within robot_radius of the robot's cell's centre.
  bool on_body(long row, long column) const noexcept {
    const long dr = row - robot_row_;
    const long dc = column - robot_column_;
    return T(dr * dr + dc * dc) * (params.resolution * params.resolution) <=
           params.robot_radius * params.robot_radius;
  }

  bool unknown(const Inputs& in, long row, long column) const noexcept {
    const T probability = in[static_cast<std::size_t>(row) * Columns +
                             static_cast<std::size_t>(column)];
    if (!(probability > params.occupied_threshold) && on_body(row, column)) return false;
    return !(probability < params.free_threshold || probability > params.occupied_threshold);
  }

  // free_, then passable_ and clear_ (each first the grown obstacles), the body made free last
  void classify(const Inputs& in) noexcept {
    for (std::size_t cell = 0; cell < Cells; ++cell) {
      free_[cell] = in[cell] < params.free_threshold ? 1 : 0;
      obstacles_[cell] = in[cell] > params.occupied_threshold ? 1 : 0;
    }
    grow_obstacles<T, Columns, Rows>(obstacles_.data(), params.robot_radius, params.resolution,
                                     span_.data(), passable_.data());
    grow_obstacles<T, Columns, Rows>(obstacles_.data(), params.clearance, params.resolution,
                                     span_.data(), clear_.data());
    for (std::size_t cell = 0; cell < Cells; ++cell) {
      passable_[cell] = free_[cell] && !passable_[cell] ? 1 : 0;
      clear_[cell] = free_[cell] && !clear_[cell] ? 1 : 0;
      if (!obstacles_[cell] && on_body(static_cast<long>(cell / Columns),
                                       static_cast<long>(cell % Columns)))
        free_[cell] = 1;
    }
  }

  /// Whether a cell reached by the flood is the point of interest.
  bool chosen(const Inputs& in, std::size_t cell) const noexcept {
    if (!clear_[cell]) return false;
    const long row = static_cast<long>(cell / Columns);
    const long column = static_cast<long>(cell % Columns);
    int around = 0;
    for (const auto& step : kSteps) {
      const long r = row + step[0];
      const long c = column + step[1];
      if (r < 0 || r >= static_cast<long>(Rows) || c < 0 || c >= static_cast<long>(Columns))
        continue;
      if (unknown(in, r, c)) ++around;
    }
    if (T(around) < params.min_unknown) return false;
    const T x = params.origin_x + (T(column) + T(0.5)) * params.resolution;
    const T y = params.origin_y + (T(row) + T(0.5)) * params.resolution;
    const T limit = params.visited_radius * params.visited_radius;
    const std::size_t marks = marked_ < Points ? marked_ : Points;
    for (std::size_t m = 0; m < marks; ++m) {
      const T dx = x - marks_x_[m];
      const T dy = y - marks_y_[m];
      if (dx * dx + dy * dy <= limit) return false;
    }
    return true;
  }

  void choose(const Inputs& in, std::size_t robot) noexcept {
    robot_row_ = static_cast<long>(robot / Columns);
    robot_column_ = static_cast<long>(robot % Columns);
    classify(in);
    reached_.fill(0);
    std::size_t head = 0;
    std::size_t tail = 0;
    queue_[tail++] = static_cast<std::uint32_t>(robot);
    reached_[robot] = 1;
    long found = chosen(in, robot) ? static_cast<long>(robot) : -1L;
    while (found < 0 && head < tail) {
      const std::size_t cell = queue_[head++];
      const long row = static_cast<long>(cell / Columns);
      const long column = static_cast<long>(cell % Columns);
      const bool from_open = passable_[cell] != 0;
      for (const auto& step : kSteps) {
        const long r = row + step[0];
        const long c = column + step[1];
        if (r < 0 || r >= static_cast<long>(Rows) || c < 0 || c >= static_cast<long>(Columns))
          continue;
        const std::size_t next = static_cast<std::size_t>(r) * Columns +
                                 static_cast<std::size_t>(c);
        if (reached_[next] || !free_[next] || !(passable_[next] || !from_open)) continue;
        reached_[next] = 1;
        queue_[tail++] = static_cast<std::uint32_t>(next);
        if (chosen(in, next)) {
          found = static_cast<long>(next);
          break;
        }
      }
    }
    if (found < 0) {
      goal_x_ = std::numeric_limits<T>::quiet_NaN();
      goal_y_ = std::numeric_limits<T>::quiet_NaN();
      ++misses_;
      return;
    }
    misses_ = 0;
    const std::size_t cell = static_cast<std::size_t>(found);
    goal_x_ = params.origin_x + (T(cell % Columns) + T(0.5)) * params.resolution;
    goal_y_ = params.origin_y + (T(cell / Columns) + T(0.5)) * params.resolution;
  }

  std::array<unsigned char, Cells> free_{};
  std::array<unsigned char, Cells> obstacles_{};
  std::array<unsigned char, Cells> passable_{};
  std::array<unsigned char, Cells> clear_{};
  std::array<unsigned char, Cells> reached_{};
  std::array<std::uint32_t, Cells> queue_{};
  std::array<long, kSpan> span_{};
  std::array<T, Points> marks_x_{};
  std::array<T, Points> marks_y_{};
  long robot_row_ = 0;
  long robot_column_ = 0;
  std::size_t visited_ = 0;
  std::size_t marked_ = 0;  // marks made, reached or abandoned
  T nearest_ = std::numeric_limits<T>::infinity();  // least distance to the pursued POI [m]
  std::size_t stalled_ = 0;  // choices in a row without getting nearer
  std::size_t misses_ = 0;
  std::size_t steps_since_choice_ = 0;
  T goal_x_ = std::numeric_limits<T>::quiet_NaN();
  T goal_y_ = std::numeric_limits<T>::quiet_NaN();
};

}  // namespace skills
}  // namespace ib2c
