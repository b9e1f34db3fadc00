// Buffer sized at run time on the heap, header-only C++17 (hosted builds).
//
// The storage of GridAstar and GridWavefront, the planners for grids whose size is known only
// at run time (tests, benchmarks); controllers use FixedBuffer (fixed_buffer.hpp), whose
// interface this repeats. The capacity parameter is only there to match it.
#pragma once

#include <cstddef>
#include <vector>

namespace ib2c {
namespace skills {

template <class Element, std::size_t Capacity = 0>
class HeapBuffer {
 public:
  /// Use `count` elements, each set to `value` (allocates; always true).
  bool assign(std::size_t count, const Element& value) {
    items_.assign(count, value);
    return true;
  }
  Element& operator[](std::size_t index) noexcept { return items_[index]; }
  const Element& operator[](std::size_t index) const noexcept { return items_[index]; }
  Element* data() noexcept { return items_.data(); }
  const Element* data() const noexcept { return items_.data(); }
  Element* begin() noexcept { return items_.data(); }
  Element* end() noexcept { return items_.data() + items_.size(); }
  std::size_t size() const noexcept { return items_.size(); }

 private:
  std::vector<Element> items_;
};

}  // namespace skills
}  // namespace ib2c
