// Buffer of a capacity fixed at compile time, header-only C++14 (for freestanding builds).
//
// The storage of the grid planners (grid_astar.hpp, grid_wavefront.hpp) in controllers that
// must not touch the heap: the elements live in the object itself, `assign` chooses how many
// of them are in use. heap_buffer.hpp has the same interface over std::vector.
#pragma once

#include <array>
#include <cstddef>

namespace ib2c {
namespace skills {

template <class Element, std::size_t Capacity>
class FixedBuffer {
 public:
  /// Use the first `count` elements, each set to `value`; false (and none in use) when
  /// `count` exceeds the capacity.
  bool assign(std::size_t count, const Element& value) noexcept {
    if (count > Capacity) {
      count_ = 0;
      return false;
    }
    count_ = count;
    for (std::size_t n = 0; n < count; ++n) items_[n] = value;
    return true;
  }
  Element& operator[](std::size_t index) noexcept { return items_[index]; }
  const Element& operator[](std::size_t index) const noexcept { return items_[index]; }
  Element* data() noexcept { return items_.data(); }
  const Element* data() const noexcept { return items_.data(); }
  Element* begin() noexcept { return items_.data(); }
  Element* end() noexcept { return items_.data() + count_; }
  std::size_t size() const noexcept { return count_; }

 private:
  std::array<Element, Capacity> items_{};
  std::size_t count_ = 0;
};

}  // namespace skills
}  // namespace ib2c
