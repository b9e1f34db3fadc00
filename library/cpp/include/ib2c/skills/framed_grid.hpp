// A grid stored with a frame of one cell around it, header-only C++14 (for freestanding builds).
//
// The grid planners (grid_astar.hpp, grid_wavefront.hpp) keep a rows x cols grid row-major in
// (rows + 2) x (cols + 2) cells whose outer ring stays blocked, so every neighbour of an inner
// cell is in the buffer and a step needs no bounds test.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ib2c {
namespace skills {

struct GridCell {
  int row;
  int col;
};

class FramedGrid {
 protected:
  FramedGrid(int rows, int cols) noexcept : rows_(rows), cols_(cols), width_(cols + 2) {}

  bool inside(GridCell cell) const noexcept {
    return cell.row >= 0 && cell.row < rows_ && cell.col >= 0 && cell.col < cols_;
  }
  /// The framed buffer's index of inner cell (row, col).
  std::int32_t index(int row, int col) const noexcept {
    return static_cast<std::int32_t>((row + 1) * width_ + col + 1);
  }
  /// The inner cell at a framed buffer's index.
  GridCell cell_of(std::int32_t index) const noexcept {
    return GridCell{index / width_ - 1, index % width_ - 1};
  }
  /// Turn a path found from the goal into one from the start.
  static void reverse(GridCell* cells, std::size_t count) noexcept {
    for (std::size_t i = 0; i < count / 2; ++i) {
      const GridCell swap = cells[i];
      cells[i] = cells[count - 1 - i];
      cells[count - 1 - i] = swap;
    }
  }

  int rows_;
  int cols_;
  int width_;  // of a framed row: cols + 2
};

}  // namespace skills
}  // namespace ib2c
