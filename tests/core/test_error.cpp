// The debug-assertion tier of core/error.hpp, forced on in this translation unit (the test build
// is Release, where NDEBUG turns it off): MOTIONGEN_ASSERT throws motiongen::Error naming the
// condition, file and line after the caller's parts. No motiongen algorithm is instantiated
// here, so forcing the macro on cannot make two TUs see different inline functions.
#define MOTIONGEN_ENABLE_ASSERTS
#include "motiongen/core/error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace motiongen {
namespace {

using ::testing::HasSubstr;

static_assert(kAssertsEnabled);

int checked_index(int i, int n) {
  MOTIONGEN_ASSERT(i >= 0 && i < n, "index ", i, " out of range [0, ", n, ")");
  return i;
}

TEST(Assert, FailingConditionThrowsErrorWithPartsConditionAndLocation) {
  EXPECT_EQ(checked_index(2, 3), 2);
  try {
    checked_index(5, 3);
    FAIL() << "no throw";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("motiongen assertion failed: index 5 out of range [0, 3)"));
    EXPECT_THAT(what, HasSubstr("i >= 0 && i < n"));
    EXPECT_THAT(what, HasSubstr("test_error.cpp:"));
  }
}

TEST(Assert, WorksWithoutMessageParts) {
  int evaluated = 0;
  MOTIONGEN_ASSERT((++evaluated, true));
  EXPECT_EQ(evaluated, 1);
  EXPECT_THROW(MOTIONGEN_ASSERT(evaluated == 0), Error);
}

}  // namespace
}  // namespace motiongen
