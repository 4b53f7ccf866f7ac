// ThreadPool: every task runs once, on its thread's fixed block; errors come back to the caller.
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "motiongen/core/parallel.hpp"
#include "error_message.hpp"

namespace {

using namespace motiongen;
using motiongen::test::error_message;
using ::testing::HasSubstr;

TEST(ThreadPool, RunsEveryTaskOnceOnFixedBlocks) {
  ThreadPool pool(3);
  std::vector<int> seen(100, 0), thread_of(100, -1);
  pool.run(100, [&](Index i, int t) {
    ++seen[static_cast<std::size_t>(i)];
    thread_of[static_cast<std::size_t>(i)] = t;
  });
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(seen[static_cast<std::size_t>(i)], 1);
    const int t = thread_of[static_cast<std::size_t>(i)];
    EXPECT_GE(i, ThreadPool::block_begin(100, 3, t));
    EXPECT_LT(i, ThreadPool::block_begin(100, 3, t + 1));
  }
  EXPECT_THAT(error_message([&] { pool.run(10, [](Index i, int) { if (i == 7) fail("task 7 failed"); }); }),
              HasSubstr("task 7 failed"));
  pool.run(0, [](Index, int) {});
  EXPECT_THAT(error_message([] { ThreadPool bad(0); }), HasSubstr("threads must be at least 1"));
}

}  // namespace
