// Grid A* for grids whose size is known at run time, on the heap, header-only C++17.
//
// The algorithm is BasicGridAstar of grid_astar.hpp (where its conventions are listed) with
// double costs, so paths, costs and expansion counts agree exactly with
// ib2c.library.navigation.astar.grid_astar. Controllers use FixedGridAstar instead.
#pragma once

#include "ib2c/skills/grid_astar.hpp"
#include "ib2c/skills/heap_buffer.hpp"

namespace ib2c {
namespace skills {

using GridAstar = BasicGridAstar<double, HeapBuffer>;

}  // namespace skills
}  // namespace ib2c
