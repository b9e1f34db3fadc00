// Grid A*, 8-connected with the octile heuristic, header-only C++14 (for freestanding builds).
//
// Mirrors ib2c.library.navigation.astar.grid_astar so that, with double costs, paths, costs and
// expansion counts agree exactly with the Python:
//   - neighbours are tried E, S, W, N, SE, SW, NW, NE (row index growing southwards);
//     orthogonal steps cost 1, diagonal steps sqrt(2) [cell edges];
//   - a diagonal step is refused when both orthogonal cells it passes between are blocked;
//   - the open list is ordered by f, then h, then insertion order. Python keeps stale heap
//     entries (lazy deletion); here every cell sits in an indexed binary heap at most once
//     and an improvement keeps the smaller of the old and the new key, which is the key of
//     the entry Python would pop first, so the order of expansions is the same;
//   - the search ends when the goal is taken out; a blocked start or goal, a cell outside
//     the grid or no path gives false.
// All storage is sized at construction (rows x columns plus a frame of one blocked cell), in
// buffers of the `Buffer` template: FixedGridAstar keeps them in the object (no heap, for
// controllers; its grid size is fixed at compile time), GridAstar of astar.hpp on the heap.
// With float costs (a float controller) a path can differ from the Python's where two costs
// differ by less than float rounding. plan() allocates nothing and throws nothing. It copies
// the grid into the framed buffer, where closed cells are marked too, and touches only the
// nodes it reaches (a stamp per node tells a fresh plan from the last one). Heap work
// dominates the profile on large grids, so: pops sift bottom-up, keys are compared as the bit
// patterns of the non-negative costs (integer comparisons, same order), and the smallest
// entry waits outside the heap when it is the one just offered (a 4-ary heap, lazy deletion
// and branch-free comparisons measured no faster).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "ib2c/skills/fixed_buffer.hpp"
#include "ib2c/skills/framed_grid.hpp"

namespace ib2c {
namespace skills {

/// A* in `Cost` (double or float [cell edges]) over buffers `Buffer<Element, capacity>` with the
/// capacities of a Rows x Columns grid (ignored by HeapBuffer): every grid of at most Rows
/// rows and Columns columns fits, others only if their cells (framed) are no more.
template <class Cost, template <class, std::size_t> class Buffer, std::size_t Rows = 0,
          std::size_t Columns = 0>
class BasicGridAstar : private FramedGrid {
 public:
  static constexpr Cost kDiagonal = Cost(1.4142135623730951);  // sqrt(2) [cell edges]

  /// Storage for planning on rows x cols grids (at most 2^28 cells: cells are 32-bit indices
  /// and the insertion counter, at most 8 pushes per cell, is 32 bits). A grid larger than
  /// the buffers' capacity is never planned on (plan() gives false).
  BasicGridAstar(int rows, int cols)
      : FramedGrid(rows, cols),
        size_(static_cast<std::size_t>(rows + 2) * static_cast<std::size_t>(cols + 2)) {
    fits_ = cell_.assign(size_, kBlocked) && nodes_.assign(size_, Node{}) &&
            heap_.assign(size_, Entry{}) &&
            path_.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols),
                         GridCell{0, 0});
  }

  /// Plan on a row-major grid of rows x cols bytes, non-zero blocked. True when a path exists.
  bool plan(const unsigned char* occupied, GridCell start, GridCell goal) noexcept {
    path_length_ = 0;
    expanded_ = 0;
    cost_value_ = std::numeric_limits<Cost>::infinity();
    if (!fits_ || !inside(start) || !inside(goal)) return false;
    // the frame stays blocked from construction; only the inner rows are copied
    for (int r = 0; r < rows_; ++r) {
      const unsigned char* from = occupied + static_cast<std::size_t>(r) * cols_;
      unsigned char* to = &cell_[index(r, 0)];
      for (int c = 0; c < cols_; ++c) to[c] = from[c] != 0 ? kBlocked : kOpen;
    }
    // a new stamp marks every node untouched without clearing the arrays
    if (++stamp_ == 0) {
      for (Node& node : nodes_) node.stamp = 0;
      stamp_ = 1;
    }
    const std::int32_t origin = index(start.row, start.col);
    const std::int32_t target = index(goal.row, goal.col);
    if (cell_[origin] != kOpen || cell_[target] != kOpen) return false;
    goal_row_ = goal.row + 1;
    goal_col_ = goal.col + 1;
    const std::int32_t w = width_;
    // step, and its (row, column) change
    const std::int32_t orthogonal[4][3] = {{1, 0, 1}, {w, 1, 0}, {-1, 0, -1}, {-w, -1, 0}};
    // diagonal step, the two orthogonal steps it passes between, its (row, column) change
    const std::int32_t diagonal[4][5] = {{w + 1, 1, w, 1, 1},
                                         {w - 1, -1, w, 1, -1},
                                         {-w - 1, -1, -w, -1, -1},
                                         {-w + 1, 1, -w, -1, 1}};
    heap_size_ = 0;
    front_.cell = -1;
    pushes_ = 0;
    touch(origin).cost = Cost(0);
    const Cost h0 = heuristic(start.row + 1, start.col + 1);
    offer(origin, h0, h0);
    bool found = false;
    while (front_.cell >= 0 || heap_size_ > 0) {
      const std::int32_t cell = pop();
      cell_[cell] = kClosed;
      ++expanded_;
      if (cell == target) {
        found = true;
        break;
      }
      const Cost base = nodes_[cell].cost;
      const int row = cell / w, col = cell % w;
      for (const auto& move : orthogonal) {
        const std::int32_t next = cell + move[0];
        if (cell_[next] != kOpen) continue;
        relax(cell, next, base + Cost(1), row + move[1], col + move[2]);
      }
      for (const auto& move : diagonal) {
        const std::int32_t next = cell + move[0];
        if (cell_[next] != kOpen || (cell_[cell + move[1]] == kBlocked &&
                                     cell_[cell + move[2]] == kBlocked))
          continue;
        relax(cell, next, base + kDiagonal, row + move[3], col + move[4]);
      }
    }
    if (!found) return false;
    cost_value_ = nodes_[target].cost;
    std::size_t count = 0;
    for (std::int32_t c = target;; c = nodes_[c].parent) {
      path_[count++] = cell_of(c);
      if (c == origin) break;
    }
    reverse(path_.data(), count);
    path_length_ = count;
    return true;
  }

  /// Path length of the last plan [cell edges]; infinity without a path.
  Cost cost() const noexcept { return cost_value_; }
  /// Cells taken out for development in the last plan.
  std::size_t expanded() const noexcept { return expanded_; }
  /// The cells from start to goal of the last plan.
  const GridCell* path() const noexcept { return path_.data(); }
  std::size_t path_length() const noexcept { return path_length_; }

 private:
  static constexpr unsigned char kOpen = 0;
  static constexpr unsigned char kBlocked = 1;
  static constexpr unsigned char kClosed = 2;
  static constexpr std::int32_t kInFront = -2;  // slot of the cell held in front_

  // the bit pattern of a cost, an unsigned integer of its size
  using Key = typename std::conditional<sizeof(Cost) == 8, std::uint64_t, std::uint32_t>::type;
  static_assert(sizeof(Key) == sizeof(Cost), "costs are double or float");

  struct Node {
    Cost cost;  // g [cell edges]
    std::int32_t parent;
    std::int32_t slot;  // position in the heap, -1 outside
    std::uint32_t stamp;  // the plan that last touched the node
  };
  struct Entry {  // a heap slot holds its key, so comparisons stay inside the heap array
    Key f;  // bit patterns of the non-negative costs f and h: ordered as the values
    Key h;
    std::uint32_t order;  // insertion counter (at most 8 per cell, so 32 bits suffice)
    std::int32_t cell;
  };

  Node& touch(std::int32_t cell) noexcept {
    Node& node = nodes_[cell];
    if (node.stamp != stamp_) {
      node.stamp = stamp_;
      node.cost = std::numeric_limits<Cost>::infinity();
      node.slot = -1;
    }
    return node;
  }
  Cost heuristic(int row, int col) const noexcept {
    const int dr = row > goal_row_ ? row - goal_row_ : goal_row_ - row;
    const int dc = col > goal_col_ ? col - goal_col_ : goal_col_ - col;
    const Cost excess = kDiagonal - Cost(1);
    return dr > dc ? static_cast<Cost>(dr) + excess * static_cast<Cost>(dc)
                   : static_cast<Cost>(dc) + excess * static_cast<Cost>(dr);
  }
  void relax(std::int32_t from, std::int32_t next, Cost candidate, int row, int col) noexcept {
    Node& node = touch(next);
    if (!(candidate < node.cost)) return;
    node.cost = candidate;
    node.parent = from;
    const Cost h = heuristic(row, col);
    offer(next, candidate + h, h);
  }
  // (f, h, order) lexicographic; order values are unique.
  static bool before(const Entry& a, const Entry& b) noexcept {
    if (a.f != b.f) return a.f < b.f;
    if (a.h != b.h) return a.h < b.h;
    return a.order < b.order;
  }
  // The smallest entry is often the one just offered (a step towards the goal keeps f and
  // lowers h), so it waits in front_, outside the heap, and is popped without heap work.
  // Invariant: front_ (when cell >= 0) is smaller than every heap entry.
  void offer(std::int32_t cell, Cost f, Cost h) noexcept {
    const Entry entry{bits(f), bits(h), pushes_++, cell};
    const std::int32_t slot = nodes_[cell].slot;
    if (slot == kInFront) {
      if (entry.f < front_.f || (entry.f == front_.f && entry.h < front_.h)) front_ = entry;
      return;
    }
    if (slot >= 0) {
      // keep the smaller key: the entry Python's lazy heap would pop first
      const Entry& held = heap_[static_cast<std::size_t>(slot)];
      if (!(entry.f < held.f || (entry.f == held.f && entry.h < held.h))) return;
      sift_up(slot, entry);
      if (front_.cell >= 0 && before(heap_[0], front_)) {
        const Entry behind = front_;
        to_front(heap_pop());
        sift_up(static_cast<std::int32_t>(heap_size_++), behind);
      }
      return;
    }
    if (front_.cell < 0) {
      if (heap_size_ == 0 || before(entry, heap_[0])) {
        to_front(entry);
      } else {
        sift_up(static_cast<std::int32_t>(heap_size_++), entry);
      }
      return;
    }
    if (before(entry, front_)) {
      const Entry behind = front_;
      to_front(entry);
      sift_up(static_cast<std::int32_t>(heap_size_++), behind);
      return;
    }
    sift_up(static_cast<std::int32_t>(heap_size_++), entry);
  }
  static Key bits(Cost value) noexcept {
    Key pattern;
    std::memcpy(&pattern, &value, sizeof pattern);
    return pattern;
  }
  void to_front(const Entry& entry) noexcept {
    front_ = entry;
    nodes_[entry.cell].slot = kInFront;
  }
  std::int32_t pop() noexcept {
    if (front_.cell >= 0) {
      const std::int32_t cell = front_.cell;
      nodes_[cell].slot = -1;
      front_.cell = -1;
      return cell;
    }
    const Entry top = heap_pop();
    nodes_[top.cell].slot = -1;
    return top.cell;
  }
  Entry heap_pop() noexcept {
    const Entry top = heap_[0];
    --heap_size_;
    if (heap_size_ > 0) sift_down(heap_[heap_size_]);
    return top;
  }
  void place(std::int32_t at, const Entry& entry) noexcept {
    heap_[static_cast<std::size_t>(at)] = entry;
    nodes_[entry.cell].slot = at;
  }
  void sift_up(std::int32_t at, const Entry& entry) noexcept {
    while (at > 0) {
      const std::int32_t up = (at - 1) / 2;
      if (!before(entry, heap_[static_cast<std::size_t>(up)])) break;
      place(at, heap_[static_cast<std::size_t>(up)]);
      at = up;
    }
    place(at, entry);
  }
  // Bottom-up: the hole at the root walks down along the smaller children to a leaf (one
  // comparison per level), then the entry climbs from there; it usually belongs near the
  // bottom, so this needs about half the comparisons of the usual sift-down.
  void sift_down(const Entry& entry) noexcept {
    const std::int32_t count = static_cast<std::int32_t>(heap_size_);
    std::int32_t at = 0;
    for (;;) {
      std::int32_t child = 2 * at + 1;
      if (child >= count) break;
      if (child + 1 < count && before(heap_[child + 1], heap_[child])) ++child;
      place(at, heap_[child]);
      at = child;
    }
    sift_up(at, entry);
  }

  std::size_t size_;
  static constexpr std::size_t kFramed = (Rows + 2) * (Columns + 2);
  // kOpen, kBlocked (also the frame around the grid) or kClosed, rewritten by every plan
  Buffer<unsigned char, kFramed> cell_;
  Buffer<Node, kFramed> nodes_;
  Buffer<Entry, kFramed> heap_;
  Buffer<GridCell, Rows * Columns> path_;
  bool fits_ = false;  // the grid fits the buffers
  std::size_t heap_size_ = 0;
  Entry front_{0, 0, 0, -1};
  std::uint32_t pushes_ = 0;
  std::uint32_t stamp_ = 0;
  std::size_t expanded_ = 0;
  std::size_t path_length_ = 0;
  Cost cost_value_ = std::numeric_limits<Cost>::infinity();
  int goal_row_ = 0;
  int goal_col_ = 0;
};

/// The planner of controllers: Rows x Columns grids, storage in the object, costs in `Cost`.
template <std::size_t Rows, std::size_t Columns, class Cost = double>
using FixedGridAstar = BasicGridAstar<Cost, FixedBuffer, Rows, Columns>;

}  // namespace skills
}  // namespace ib2c
