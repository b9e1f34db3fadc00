// Wavefront flooding on a raster map (book Algorithm 7.7, corrected), header-only C++14 (for
// freestanding builds).
//
// Mirrors ib2c.library.navigation.wavefront so that numbers and paths agree exactly with the
// Python:
//   - the seed gets 1, each wave numbers the unnumbered free neighbours of the last one with
//     its number plus one; the two stacks are swapped at the end of the loop (ERRATUM Alg 7.7);
//   - numbers: -1 obstacle, 0 not reached, n >= 1 for n - 1 steps from the seed;
//   - neighbours E, S, W, N (4), then SE, SW, NW, NE (8), row index growing southwards; a
//     diagonal step between two blocked orthogonal cells is refused;
//   - a path descends from the goal to the first neighbour, in that order, numbered one less.
// The numbers of a wave do not depend on the order its cells are visited in, so a plain queue
// per wave gives the numbers of the Python's one numpy step per wave. All storage is sized at
// construction (rows x columns plus a frame of one obstacle cell), in buffers of the `Buffer`
// template: FixedGridWavefront keeps them in the object (no heap, for controllers; its grid
// size is fixed at compile time), GridWavefront of wavefront.hpp on the heap. flood() and
// plan() allocate nothing and throw nothing.
#pragma once

#include <cstddef>
#include <cstdint>

#include "ib2c/skills/fixed_buffer.hpp"
#include "ib2c/skills/framed_grid.hpp"

namespace ib2c {
namespace skills {

/// Wavefront over buffers `Buffer<Element, capacity>` with the
/// capacities of a Rows x Columns grid (ignored by HeapBuffer): every grid of at most Rows
/// rows and Columns columns fits, others only if their cells (framed) are no more.
template <template <class, std::size_t> class Buffer, std::size_t Rows = 0,
          std::size_t Columns = 0>
class BasicGridWavefront : private FramedGrid {
 public:
  static constexpr std::int32_t kObstacle = -1;
  static constexpr std::int32_t kUnreached = 0;

  /// Storage for rows x cols grids (at most 2^31 cells and numbers). A grid larger than the
  /// buffers' capacity is never flooded (plan() gives false).
  BasicGridWavefront(int rows, int cols) : FramedGrid(rows, cols) {
    const std::size_t cells = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
    fits_ = numbers_.assign(static_cast<std::size_t>(rows + 2) *
                                static_cast<std::size_t>(cols + 2), kObstacle) &&
            current_.assign(cells, 0) && following_.assign(cells, 0) &&
            path_.assign(cells, GridCell{0, 0});
  }

  /// Number every free cell reachable from the seed on a row-major grid of rows x cols bytes,
  /// non-zero blocked; neighbourhood 4 or 8. A blocked or outside seed reaches nothing.
  void flood(const unsigned char* occupied, GridCell seed, int neighbourhood) noexcept {
    path_length_ = 0;
    if (!fits_) return;
    for (int r = 0; r < rows_; ++r) {
      const unsigned char* from = occupied + static_cast<std::size_t>(r) * cols_;
      std::int32_t* to = &numbers_[static_cast<std::size_t>(index(r, 0))];
      for (int c = 0; c < cols_; ++c) to[c] = from[c] != 0 ? kObstacle : kUnreached;
    }
    if (!inside(seed)) return;
    const std::int32_t origin = index(seed.row, seed.col);
    if (numbers_[origin] == kObstacle) return;
    const std::int32_t w = width_;
    const std::int32_t orthogonal[4] = {1, w, -1, -w};
    // diagonal step and the two orthogonal steps it passes between
    const std::int32_t diagonal[4][3] = {{w + 1, 1, w}, {w - 1, -1, w}, {-w - 1, -1, -w},
                                         {-w + 1, 1, -w}};
    numbers_[origin] = 1;
    // the waves alternate between the two buffers by pointer: swapping fixed buffers copies
    std::int32_t* current = current_.data();
    std::int32_t* following = following_.data();
    std::size_t current_count = 1;
    current[0] = origin;
    std::int32_t number = 1;
    while (current_count > 0) {
      std::size_t following_count = 0;
      for (std::size_t n = 0; n < current_count; ++n) {
        const std::int32_t cell = current[n];
        for (const std::int32_t step : orthogonal) {
          const std::int32_t next = cell + step;
          if (numbers_[next] != kUnreached) continue;
          numbers_[next] = number + 1;
          following[following_count++] = next;
        }
        if (neighbourhood != 8) continue;
        for (const auto& move : diagonal) {
          const std::int32_t next = cell + move[0];
          if (numbers_[next] != kUnreached || (numbers_[cell + move[1]] == kObstacle &&
                                               numbers_[cell + move[2]] == kObstacle))
            continue;
          numbers_[next] = number + 1;
          following[following_count++] = next;
        }
      }
      ++number;
      // corrected Algorithm 7.7: the swap closes the loop body
      std::int32_t* const expanded = current;
      current = following;
      following = expanded;
      current_count = following_count;
    }
  }

  /// Flood from the start and descend from the goal: true when the wave reached the goal.
  bool plan(const unsigned char* occupied, GridCell start, GridCell goal,
            int neighbourhood) noexcept {
    flood(occupied, start, neighbourhood);
    if (!fits_ || !inside(goal)) return false;
    std::int32_t cell = index(goal.row, goal.col);
    if (numbers_[cell] < 1) return false;
    const std::int32_t w = width_;
    // step, and the two orthogonal steps a diagonal one passes between (0 for orthogonal)
    const std::int32_t moves[8][3] = {{1, 0, 0},      {w, 0, 0},       {-1, 0, 0},
                                      {-w, 0, 0},     {w + 1, 1, w},   {w - 1, -1, w},
                                      {-w - 1, -1, -w}, {-w + 1, 1, -w}};
    std::size_t count = 0;
    path_[count++] = cell_of(cell);
    while (numbers_[cell] > 1) {
      const std::int32_t below = numbers_[cell] - 1;
      for (int m = 0; m < neighbourhood; ++m) {
        const std::int32_t next = cell + moves[m][0];
        if (numbers_[next] != below) continue;
        if (m >= 4 && numbers_[cell + moves[m][1]] == kObstacle &&
            numbers_[cell + moves[m][2]] == kObstacle)
          continue;
        cell = next;
        break;
      }
      path_[count++] = cell_of(cell);
    }
    reverse(path_.data(), count);
    path_length_ = count;
    return true;
  }

  /// The number of cell (row, col) after the last flood: -1 obstacle, 0 unreached, steps + 1.
  std::int32_t number(int row, int col) const noexcept {
    return numbers_[static_cast<std::size_t>(index(row, col))];
  }
  /// The cells from start to goal of the last plan.
  const GridCell* path() const noexcept { return path_.data(); }
  std::size_t path_length() const noexcept { return path_length_; }

 private:
  static constexpr std::size_t kFramed = (Rows + 2) * (Columns + 2);
  // -1 obstacle (also the frame around the grid), 0 unreached, n >= 1 numbered
  Buffer<std::int32_t, kFramed> numbers_;
  Buffer<std::int32_t, Rows * Columns> current_;    // the wave being expanded
  Buffer<std::int32_t, Rows * Columns> following_;  // the wave it numbers
  Buffer<GridCell, Rows * Columns> path_;
  std::size_t path_length_ = 0;
  bool fits_ = false;  // the grid fits the buffers
};

/// The wavefront of controllers: Rows x Columns grids, storage in the object.
template <std::size_t Rows, std::size_t Columns>
using FixedGridWavefront = BasicGridWavefront<FixedBuffer, Rows, Columns>;

}  // namespace skills
}  // namespace ib2c
