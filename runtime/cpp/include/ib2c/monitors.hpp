// Run-time monitors of generated controllers (spec 7), the C++ counterpart of
// ib2c.runtime.monitors: principles 1 and 2 (absolute tolerance 1e-6), the derived-activity
// bound and NaN and range guards, each reported through a callback with the behaviour's name
// and the cycle number, without stopping the controller. Generated code calls these only when
// it was generated with --monitors, so a controller without monitors pays nothing.
#ifndef IB2C_MONITORS_HPP
#define IB2C_MONITORS_HPP

#include <cstdint>

namespace ib2c {

/// What was violated.
enum class ViolationKind : int { P1 = 1, P2 = 2, Derived = 3, MetaRange = 4, NonFinite = 5 };

/// One violation in the controller's scalar type T (a float build pulls in no double
/// arithmetic); the strings are static and outlive the call.
template <class T>
struct Violation {
  std::uint64_t cycle;
  const char* behaviour;
  ViolationKind kind;
  const char* what;  // "activity", "target rating", a derived or output name
  T value;           // the offending value
  T bound;           // the activation, previous activity or activity it was checked against
};

/// Receives violations; `context` is passed back unchanged.
template <class T>
using ViolationCallback = void (*)(const Violation<T>& violation, void* context);

/// Reports to an optional callback and counts what it reported.
template <class T>
class Monitor {
 public:
  static constexpr T kTolerance = T(1e-6);

  ViolationCallback<T> callback = nullptr;
  void* context = nullptr;
  std::uint64_t count = 0;

  /// NaN or a value outside [0, 1] is reported and replaced by 0.
  T meta(std::uint64_t cycle, const char* behaviour, const char* what, T value) noexcept {
    if (value >= T(0) && value <= T(1)) return value;
    report({cycle, behaviour, ViolationKind::MetaRange, what, value, T(0)});
    return T(0);
  }

  /// Principle 1 (a <= iota) and principle 2 (r = 0 and iota constant => a constant); the
  /// caller keeps the previous (iota, activity, rating) of the behaviour in `history`.
  /// Fusion behaviours and groups pass goal_state = false: their activity follows their
  /// channels' (principle 4), so principle 2 is checked on the channels, not on them.
  void activity(std::uint64_t cycle, const char* behaviour, T iota, T activity, T rating,
                T* history, bool& seen, bool goal_state = true) noexcept {
    if (activity > iota + kTolerance) {
      report({cycle, behaviour, ViolationKind::P1, "activity", activity, iota});
    }
    if (goal_state && seen && rating == T(0) && history[2] == T(0) &&
        distance(iota, history[0]) <= kTolerance &&
        distance(activity, history[1]) > kTolerance) {
      report({cycle, behaviour, ViolationKind::P2, "activity", activity, history[1]});
    }
    history[0] = iota;
    history[1] = activity;
    history[2] = rating;
    seen = true;
  }

  /// A derived activity must not exceed the activity.
  void derived(std::uint64_t cycle, const char* behaviour, const char* name, T value,
               T activity) noexcept {
    if (value > activity + kTolerance) {
      report({cycle, behaviour, ViolationKind::Derived, name, value, activity});
    }
  }

  /// A control output that is NaN or infinite.
  void finite(std::uint64_t cycle, const char* behaviour, const char* name, T value) noexcept {
    // x - x is 0 for every finite x and NaN for NaN and the infinities; no <cmath> needed.
    if (!(value - value == T(0))) {
      report({cycle, behaviour, ViolationKind::NonFinite, name, value, T(0)});
    }
  }

 private:
  static T distance(T a, T b) noexcept { return a > b ? a - b : b - a; }

  void report(const Violation<T>& violation) noexcept {
    ++count;
    if (callback != nullptr) callback(violation, context);
  }
};

}  // namespace ib2c

#endif  // IB2C_MONITORS_HPP
