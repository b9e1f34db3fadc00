// Network module planning on the occupancy grid built in the loop, header-only C++17.
//
// Mirrors ib2c.library.navigation.skills_planning (and grid_plans) operation for operation, so
// blocked cells, cell paths, waypoints and outputs agree with the Python class (build with
// -ffp-contract=off, as the generated code is). Conventions:
//   - the grid is Columns x Rows cells of edge `resolution`, row-major: element k*Columns + i
//     covers x in [origin_x + i d, origin_x + (i+1) d), y likewise with k; the planners see
//     (row k, column i), so their neighbour order E, S, W, N runs along +x, +y, -x, -y;
//   - a cell is blocked when its probability exceeds occupied_threshold, or with
//     unknown_blocked when it is neither below nor above 0.5 (never observed, or NaN); blocked
//     cells grow by every offset (di, dk) with hypot(di, dk) * d <= robot_radius (the disc of
//     grown_obstacles.dilate_grid); the robot's footprint (cells whose centres lie within
//     robot_radius of its cell's centre: (dr^2 + dc^2) * d^2 <= robot_radius^2) is free
//     unless they are obstacles themselves, and the robot's cell is free;
//   - method < 0.5: A* (grid_astar.hpp, costs in T); otherwise the wavefront
//     (grid_wavefront.hpp), 8 neighbours;
//   - waypoints: the centre of the first path cell at least waypoint_spacing of path length
//     past the last waypoint, the goal itself last, at most Waypoints of them.
// Plans on the first step, every replan_every-th step after and when the goal moves; every
// step advances to the first waypoint farther than waypoint_reach. Storage is fixed by the
// template sizes, the planners' too (no heap); step() allocates nothing and throws nothing.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ib2c/math.hpp"
#include "ib2c/skills/grid_astar.hpp"
#include "ib2c/skills/grid_growth.hpp"
#include "ib2c/skills/grid_wavefront.hpp"
#include "ib2c/skills/mapping_modules.hpp"

namespace ib2c {
namespace skills {

/// Network module navigation.grid_planner: (occupancy[Cells], x, y, theta, goal_x, goal_y) ->
/// (distance, bearing, distance_after, bearing_after, path_length, found, path_x[Waypoints],
/// path_y[Waypoints]).
template <class T, std::size_t Columns, std::size_t Rows, std::size_t Cells,
          std::size_t Waypoints>
struct GridPlannerModule {
  static_assert(Cells == Columns * Rows, "cells must be columns * rows");
  static constexpr std::size_t kInputs = Cells + 5;
  static constexpr std::size_t kOutputs = 10 + 2 * Waypoints;
  using Inputs = std::array<T, kInputs>;
  using Outputs = std::array<T, kOutputs>;
  struct Params : mapping::GridPlacement<T> {
    T method = T(0);                // 0 A*, 1 wavefront [1]
    T occupied_threshold = T(0.65); // [1]
    T unknown_blocked = T(0);       // 1: never observed is an obstacle [1]
    T robot_radius = T(0.2);        // [m]
    T waypoint_spacing = T(0.5);    // [m]
    T waypoint_reach = T(0.25);     // [m]
    T replan_every = T(10);         // [steps]
    T goal_tolerance = T(0);        // a blocked goal: nearest free cell this near [m]
  };
  Params params{};

  void reset() noexcept {
    drop();
    goal_x_ = std::numeric_limits<T>::quiet_NaN();
    goal_y_ = std::numeric_limits<T>::quiet_NaN();
    steps_since_plan_ = 0;
  }

  void step(const Inputs& in, T /*dt*/, Outputs& out) noexcept {
    const T x = in[Cells];
    const T y = in[Cells + 1];
    const T theta = in[Cells + 2];
    const T goal_x = in[Cells + 3];
    const T goal_y = in[Cells + 4];
    const bool moved = !(goal_x == goal_x_ && goal_y == goal_y_);
    if (steps_since_plan_ == 0 || moved) {
      plan(in, x, y, goal_x, goal_y);
      steps_since_plan_ = 0;
    }
    ++steps_since_plan_;
    if (T(steps_since_plan_) >= params.replan_every) steps_since_plan_ = 0;
    advance(x, y);
    write(out, x, y, theta);
  }

 private:
  static constexpr std::size_t kSpan = Columns > Rows ? Columns : Rows;
  using Astar = FixedGridAstar<Rows, Columns, T>;

  void drop() noexcept {
    xs_.fill(std::numeric_limits<T>::quiet_NaN());
    ys_.fill(std::numeric_limits<T>::quiet_NaN());
    count_ = 0;
    next_ = 0;
    length_ = std::numeric_limits<T>::quiet_NaN();
  }

  /// Column (or row) of a coordinate, -1 outside [0, extent) or for a pose beyond 1e6 [m].
  static long cell_of(T value, T origin, T resolution, std::size_t extent) noexcept {
    if (!(std::fabs(value) <= T(1e6))) return -1L;
    const T index = std::floor((value - origin) / resolution);
    return index >= T(0) && index < T(extent) ? static_cast<long>(index) : -1L;
  }

  void plan(const Inputs& in, T x, T y, T goal_x, T goal_y) noexcept {
    const Params& p = params;
    drop();
    goal_x_ = goal_x;
    goal_y_ = goal_y;
    const long column = cell_of(x, p.origin_x, p.resolution, Columns);
    const long row = cell_of(y, p.origin_y, p.resolution, Rows);
    const long goal_column = cell_of(goal_x, p.origin_x, p.resolution, Columns);
    const long goal_row = cell_of(goal_y, p.origin_y, p.resolution, Rows);
    if (column < 0 || row < 0 || goal_column < 0 || goal_row < 0) return;
    block(in);
    grow();
    free_footprint(row, column);
    blocked_[static_cast<std::size_t>(row) * Columns + static_cast<std::size_t>(column)] = 0;
    const GridCell start{static_cast<int>(row), static_cast<int>(column)};
    GridCell goal{static_cast<int>(goal_row), static_cast<int>(goal_column)};
    if (blocked_[static_cast<std::size_t>(goal.row) * Columns +
                 static_cast<std::size_t>(goal.col)]) {
      if (!nearest_free(goal, p.goal_tolerance / p.resolution)) return;
      goal_x = p.origin_x + (T(goal.col) + T(0.5)) * p.resolution;
      goal_y = p.origin_y + (T(goal.row) + T(0.5)) * p.resolution;
    }
    const GridCell* cells = nullptr;
    std::size_t length = 0;
    if (p.method >= T(0.5)) {
      if (!wavefront_.plan(blocked_.data(), start, goal, 8)) return;
      cells = wavefront_.path();
      length = wavefront_.path_length();
    } else {
      if (!astar_.plan(blocked_.data(), start, goal)) return;
      cells = astar_.path();
      length = astar_.path_length();
    }
    waypoints(cells, length, goal_x, goal_y);
    start_x_ = x;
    start_y_ = y;
  }

  /// Replace `cell` by the free cell nearest it within `reach` cell edges (centre to centre;
  /// ties: lowest row, then lowest column, as grid_plans.nearest_free); false when none.
  bool nearest_free(GridCell& cell, T reach) const noexcept {
    if (!(reach >= T(0))) return false;
    const long span = static_cast<long>(std::floor(std::fmin(reach, T(Columns + Rows))));
    const long low_row = std::max(long(cell.row) - span, 0L);
    const long high_row = std::min(long(cell.row) + span, long(Rows) - 1);
    const long low_column = std::max(long(cell.col) - span, 0L);
    const long high_column = std::min(long(cell.col) + span, long(Columns) - 1);
    long best = -1;
    GridCell found = cell;
    for (long r = low_row; r <= high_row; ++r) {
      for (long c = low_column; c <= high_column; ++c) {
        if (blocked_[static_cast<std::size_t>(r) * Columns + static_cast<std::size_t>(c)])
          continue;
        const long squared = (r - cell.row) * (r - cell.row) + (c - cell.col) * (c - cell.col);
        if (T(squared) <= reach * reach && (best < 0 || squared < best)) {
          best = squared;
          found = GridCell{static_cast<int>(r), static_cast<int>(c)};
        }
      }
    }
    if (best < 0) return false;
    cell = found;
    return true;
  }

  void block(const Inputs& in) noexcept {
    const T threshold = params.occupied_threshold;
    const bool unknown_blocked = params.unknown_blocked >= T(0.5);
    for (std::size_t cell = 0; cell < Cells; ++cell) {
      const T probability = in[cell];
      const bool unknown = !(probability < T(0.5) || probability > T(0.5));
      obstacles_[cell] = probability > threshold || (unknown_blocked && unknown) ? 1 : 0;
    }
  }

  /// Unblock the cells the robot stands on that are not obstacles (cell_plans.free_footprint).
  void free_footprint(long row, long column) noexcept {
    const T radius = params.robot_radius;
    if (!(radius >= T(0))) return;
    const long span = static_cast<long>(Columns > Rows ? Columns : Rows);
    const T whole = std::floor(radius / params.resolution) + T(1);
    const long reach = whole < T(span) ? static_cast<long>(whole) : span;
    const T limit = radius * radius;
    const T area = params.resolution * params.resolution;
    const long low_row = std::max(row - reach, 0L);
    const long high_row = std::min(row + reach, long(Rows) - 1);
    const long low_column = std::max(column - reach, 0L);
    const long high_column = std::min(column + reach, long(Columns) - 1);
    for (long r = low_row; r <= high_row; ++r) {
      for (long c = low_column; c <= high_column; ++c) {
        const long squared = (r - row) * (r - row) + (c - column) * (c - column);
        if (!(T(squared) * area <= limit)) continue;
        const std::size_t cell =
            static_cast<std::size_t>(r) * Columns + static_cast<std::size_t>(c);
        if (!obstacles_[cell]) blocked_[cell] = 0;
      }
    }
  }

  void grow() noexcept {
    grow_obstacles<T, Columns, Rows>(obstacles_.data(), params.robot_radius, params.resolution,
                                     span_.data(), blocked_.data());
  }

  void waypoints(const GridCell* cells, std::size_t length, T goal_x, T goal_y) noexcept {
    const Params& p = params;
    const T spacing = p.waypoint_spacing / p.resolution;
    const std::size_t final = length - 1;
    T steps = T(0);
    T last = T(0);
    for (std::size_t j = 1; j <= final; ++j) {
      const bool diagonal = cells[j].row != cells[j - 1].row && cells[j].col != cells[j - 1].col;
      steps = steps + (diagonal ? Astar::kDiagonal : T(1));
      if (count_ < Waypoints && j < final && steps - last >= spacing) {
        xs_[count_] = p.origin_x + (T(cells[j].col) + T(0.5)) * p.resolution;
        ys_[count_] = p.origin_y + (T(cells[j].row) + T(0.5)) * p.resolution;
        ++count_;
        last = steps;
      }
    }
    if (count_ < Waypoints) {
      xs_[count_] = goal_x;
      ys_[count_] = goal_y;
      ++count_;
    }
    length_ = steps * p.resolution;
  }

  void advance(T x, T y) noexcept {
    while (next_ + 1 < count_ &&
           ib2c::math::hypot(xs_[next_] - x, ys_[next_] - y) <= params.waypoint_reach)
      ++next_;
  }

  // Distance and bearing from the heading of a waypoint, as kinematics.relative_target.
  static void view(T x, T y, T theta, T point_x, T point_y, T& distance, T& bearing) noexcept {
    const T dx = point_x - x;
    const T dy = point_y - y;
    const T cosine = ib2c::math::cos(theta);
    const T sine = ib2c::math::sin(theta);
    const T body_x = cosine * dx + sine * dy;
    const T body_y = cosine * dy - sine * dx;
    distance = ib2c::math::hypot(dx, dy);
    bearing = ib2c::math::wrap_angle(ib2c::math::atan2(body_y, body_x));
  }

  void write(Outputs& out, T x, T y, T theta) const noexcept {
    for (std::size_t n = 0; n < Waypoints; ++n) {
      out[6 + n] = xs_[n];
      out[6 + Waypoints + n] = ys_[n];
    }
    out[4] = length_;
    out[5] = count_ > 0 ? T(1) : T(0);
    constexpr std::size_t kSegment = 6 + 2 * Waypoints;  // from_x, from_y, to_x, to_y
    if (count_ == 0) {
      out[0] = out[1] = out[2] = out[3] = std::numeric_limits<T>::quiet_NaN();
      out[kSegment] = out[kSegment + 1] = out[kSegment + 2] = out[kSegment + 3] =
          std::numeric_limits<T>::quiet_NaN();
      return;
    }
    out[kSegment] = next_ > 0 ? xs_[next_ - 1] : start_x_;
    out[kSegment + 1] = next_ > 0 ? ys_[next_ - 1] : start_y_;
    out[kSegment + 2] = xs_[next_];
    out[kSegment + 3] = ys_[next_];
    const std::size_t after = next_ + 1 < count_ ? next_ + 1 : count_ - 1;
    view(x, y, theta, xs_[next_], ys_[next_], out[0], out[1]);
    view(x, y, theta, xs_[after], ys_[after], out[2], out[3]);
  }

  std::array<unsigned char, Cells> obstacles_{};  // before growing
  std::array<unsigned char, Cells> blocked_{};    // grown, what the planners read
  std::array<long, kSpan> span_{};
  std::array<T, Waypoints> xs_{};
  std::array<T, Waypoints> ys_{};
  Astar astar_{static_cast<int>(Rows), static_cast<int>(Columns)};
  FixedGridWavefront<Rows, Columns> wavefront_{static_cast<int>(Rows), static_cast<int>(Columns)};
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  T start_x_ = std::numeric_limits<T>::quiet_NaN();  // where the kept plan started [m]
  T start_y_ = std::numeric_limits<T>::quiet_NaN();
  std::size_t steps_since_plan_ = 0;
  T length_ = std::numeric_limits<T>::quiet_NaN();
  T goal_x_ = std::numeric_limits<T>::quiet_NaN();
  T goal_y_ = std::numeric_limits<T>::quiet_NaN();
};

}  // namespace skills
}  // namespace ib2c
