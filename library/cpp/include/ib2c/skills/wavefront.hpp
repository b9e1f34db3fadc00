// Wavefront flooding for grids whose size is known at run time, on the heap, header-only C++17.
//
// The algorithm is BasicGridWavefront of grid_wavefront.hpp (where its conventions are
// listed), numbering cells as ib2c.library.navigation.wavefront does. Controllers use
// FixedGridWavefront instead.
#pragma once

#include "ib2c/skills/grid_wavefront.hpp"
#include "ib2c/skills/heap_buffer.hpp"

namespace ib2c {
namespace skills {

using GridWavefront = BasicGridWavefront<HeapBuffer>;

}  // namespace skills
}  // namespace ib2c
