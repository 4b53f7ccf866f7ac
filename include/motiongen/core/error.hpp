// motiongen::Error and the always-on argument checks used at every public entry point.
//
// Checks are not asserts: they run in every build type, and their message names what is wrong
// (both sizes, or the bad value and where it is), so that a wrong call fails at the call site
// with a sentence a user can act on (DESIGN.md, "Conventions").
//
// Two tiers, as Drake has DRAKE_THROW_UNLESS beside DRAKE_ASSERT:
//   check(...), check_size(...), ...   always on; public entry points validate their arguments.
//   MOTIONGEN_ASSERT(cond, parts...)   debug builds only (NDEBUG not defined, or
//                                      MOTIONGEN_ENABLE_ASSERTS defined before the first include):
//                                      the `_unchecked` inner-loop variants of the algorithms,
//                                      whose callers validated once outside the loop. Disabled,
//                                      neither the condition nor the parts are evaluated.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace motiongen {

/// The one exception type motiongen throws for bad input, unreadable files and broken invariants.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

template <class... Parts>
std::string concat(const Parts&... parts) {
  std::ostringstream os;
  os.precision(17);
  (os << ... << parts);
  return os.str();
}

}  // namespace detail

/// Throws Error built from the streamed parts, e.g. `fail("joint '", name, "' not found")`.
template <class... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  throw Error(detail::concat(parts...));
}

/// Throws Error(message parts) unless `condition` holds.
template <class... Parts>
void check(bool condition, const Parts&... parts) {
  if (!condition) fail(parts...);
}

/// Checks a size: "<what>: expected size 7, got 6". `what` may be several parts (streamed only
/// on failure, so a passing check never allocates).
template <class... What>
void check_size(Eigen::Index got, Eigen::Index expected, const What&... what) {
  if (got != expected) fail(what..., ": expected size ", expected, ", got ", got);
}

/// Checks a matrix shape: "<what>: expected 6x7, got 6x6".
template <class... What>
void check_shape(Eigen::Index rows, Eigen::Index cols, Eigen::Index expected_rows, Eigen::Index expected_cols,
                 const What&... what) {
  if (rows != expected_rows || cols != expected_cols)
    fail(what..., ": expected ", expected_rows, "x", expected_cols, ", got ", rows, "x", cols);
}

/// Checks that every entry is finite: "<what>: entry 3 is nan".
template <class Derived, class... What>
void check_finite(const Eigen::DenseBase<Derived>& x, const What&... what) {
  for (Eigen::Index j = 0; j < x.cols(); ++j)
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      if (!std::isfinite(static_cast<double>(x(i, j)))) {
        if (x.cols() == 1) fail(what..., ": entry ", i, " is ", static_cast<double>(x(i, j)));
        fail(what..., ": entry (", i, ", ", j, ") is ", static_cast<double>(x(i, j)));
      }
}

namespace detail {

template <class... Parts>
[[noreturn]] void assertion_failed(const char* condition, const char* file, int line, const Parts&... parts) {
  fail("motiongen assertion failed: ", parts..., (sizeof...(Parts) > 0 ? " " : ""), "(", condition, " at ", file, ":",
       line, ")");
}

}  // namespace detail

#if !defined(NDEBUG) || defined(MOTIONGEN_ENABLE_ASSERTS)
/// True when MOTIONGEN_ASSERT is active in this translation unit.
constexpr bool kAssertsEnabled = true;  // internal linkage: may differ between TUs
/// Debug-build check of an invariant the caller has already validated: throws Error naming the
/// condition, file and line after the streamed parts, e.g.
/// `MOTIONGEN_ASSERT(q.size() == model.nq(), "forward_kinematics_unchecked: q has size ", q.size())`.
#define MOTIONGEN_ASSERT(condition, ...)                                                          \
  do {                                                                                            \
    if (!(condition))                                                                             \
      ::motiongen::detail::assertion_failed(#condition, __FILE__, __LINE__ __VA_OPT__(, ) __VA_ARGS__); \
  } while (false)
#else
constexpr bool kAssertsEnabled = false;
// The condition stays in an unevaluated operand, so variables used only by it are not "unused".
#define MOTIONGEN_ASSERT(condition, ...)                \
  do {                                                  \
    static_cast<void>(sizeof((condition) ? 1 : 0));    \
  } while (false)
#endif

/// Checks a scalar: "<what> must be positive and finite, got -1".
template <class S>
void check_positive(S value, std::string_view what) {
  if (!(value > S(0)) || !std::isfinite(static_cast<double>(value)))
    fail(what, " must be positive and finite, got ", static_cast<double>(value));
}

}  // namespace motiongen
