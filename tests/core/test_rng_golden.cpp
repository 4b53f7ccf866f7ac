// Golden values of every Rng sampler for fixed seeds. The same seed must give the same stream on
// every platform, compiler and refactoring: a change here changes every seeded result in the
// project (learning curves, planner runs), so it has to be deliberate. The raw stream, unit
// uniforms, indices and shuffles are pinned exactly. uniform(lo, hi) is pinned to a few ulp:
// lo + (hi - lo) u rounds differently where the compiler contracts it to an FMA (-march=native
// here, seen in this test). Samplers that go through libm (log, sqrt, exp, pow) are pinned to
// 1e-13 relative, which any correctly rounded libm meets while a changed stream misses by far.
#include <cstdint>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "motiongen/core/rng.hpp"

namespace motiongen {
namespace {

void expect_close(double got, double want) { EXPECT_NEAR(got, want, 1e-13 * std::abs(want)) << "want " << want; }

TEST(RngGolden, RawStreamSeedStreamAndSplit) {
  Rng a(42);
  for (std::uint64_t want : {0x1620a7169b8c2ce7ull, 0xd10494b8365d38dbull, 0xba68e945269afcdeull, 0x2abce448be34d83bull})
    EXPECT_EQ(a.next_u64(), want);
  Rng b(42, 3);
  EXPECT_EQ(b.next_u64(), 0x4bbf4953f9844392ull);
  EXPECT_EQ(b.next_u64(), 0x8b82c45001f3cb69ull);
  Rng c = Rng(42).split(5);
  EXPECT_EQ(c.next_u64(), 0x280cda98fff5672eull);
  EXPECT_EQ(c.next_u64(), 0x92181418252723d7ull);
}

TEST(RngGolden, Uniforms) {
  Rng a(7);
  for (double want : {0x1.f5fa56ecf0c78p-2, 0x1.f322bb89e4848p-4, 0x1.06d935e9b98e1p-1}) EXPECT_EQ(a.uniform(), want);
  Rng b(7);
  for (double want : {0x1.f5fa56ecf0c7ap-2, 0x1.f322bb89e4848p-4, 0x1.06d935e9b98e1p-1})
    EXPECT_EQ(b.uniform_open(), want);
  Rng c(7);
  for (double want : {0x1.cde3b2a0b3e58p-2, -0x1.64052564e896ap+0, 0x1.223e0d909fc64p-1})
    EXPECT_NEAR(c.uniform(-2.0, 3.0), want, 1e-15);
  Rng d(13);
  Eigen::VectorXf x(3);
  d.fill_uniform(x, -1.0, 1.0);
  EXPECT_NEAR(x(0), -0x1.d8ae72p-1f, 1e-6f);
  EXPECT_NEAR(x(1), -0x1.e4be2ep-1f, 1e-6f);
  EXPECT_NEAR(x(2), -0x1.7bfb12p-2f, 1e-6f);
}

TEST(RngGolden, IndicesAndShuffle) {
  Rng a(7);
  for (std::uint64_t want : {4, 1, 5, 6, 8, 3}) EXPECT_EQ(a.uniform_index(10), want);
  Rng b(11);
  std::vector<int> v(8);
  std::iota(v.begin(), v.end(), 0);
  b.shuffle(v.begin(), v.end());
  EXPECT_EQ(v, (std::vector<int>{7, 3, 4, 5, 0, 1, 2, 6}));
}

TEST(RngGolden, NormalGammaBeta) {
  Rng a(9);
  for (double want : {-0.82703673601108363, -0.39302990477076694, -0.70253432188673204, -0.19150984043992569})
    expect_close(a.normal(), want);
  Rng b(9);
  for (double want : {0.52721112695536176, 0.31607770674145602, 1.0423774177686351}) expect_close(b.gamma(0.5), want);
  Rng c(9);
  for (double want : {2.3261290928790737, 3.276211041758307, 10.253377503751393}) expect_close(c.gamma(2.5, 2.0), want);
  Rng d(9);
  for (double want : {0.28094903335633842, 0.76286938490418144, 0.44829635348147084}) expect_close(d.beta(2.0, 3.0), want);
  Rng e(13);
  Eigen::VectorXd x(3);
  e.fill_normal(x);
  expect_close(x(0), -0.063676462037736428);
  expect_close(x(1), -0.15801155864885219);
  expect_close(x(2), 1.2296531766982504);
}

}  // namespace
}  // namespace motiongen
