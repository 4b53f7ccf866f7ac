// Rng (determinism, streams, sampler moments, errors) and the Plant concept.
//
// Moment tests draw n samples and accept |estimate - theory| <= 5 standard errors, the standard
// error of the mean being sqrt(var / n) and that of the variance sqrt((m4 - var^2) / n) with m4
// the fourth central moment estimated from the same sample; a false failure has probability
// below 1e-6 per check, and the seeds are fixed so the result is reproducible anyway.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "error_message.hpp"

#include "motiongen/core/plant.hpp"
#include "motiongen/core/rng.hpp"

namespace motiongen {
namespace {

using ::testing::HasSubstr;

using test::error_message;

struct Moments {
  double mean, var, se_mean, se_var;
};

template <class Draw>
Moments sample_moments(Draw&& draw, int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (auto& v : x) v = draw();
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double m2 = 0, m4 = 0;
  for (double v : x) {
    const double d = (v - mean) * (v - mean);
    m2 += d;
    m4 += d * d;
  }
  m2 /= n;
  m4 /= n;
  return {mean, m2, std::sqrt(m2 / n), std::sqrt((m4 - m2 * m2) / n)};
}

void expect_moments(const Moments& m, double mean, double var) {
  EXPECT_NEAR(m.mean, mean, 5 * m.se_mean);
  EXPECT_NEAR(m.var, var, 5 * m.se_var);
}

constexpr int kSamples = 200000;

TEST(Rng, SameSeedSameSequence) {
  Rng a(1234), b(1234), c(1235);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs |= x != c.next_u64();
  }
  EXPECT_TRUE(differs);
  // The samplers too, including the cached second polar normal.
  Rng d(7), e(7);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(d.normal(), e.normal());
    EXPECT_EQ(d.gamma(0.7), e.gamma(0.7));
    EXPECT_EQ(d.beta(2.0, 3.0), e.beta(2.0, 3.0));
  }
}

TEST(Rng, ReseedRestartsTheSequence) {
  Rng a(99);
  const auto first = a.next_u64();
  a.normal();  // leaves a cached normal behind, which reseed must drop
  a.reseed(99);
  EXPECT_EQ(a.next_u64(), first);
}

TEST(Rng, SplitDependsOnSeedAndStreamOnly) {
  Rng parent(42);
  Rng early = parent.split(3);
  for (int i = 0; i < 517; ++i) parent.next_u64();
  parent.normal();
  Rng late = parent.split(3);
  Rng other = parent.split(4);
  Rng other_seed = Rng(43).split(3);
  int same_as_other = 0, same_as_other_seed = 0, same_as_parent = 0;
  Rng fresh_parent(42);
  for (int i = 0; i < 1000; ++i) {
    const auto x = early.next_u64();
    EXPECT_EQ(x, late.next_u64());
    same_as_other += x == other.next_u64();
    same_as_other_seed += x == other_seed.next_u64();
    same_as_parent += x == fresh_parent.next_u64();
  }
  EXPECT_EQ(same_as_other, 0);
  EXPECT_EQ(same_as_other_seed, 0);
  EXPECT_EQ(same_as_parent, 0);
  // The constructor's stream argument also selects distinct sequences.
  Rng s0(5, 0), s1(5, 1);
  EXPECT_NE(s0.next_u64(), s1.next_u64());
}

TEST(Rng, SplitStreamsAreUncorrelated) {
  // Correlation of uniforms from two sibling streams: standard error 1/sqrt(n).
  Rng parent(2024);
  Rng a = parent.split(0), b = parent.split(1);
  const int n = kSamples;
  double sab = 0, sa = 0, sb = 0, saa = 0, sbb = 0;
  for (int i = 0; i < n; ++i) {
    const double x = a.uniform(), y = b.uniform();
    sab += x * y;
    sa += x;
    sb += y;
    saa += x * x;
    sbb += y * y;
  }
  const double cov = sab / n - (sa / n) * (sb / n);
  const double corr = cov / std::sqrt((saa / n - sa * sa / n / n) * (sbb / n - sb * sb / n / n));
  EXPECT_LT(std::abs(corr), 5.0 / std::sqrt(n));
}

TEST(Rng, UniformMomentsAndRange) {
  Rng rng(1);
  double lo = 1.0, hi = 0.0;
  const auto m = sample_moments(
      [&] {
        const double u = rng.uniform();
        lo = std::min(lo, u);
        hi = std::max(hi, u);
        return u;
      },
      kSamples);
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  expect_moments(m, 0.5, 1.0 / 12.0);
  const auto ab = sample_moments([&] { return rng.uniform(-2.0, 3.0); }, kSamples);
  expect_moments(ab, 0.5, 25.0 / 12.0);
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform_open();
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(Rng, UniformIndexIsUniform) {
  // Each of 10 counts is Binomial(n, 0.1): standard error sqrt(n 0.1 0.9).
  Rng rng(3);
  const int n = kSamples;
  std::vector<int> counts(10, 0);
  for (int i = 0; i < n; ++i) {
    const auto k = rng.uniform_index(10);
    ASSERT_LT(k, 10u);
    ++counts[k];
  }
  const double se = std::sqrt(n * 0.1 * 0.9);
  for (int c : counts) EXPECT_NEAR(c, 0.1 * n, 5 * se);
}

TEST(Rng, NormalMoments) {
  Rng rng(11);
  expect_moments(sample_moments([&] { return rng.normal(); }, kSamples), 0.0, 1.0);
  expect_moments(sample_moments([&] { return rng.normal(2.0, 0.5); }, kSamples), 2.0, 0.25);
}

TEST(Rng, GammaMoments) {
  // Gamma(k, theta): mean k theta, variance k theta^2; k < 1 goes through the boosting branch.
  Rng rng(12);
  for (const auto& params : std::vector<std::pair<double, double>>{{0.3, 1.0}, {1.0, 2.0}, {4.5, 0.5}}) {
    const double k = params.first, theta = params.second;  // not a structured binding: lambdas capture it
    SCOPED_TRACE(testing::Message() << "shape " << k << " scale " << theta);
    double min = 1.0;
    const auto m = sample_moments(
        [&] {
          const double g = rng.gamma(k, theta);
          min = std::min(min, g);
          return g;
        },
        kSamples);
    EXPECT_GT(min, 0.0);
    expect_moments(m, k * theta, k * theta * theta);
  }
}

TEST(Rng, BetaMomentsAndSupport) {
  Rng rng(13);
  for (const auto& params : std::vector<std::pair<double, double>>{{0.5, 0.5}, {2.0, 5.0}, {1.0, 1.0}, {8.0, 3.0}}) {
    const double a = params.first, b = params.second;
    SCOPED_TRACE(testing::Message() << "a " << a << " b " << b);
    bool inside = true;
    const auto m = sample_moments(
        [&] {
          const double x = rng.beta(a, b);
          inside = inside && x > 0.0 && x < 1.0;
          return x;
        },
        kSamples);
    EXPECT_TRUE(inside);
    const double s = a + b;
    expect_moments(m, a / s, a * b / (s * s * (s + 1)));
  }
}

TEST(Rng, ShuffleIsAReproduciblePermutation) {
  std::vector<int> base(100);
  std::iota(base.begin(), base.end(), 0);
  auto x = base, y = base, z = base;
  Rng(5).shuffle(x.begin(), x.end());
  Rng(5).shuffle(y.begin(), y.end());
  Rng(6).shuffle(z.begin(), z.end());
  EXPECT_EQ(x, y);
  EXPECT_NE(x, base);  // identity has probability 1/100!
  EXPECT_NE(x, z);
  std::sort(x.begin(), x.end());
  EXPECT_EQ(x, base);
  // Every position is equally likely for an element: first element's final slot over many
  // shuffles of 4 lands in each slot with probability 1/4.
  Rng rng(8);
  std::vector<int> slot(4, 0);
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    std::vector<int> v{0, 1, 2, 3};
    rng.shuffle(v.begin(), v.end());
    ++slot[static_cast<std::size_t>(std::find(v.begin(), v.end(), 0) - v.begin())];
  }
  for (int c : slot) EXPECT_NEAR(c, n / 4.0, 5 * std::sqrt(n * 0.25 * 0.75));
}

TEST(Rng, FillHelpers) {
  Rng a(21), b(21);
  Eigen::MatrixXd m(3, 4);
  a.fill_normal(m);
  for (Eigen::Index j = 0; j < 4; ++j)
    for (Eigen::Index i = 0; i < 3; ++i) EXPECT_EQ(m(i, j), b.normal());
  Eigen::VectorXf v(50);
  a.fill_uniform(v, -1.0, 1.0);
  EXPECT_GE(v.minCoeff(), -1.0f);
  EXPECT_LE(v.maxCoeff(), 1.0f);
}

TEST(Rng, BadParametersThrow) {
  Rng rng(0);
  EXPECT_THAT(error_message([&] { rng.uniform(1.0, 0.0); }), HasSubstr("lo <= hi"));
  EXPECT_THAT(error_message([&] { rng.uniform_index(0); }), HasSubstr("n must be positive"));
  EXPECT_THAT(error_message([&] { rng.normal(0.0, -1.0); }), HasSubstr("stddev"));
  EXPECT_THAT(error_message([&] { rng.gamma(0.0); }), HasSubstr("shape must be positive"));
  EXPECT_THAT(error_message([&] { rng.gamma(1.0, -2.0); }), HasSubstr("scale must be positive"));
  EXPECT_THAT(error_message([&] { rng.beta(1.0, std::nan("")); }), HasSubstr("a and b must be positive"));
}

// ---- Plant ---------------------------------------------------------------------------------

// First-order lag towards the reference, with an optional random initial offset: the smallest
// thing that fills the interface the way the flexible-joint simulator and a real driver will.
class ToyPlant {
 public:
  ToyPlant(Index dof, double dt, double tau) : dof_(dof), dt_(dt), tau_(tau), q_(Eigen::VectorXd::Zero(dof)) {}
  [[nodiscard]] Index dof() const { return dof_; }
  [[nodiscard]] double dt() const { return dt_; }
  void reset(Rng& rng, const PlantVector& q0, PlantObservation& obs) {
    check_size(q0.size(), dof_, "ToyPlant::reset: q0");
    obs.check_dof(dof_);
    for (Index i = 0; i < dof_; ++i) q_(i) = q0(i) + rng.normal(0.0, 1e-3);
    t_ = 0.0;
    obs.t = 0.0;
    obs.q = q_;
    obs.qd.setZero();
    obs.has_effort = false;
  }
  void command(const PlantVector& q_ref, const PlantVector& qd_ref, PlantObservation& obs) {
    check_size(q_ref.size(), dof_, "ToyPlant::command: q_ref");
    check_size(qd_ref.size(), dof_, "ToyPlant::command: qd_ref");
    obs.check_dof(dof_);
    const double alpha = dt_ / (tau_ + dt_);
    obs.qd = alpha * (q_ref - q_) / dt_;
    q_ += alpha * (q_ref - q_);
    t_ += dt_;
    obs.t = t_;
    obs.q = q_;
    obs.has_effort = false;
  }

 private:
  Index dof_;
  double dt_, tau_, t_ = 0.0;
  Eigen::VectorXd q_;
};
static_assert(Plant<ToyPlant>);

struct PlantWithoutDt {
  Index dof() const { return 1; }
  void reset(Rng&, const Eigen::VectorXd&, PlantObservation&) {}
  void command(const Eigen::VectorXd&, const Eigen::VectorXd&, PlantObservation&) {}
};
static_assert(!Plant<PlantWithoutDt>);

struct PlantWithOldReset {  // reset without the observation buffer
  Index dof() const { return 1; }
  double dt() const { return 0.05; }
  void reset(Rng&, const Eigen::VectorXd&) {}
  void command(const Eigen::VectorXd&, const Eigen::VectorXd&, PlantObservation&) {}
};
static_assert(!Plant<PlantWithOldReset>);

struct PlantWithWrongCommand {  // command without the observation buffer
  Index dof() const { return 1; }
  double dt() const { return 0.05; }
  void reset(Rng&, const Eigen::VectorXd&, PlantObservation&) {}
  void command(const Eigen::VectorXd&, const Eigen::VectorXd&) {}
};
static_assert(!Plant<PlantWithWrongCommand>);

// Taking const Eigen::VectorXd& still fills the concept (a column converts, with a copy).
struct PlantTakingVectors {
  Index dof() const { return 1; }
  double dt() const { return 0.05; }
  void reset(Rng&, const Eigen::VectorXd&, PlantObservation&) {}
  void command(const Eigen::VectorXd&, const Eigen::VectorXd&, PlantObservation&) {}
};
static_assert(Plant<PlantTakingVectors>);

// Generic code written against the concept only.
template <Plant P>
double run_to(P& plant, Rng& rng, const Eigen::VectorXd& q0, const Eigen::VectorXd& goal, int steps) {
  PlantObservation obs(plant.dof());
  plant.reset(rng, q0, obs);
  EXPECT_EQ(obs.t, 0.0);
  EXPECT_LT((obs.q - q0).norm(), 1e-2);  // the start state, perturbed by the plant's noise
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(plant.dof());
  for (int k = 0; k < steps; ++k) plant.command(goal, zero, obs);
  EXPECT_NEAR(obs.t, steps * plant.dt(), 1e-12);
  return (obs.q - goal).norm();
}

TEST(Plant, ToyPlantRunsThroughTheConcept) {
  ToyPlant plant(3, 0.05, 0.1);
  Rng a(1), b(1);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(3), goal = Eigen::VectorXd::Constant(3, 0.5);
  const double err = run_to(plant, a, q0, goal, 100);
  EXPECT_LT(err, 1e-6);
  EXPECT_EQ(err, run_to(plant, b, q0, goal, 100));  // same seed, same episode
}

// A reference trajectory is a dof x T matrix: its columns reach the plant without a copy.
TEST(Plant, MatrixColumnsPassWithoutAllocation) {
  ToyPlant plant(3, 0.05, 0.1);
  Rng rng(2);
  Eigen::MatrixXd Q(3, 20), Qd = Eigen::MatrixXd::Zero(3, 20);
  for (Index k = 0; k < Q.cols(); ++k) Q.col(k).setConstant(0.01 * static_cast<double>(k));
  PlantObservation obs(3);
  plant.reset(rng, Q.col(0), obs);
  std::size_t allocations = 0;
  {
    test::AllocationCounter guard;
    for (Index k = 0; k < Q.cols(); ++k) plant.command(Q.col(k), Qd.col(k), obs);
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_NEAR(obs.t, 20 * 0.05, 1e-12);
  EXPECT_GT(obs.q(0), 0.0);  // it followed the columns
  EXPECT_THAT(error_message([&] { plant.command(Q.col(0).head(2), Qd.col(0), obs); }),
              HasSubstr("ToyPlant::command: q_ref: expected size 3, got 2"));
}

// In this (Release) TU the debug tier follows NDEBUG: disabled, the condition is not evaluated.
TEST(Assert, FollowsTheBuildType) {
  int evaluated = 0;
  MOTIONGEN_ASSERT((++evaluated, true), "never fails");
  EXPECT_EQ(evaluated, kAssertsEnabled ? 1 : 0);
}

TEST(Plant, ObservationBuffersAreChecked) {
  PlantObservation obs(2);
  EXPECT_EQ(obs.q.size(), 2);
  EXPECT_FALSE(obs.has_effort);
  EXPECT_THAT(error_message([&] { obs.check_dof(3); }), HasSubstr("PlantObservation: q: expected size 3, got 2"));
  EXPECT_THAT(error_message([] { PlantObservation bad(0); }), HasSubstr("dof must be at least 1"));
}

}  // namespace
}  // namespace motiongen
