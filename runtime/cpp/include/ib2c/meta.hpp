// Meta-signal helpers of generated controllers, C++ counterpart of ib2c.library.fusion.meta_value
// and of the skill calls of ib2c.runtime.nodes.
#ifndef IB2C_META_HPP
#define IB2C_META_HPP

#include <type_traits>
#include <utility>

#include "ib2c/math.hpp"

namespace ib2c {

/// A meta signal as the framework uses it: NaN or a value outside [0, 1] becomes 0.
template <class T>
IB2C_ALWAYS_INLINE inline T meta_value(T value) noexcept {
#ifdef IB2C_SSE_SELECTS
  if constexpr (math::detail::kSelects<T>) {
    // The value and-ed with the mask of 0 <= value <= 1: a select without a branch.
    using math::detail::at_most;
    using math::detail::both;
    return both(value, both(at_most(T(0), value), at_most(value, T(1))));
  }
#endif
  return (value >= T(0) && value <= T(1)) ? value : T(0);
}

/// `meta_value` of a value known to lie in [0, 1] unless it is NaN: only NaN becomes 0.
template <class T>
IB2C_ALWAYS_INLINE inline T meta_nan(T value) noexcept {
#ifdef IB2C_SSE_SELECTS
  if constexpr (math::detail::kSelects<T>) {
    return math::detail::both(value, math::detail::ordered(value, value));
  }
#endif
  return value == value ? value : T(0);
}

namespace detail {

template <class Skill, class Inputs, class T, class = void>
struct has_commit : std::false_type {};

template <class Skill, class Inputs, class T>
struct has_commit<Skill, Inputs, T,
                  decltype(std::declval<Skill&>().commit(std::declval<const Inputs&>(),
                                                         std::declval<T>(), std::declval<T>()),
                           void())> : std::true_type {};

// The skill's commit, chosen by overload on has_commit (no `if constexpr`: C++14 compilers
// such as avr-gcc 5 take this header too).
template <class Skill, class Inputs, class T>
void commit(Skill& skill, const Inputs& inputs, T iota, T dt, std::true_type) noexcept {
  skill.commit(inputs, iota, dt);
}

template <class Skill, class Inputs, class T>
void commit(Skill&, const Inputs&, T, T, std::false_type) noexcept {}

}  // namespace detail

/// Advance a behaviour skill's internal state after the cycle, when the skill has any.
template <class Skill, class Inputs, class T>
void commit_skill(Skill& skill, const Inputs& inputs, T iota, T dt) noexcept {
  detail::commit(skill, inputs, iota, dt, detail::has_commit<Skill, Inputs, T>{});
}

}  // namespace ib2c

#endif  // IB2C_META_HPP
