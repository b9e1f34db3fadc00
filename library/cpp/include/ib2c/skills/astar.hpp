// Grid A*, 8-connected with the octile heuristic, header-only C++17.
//
// Mirrors ib2c.library.navigation.astar.grid_astar so that paths, costs and expansion counts
// agree exactly with the Python:
//   - neighbours are tried E, S, W, N, SE, SW, NW, NE (row index growing southwards);
//     orthogonal steps cost 1, diagonal steps sqrt(2) [cell edges];
//   - a diagonal step is refused when both orthogonal cells it passes between are blocked;
//   - the open list is ordered by f, then h, then insertion order. Python keeps stale heap
//     entries (lazy deletion); here every cell sits in an indexed binary heap at most once
//     and an improvement keeps the smaller of the old and the new key, which is the key of
//     the entry Python would pop first, so the order of expansions is the same;
//   - the search ends when the goal is taken out; a blocked start or goal, a cell outside
//     the grid or no path gives false.
// All storage is sized at construction (rows x columns plus a frame of one blocked cell);
// plan() allocates nothing and throws nothing.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace ib2c {
namespace skills {

struct GridCell {
  int row;
  int col;
};

class GridAstar {
 public:
  static constexpr double kDiagonal = 1.4142135623730951;  // sqrt(2) [cell edges]

  /// Storage for grids of up to rows x cols cells.
  GridAstar(int rows, int cols)
      : rows_(rows),
        cols_(cols),
        width_(cols + 2),
        size_(static_cast<std::size_t>(rows + 2) * static_cast<std::size_t>(cols + 2)),
        wall_(size_),
        closed_(size_),
        cost_(size_),
        f_(size_),
        h_(size_),
        order_(size_),
        parent_(size_),
        slot_(size_),
        heap_(size_),
        path_(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {}

  /// Plan on a row-major grid of rows x cols bytes, non-zero blocked. True when a path exists.
  bool plan(const unsigned char* occupied, GridCell start, GridCell goal) noexcept {
    path_length_ = 0;
    expanded_ = 0;
    cost_value_ = std::numeric_limits<double>::infinity();
    if (!inside(start) || !inside(goal)) return false;
    for (std::size_t i = 0; i < size_; ++i) {
      wall_[i] = 1;
      closed_[i] = 0;
      cost_[i] = std::numeric_limits<double>::infinity();
      slot_[i] = -1;
    }
    for (int r = 0; r < rows_; ++r) {
      const unsigned char* row = occupied + static_cast<std::size_t>(r) * cols_;
      unsigned char* framed = &wall_[index(r, 0)];
      for (int c = 0; c < cols_; ++c) framed[c] = row[c] != 0 ? 1 : 0;
    }
    const std::int32_t origin = index(start.row, start.col);
    const std::int32_t target = index(goal.row, goal.col);
    if (wall_[origin] || wall_[target]) return false;
    goal_row_ = goal.row + 1;
    goal_col_ = goal.col + 1;
    const std::int32_t w = width_;
    const std::int32_t orthogonal[4] = {1, w, -1, -w};
    const std::int32_t diagonal[4][3] = {
        {w + 1, 1, w}, {w - 1, -1, w}, {-w - 1, -1, -w}, {-w + 1, 1, -w}};
    heap_size_ = 0;
    pushes_ = 0;
    cost_[origin] = 0.0;
    const double h0 = heuristic(origin);
    offer(origin, h0, h0);
    bool found = false;
    while (heap_size_ > 0) {
      const std::int32_t cell = pop();
      closed_[cell] = 1;
      ++expanded_;
      if (cell == target) {
        found = true;
        break;
      }
      const double base = cost_[cell];
      for (std::int32_t step : orthogonal) {
        const std::int32_t next = cell + step;
        if (wall_[next] || closed_[next]) continue;
        relax(cell, next, base + 1.0);
      }
      for (const auto& move : diagonal) {
        const std::int32_t next = cell + move[0];
        if (wall_[next] || closed_[next] || (wall_[cell + move[1]] && wall_[cell + move[2]]))
          continue;
        relax(cell, next, base + kDiagonal);
      }
    }
    if (!found) return false;
    cost_value_ = cost_[target];
    std::size_t count = 0;
    for (std::int32_t c = target;; c = parent_[c]) {
      path_[count++] = GridCell{c / w - 1, c % w - 1};
      if (c == origin) break;
    }
    for (std::size_t i = 0; i < count / 2; ++i) {
      const GridCell swap = path_[i];
      path_[i] = path_[count - 1 - i];
      path_[count - 1 - i] = swap;
    }
    path_length_ = count;
    return true;
  }

  /// Path length of the last plan [cell edges]; infinity without a path.
  double cost() const noexcept { return cost_value_; }
  /// Cells taken out for development in the last plan.
  std::size_t expanded() const noexcept { return expanded_; }
  /// The cells from start to goal of the last plan.
  const GridCell* path() const noexcept { return path_.data(); }
  std::size_t path_length() const noexcept { return path_length_; }

 private:
  bool inside(GridCell cell) const noexcept {
    return cell.row >= 0 && cell.row < rows_ && cell.col >= 0 && cell.col < cols_;
  }
  std::int32_t index(int row, int col) const noexcept {
    return static_cast<std::int32_t>((row + 1) * width_ + col + 1);
  }
  double heuristic(std::int32_t cell) const noexcept {
    const int dr = std::abs(cell / width_ - goal_row_);
    const int dc = std::abs(cell % width_ - goal_col_);
    const double excess = kDiagonal - 1.0;
    return dr > dc ? static_cast<double>(dr) + excess * static_cast<double>(dc)
                   : static_cast<double>(dc) + excess * static_cast<double>(dr);
  }
  void relax(std::int32_t from, std::int32_t next, double candidate) noexcept {
    if (!(candidate < cost_[next])) return;
    cost_[next] = candidate;
    parent_[next] = from;
    const double h = heuristic(next);
    offer(next, candidate + h, h);
  }
  // (f, h, order) lexicographic; order values are unique.
  bool before(std::int32_t a, std::int32_t b) const noexcept {
    if (f_[a] != f_[b]) return f_[a] < f_[b];
    if (h_[a] != h_[b]) return h_[a] < h_[b];
    return order_[a] < order_[b];
  }
  void offer(std::int32_t cell, double f, double h) noexcept {
    const std::uint64_t order = pushes_++;
    if (slot_[cell] >= 0) {
      // keep the smaller key: the entry Python's lazy heap would pop first
      const bool smaller = f < f_[cell] || (f == f_[cell] && h < h_[cell]);
      if (!smaller) return;
      f_[cell] = f;
      h_[cell] = h;
      order_[cell] = order;
      sift_up(slot_[cell]);
      return;
    }
    f_[cell] = f;
    h_[cell] = h;
    order_[cell] = order;
    heap_[heap_size_] = cell;
    slot_[cell] = static_cast<std::int32_t>(heap_size_);
    sift_up(static_cast<std::int32_t>(heap_size_++));
  }
  std::int32_t pop() noexcept {
    const std::int32_t top = heap_[0];
    slot_[top] = -1;
    --heap_size_;
    if (heap_size_ > 0) {
      heap_[0] = heap_[heap_size_];
      slot_[heap_[0]] = 0;
      sift_down(0);
    }
    return top;
  }
  void place(std::int32_t at, std::int32_t cell) noexcept {
    heap_[at] = cell;
    slot_[cell] = at;
  }
  void sift_up(std::int32_t at) noexcept {
    const std::int32_t cell = heap_[at];
    while (at > 0) {
      const std::int32_t up = (at - 1) / 2;
      if (!before(cell, heap_[up])) break;
      place(at, heap_[up]);
      at = up;
    }
    place(at, cell);
  }
  void sift_down(std::int32_t at) noexcept {
    const std::int32_t cell = heap_[at];
    const std::int32_t count = static_cast<std::int32_t>(heap_size_);
    for (;;) {
      std::int32_t child = 2 * at + 1;
      if (child >= count) break;
      if (child + 1 < count && before(heap_[child + 1], heap_[child])) ++child;
      if (!before(heap_[child], cell)) break;
      place(at, heap_[child]);
      at = child;
    }
    place(at, cell);
  }

  int rows_;
  int cols_;
  int width_;
  std::size_t size_;
  std::vector<unsigned char> wall_;
  std::vector<unsigned char> closed_;
  std::vector<double> cost_;
  std::vector<double> f_;
  std::vector<double> h_;
  std::vector<std::uint64_t> order_;
  std::vector<std::int32_t> parent_;
  std::vector<std::int32_t> slot_;
  std::vector<std::int32_t> heap_;
  std::vector<GridCell> path_;
  std::size_t heap_size_ = 0;
  std::uint64_t pushes_ = 0;
  std::size_t expanded_ = 0;
  std::size_t path_length_ = 0;
  double cost_value_ = std::numeric_limits<double>::infinity();
  int goal_row_ = 0;
  int goal_col_ = 0;
};

}  // namespace skills
}  // namespace ib2c
