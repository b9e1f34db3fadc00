// Obstacles of a grid grown by a disc, header-only C++17: the raster form of grown obstacles.
//
// Mirrors ib2c.library.navigation.grown_obstacles.dilate_grid: a cell is blocked when its
// centre lies within `radius` of an obstacle cell's centre, i.e. for every offset (di, dk) with
// hypot(di, dk) * resolution <= radius. Offsets of the grid's longer side or more never land on
// the grid, so the disc is cut there. Allocates nothing, throws nothing.
#pragma once

#include <cmath>
#include <cstddef>

namespace ib2c {
namespace skills {

/// Grows `obstacles` (Columns x Rows, row-major, non-zero blocked) into `blocked` by the disc of
/// `radius` [m] on cells of edge `resolution` [m]; `span` holds max(Columns, Rows) longs of
/// scratch. A radius that is not positive copies the obstacles.
template <class T, std::size_t Columns, std::size_t Rows>
void grow_obstacles(const unsigned char* obstacles, T radius, T resolution, long* span,
                    unsigned char* blocked) noexcept {
  constexpr std::size_t kCells = Columns * Rows;
  constexpr std::size_t kSpan = Columns > Rows ? Columns : Rows;
  if (!(radius > T(0))) {
    for (std::size_t cell = 0; cell < kCells; ++cell) blocked[cell] = obstacles[cell];
    return;
  }
  const T whole = std::floor(radius / resolution);
  const long reach = whole < T(kSpan - 1) ? static_cast<long>(whole)
                                             : static_cast<long>(kSpan - 1);
  // span[|dk|]: the largest |di| inside the disc on that row of offsets, -1 for none
  for (long dk = 0; dk <= reach; ++dk) {
    long widest = -1;
    while (widest < reach && std::hypot(T(widest + 1), T(dk)) * resolution <= radius) ++widest;
    span[static_cast<std::size_t>(dk)] = widest;
  }
  for (std::size_t cell = 0; cell < kCells; ++cell) blocked[cell] = 0;
  for (std::size_t k = 0; k < Rows; ++k) {
    for (std::size_t i = 0; i < Columns; ++i) {
      if (obstacles[k * Columns + i] == 0) continue;
      for (long dk = -reach; dk <= reach; ++dk) {
        const long width = span[static_cast<std::size_t>(dk < 0 ? -dk : dk)];
        const long r = static_cast<long>(k) + dk;
        if (width < 0 || r < 0 || r >= static_cast<long>(Rows)) continue;
        const long first = static_cast<long>(i) - width < 0 ? 0 : static_cast<long>(i) - width;
        const long last = static_cast<long>(i) + width >= static_cast<long>(Columns)
                              ? static_cast<long>(Columns) - 1
                              : static_cast<long>(i) + width;
        unsigned char* line = &blocked[static_cast<std::size_t>(r) * Columns];
        for (long c = first; c <= last; ++c) line[c] = 1;
      }
    }
  }
}

}  // namespace skills
}  // namespace ib2c
