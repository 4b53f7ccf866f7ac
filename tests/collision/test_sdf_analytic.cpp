// edt.hpp and primitives.hpp: the signed EDT against brute force (both signs, edge cases),
// closed-form primitive distances at known points, their gradients against finite differences,
// the union, and bad input.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_message.hpp"
#include "sdf_test_util.hpp"

#include "motiongen/collision/edt.hpp"
#include "motiongen/collision/primitives.hpp"

namespace motiongen::collision {
namespace {

using ::testing::HasSubstr;
using Eigen::Vector3d;
using motiongen::test::error_message;

// ---- EDT ----------------------------------------------------------------------------------

// Brute-force signed distance in voxel units with the half-voxel (faces) convention.
std::vector<double> brute_force_signed(const std::vector<std::uint8_t>& occ, const GridDims& n) {
  std::vector<double> out(occ.size());
  const double cap = std::sqrt(double(n(0) * n(0) + n(1) * n(1) + n(2) * n(2)));
  auto idx = [&](Index i, Index j, Index k) { return static_cast<std::size_t>(i + n(0) * (j + n(1) * k)); };
  for (Index k = 0; k < n(2); ++k)
    for (Index j = 0; j < n(1); ++j)
      for (Index i = 0; i < n(0); ++i) {
        const bool inside = occ[idx(i, j, k)] != 0;
        double best = std::numeric_limits<double>::infinity();
        for (Index c = 0; c < n(2); ++c)
          for (Index b = 0; b < n(1); ++b)
            for (Index a = 0; a < n(0); ++a)
              if ((occ[idx(a, b, c)] != 0) != inside)
                best = std::min(best, double((a - i) * (a - i) + (b - j) * (b - j) + (c - k) * (c - k)));
        const double d = std::isinf(best) ? cap : std::sqrt(best) - 0.5;
        out[idx(i, j, k)] = inside ? -d : d;
      }
  return out;
}

TEST(Edt, SignedTransformMatchesBruteForceOnRandomGrids) {
  Rng rng(11);
  const GridDims shapes[] = {{17, 13, 11}, {1, 9, 7}, {8, 1, 1}, {5, 6, 2}, {12, 3, 9}};
  const double densities[] = {0.02, 0.2, 0.5, 0.9};
  int checked_inside = 0, checked_outside = 0;
  for (const auto& n : shapes)
    for (double density : densities) {
      std::vector<std::uint8_t> occ(static_cast<std::size_t>(n.prod()));
      for (auto& o : occ) o = rng.uniform() < density ? 1 : 0;
      const std::vector<float> sdf = signed_distance_transform(occ, n);
      const std::vector<double> ref = brute_force_signed(occ, n);
      for (std::size_t i = 0; i < occ.size(); ++i) {
        ASSERT_NEAR(sdf[i], ref[i], 1e-5) << "voxel " << i << " of " << n.transpose() << ", density " << density;
        (occ[i] ? checked_inside : checked_outside) += 1;
      }
    }
  EXPECT_GT(checked_inside, 500);
  EXPECT_GT(checked_outside, 500);
}

TEST(Edt, SquaredTransformOfSampledFunctionIsExact) {
  // FH transform a sampled function, not only a binary image: D(x) = min_y |x - y|^2 + f(y).
  Rng rng(3);
  const GridDims n(6, 5, 4);
  std::vector<float> f(static_cast<std::size_t>(n.prod()));
  for (auto& v : f) v = rng.uniform() < 0.3 ? float(rng.uniform_index(20)) : std::numeric_limits<float>::infinity();
  std::vector<float> d = f;
  squared_distance_transform(d, n);
  for (Index k = 0; k < n(2); ++k)
    for (Index j = 0; j < n(1); ++j)
      for (Index i = 0; i < n(0); ++i) {
        double best = std::numeric_limits<double>::infinity();
        for (Index c = 0; c < n(2); ++c)
          for (Index b = 0; b < n(1); ++b)
            for (Index a = 0; a < n(0); ++a)
              best = std::min(best, double((a - i) * (a - i) + (b - j) * (b - j) + (c - k) * (c - k)) +
                                        double(f[static_cast<std::size_t>(a + n(0) * (b + n(1) * c))]));
        EXPECT_EQ(double(d[static_cast<std::size_t>(i + n(0) * (j + n(1) * k))]), best);
      }
}

TEST(Edt, ZeroLevelIsOnVoxelFaces) {
  // One occupied voxel: its face neighbours read +1/2, itself -1/2, a diagonal neighbour sqrt(2) - 1/2.
  const GridDims n(5, 5, 5);
  std::vector<std::uint8_t> occ(125, 0);
  occ[2 + 5 * (2 + 5 * 2)] = 1;
  const auto sdf = signed_distance_transform(occ, n);
  EXPECT_FLOAT_EQ(sdf[2 + 5 * (2 + 5 * 2)], -0.5f);
  EXPECT_FLOAT_EQ(sdf[3 + 5 * (2 + 5 * 2)], 0.5f);
  EXPECT_FLOAT_EQ(sdf[3 + 5 * (3 + 5 * 2)], float(std::sqrt(2.0) - 0.5));
}

TEST(Edt, EmptyAndFullGridsAreCappedAtTheDiagonal) {
  const GridDims n(3, 4, 12);
  const float cap = float(13.0);  // sqrt(9 + 16 + 144)
  for (const auto& v : signed_distance_transform(std::vector<std::uint8_t>(144, 0), n)) EXPECT_FLOAT_EQ(v, cap);
  for (const auto& v : signed_distance_transform(std::vector<std::uint8_t>(144, 1), n)) EXPECT_FLOAT_EQ(v, -cap);
}

TEST(Edt, RejectsWrongSizes) {
  EXPECT_THAT(error_message([] { signed_distance_transform(std::vector<std::uint8_t>(10, 0), GridDims(2, 2, 2)); }),
              HasSubstr("expected size 8, got 10"));
  EXPECT_THAT(error_message([] { signed_distance_transform({}, GridDims(0, 2, 2)); }), HasSubstr("dims must be >= 1"));
  std::vector<float> f(3);
  EXPECT_THAT(error_message([&] { squared_distance_transform(f, GridDims(2, 2, 2)); }), HasSubstr("f (dims.prod()"));
}

// ---- Primitives ---------------------------------------------------------------------------

TEST(Primitives, DistancesAtKnownPoints) {
  const Pose<double> X{Eigen::AngleAxisd(0.5 * EIGEN_PI, Vector3d::UnitZ()).toRotationMatrix(), {1.0, 2.0, 3.0}};
  const Box<double> box(X, {0.4, 0.2, 1.0});  // rotated 90 deg: the world x extent is 0.2
  Vector3d g;
  EXPECT_NEAR(box.distance(Vector3d(1.3, 2.0, 3.0), &g), 0.2, 1e-15);  // 0.1 half width along world x
  EXPECT_TRUE(g.isApprox(Vector3d::UnitX(), 1e-14));
  EXPECT_NEAR(box.distance(Vector3d(1.0, 2.0, 3.0), &g), -0.1, 1e-15);  // centre: nearest face 0.1 away
  EXPECT_NEAR(box.distance(Vector3d(1.2, 2.3, 3.0)), std::hypot(0.1, 0.1), 1e-15);  // edge region
  EXPECT_NEAR(box.distance(Vector3d(1.2, 2.3, 3.6)), std::sqrt(0.03), 1e-15);       // corner region

  const Sphere<double> sphere(Vector3d(0, 0, 1), 0.5);
  EXPECT_NEAR(sphere.distance(Vector3d(0, 2, 1), &g), 1.5, 1e-15);
  EXPECT_TRUE(g.isApprox(Vector3d::UnitY()));
  EXPECT_NEAR(sphere.distance(Vector3d(0, 0, 1), &g), -0.5, 1e-15);
  EXPECT_NEAR(g.norm(), 1.0, 1e-15);

  const Cylinder<double> cyl(Pose<double>{}, 0.3, 1.0);
  EXPECT_NEAR(cyl.distance(Vector3d(0.6, 0.8, 0.0)), 0.7, 1e-15);                       // radial
  EXPECT_NEAR(cyl.distance(Vector3d(0.0, 0.0, 0.9)), 0.4, 1e-15);                       // axial
  EXPECT_NEAR(cyl.distance(Vector3d(0.0, 0.7, 0.8)), std::hypot(0.4, 0.3), 1e-15);      // rim
  EXPECT_NEAR(cyl.distance(Vector3d(0.1, 0.0, 0.0), &g), -0.2, 1e-15);                  // inside, radial
  EXPECT_TRUE(g.isApprox(Vector3d::UnitX()));
  EXPECT_NEAR(cyl.distance(Vector3d(0.0, 0.0, -0.45), &g), -0.05, 1e-15);               // inside, axial
  EXPECT_TRUE(g.isApprox(-Vector3d::UnitZ()));

  const Capsule<double> cap(Pose<double>{}, 0.2, 1.0);
  EXPECT_NEAR(cap.distance(Vector3d(0.5, 0.0, 0.3)), 0.3, 1e-15);
  EXPECT_NEAR(cap.distance(Vector3d(0.0, 0.0, 1.0)), 0.3, 1e-15);  // beyond the cap
  EXPECT_NEAR(cap.distance(Vector3d(0.0, 0.0, 0.0), &g), -0.2, 1e-15);
  EXPECT_NEAR(g.norm(), 1.0, 1e-15);
}

TEST(Primitives, BoundsAreTheWorldAabb) {
  const Pose<double> X{Eigen::AngleAxisd(0.25 * EIGEN_PI, Vector3d::UnitZ()).toRotationMatrix(), {1, 0, 0}};
  const auto b = Box<double>(X, {1.0, 1.0, 2.0}).bounds();
  EXPECT_TRUE(b.min().isApprox(Vector3d(1 - std::sqrt(0.5), -std::sqrt(0.5), -1)));
  EXPECT_TRUE(b.max().isApprox(Vector3d(1 + std::sqrt(0.5), std::sqrt(0.5), 1)));
  const auto c = Capsule<double>(Pose<double>{}, 0.1, 1.0).bounds();
  EXPECT_TRUE(c.max().isApprox(Vector3d(0.1, 0.1, 0.6)));
}

TEST(Primitives, GradientsMatchFiniteDifferences) {
  Rng rng(5);
  const AlignedBox3<double> box(Vector3d::Constant(-1.0), Vector3d::Constant(1.0));
  for (int trial = 0; trial < 3; ++trial) {
    const Pose<double> X = test::random_pose(rng, 0.3);
    test::expect_gradients_match(Box<double>(X, {0.5, 0.3, 0.8}), rng, box, 200);
    test::expect_gradients_match(Sphere<double>(X, 0.4), rng, box, 200);
    test::expect_gradients_match(Cylinder<double>(X, 0.3, 0.6), rng, box, 200);
    test::expect_gradients_match(Capsule<double>(X, 0.2, 0.5), rng, box, 200);
  }
  test::expect_gradients_match(test::reference_scene(), rng, AlignedBox3<double>(Vector3d(-0.5, -0.4, 0), Vector3d(0.5, 0.4, 0.8)),
                         400);
}

TEST(Primitives, UnionIsTheMinimumAndEmptyUnionIsFree) {
  PrimitiveUnion<double> u;
  EXPECT_TRUE(u.bounds().isEmpty());
  Vector3d g(1, 1, 1);
  EXPECT_EQ(u.distance(Vector3d::Zero(), &g), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(g.isZero(0));
  u.add(Sphere<double>(Vector3d(-1, 0, 0), 0.5));
  u.add(Box<double>(Pose<double>{Matrix3<double>::Identity(), {1, 0, 0}}, {0.2, 0.2, 0.2}));
  EXPECT_NEAR(u.distance(Vector3d(0.5, 0, 0), &g), 0.4, 1e-15);  // the box is nearer
  EXPECT_TRUE(g.isApprox(Vector3d(-1, 0, 0)));
  EXPECT_NEAR(u.distance(Vector3d(-1, 0, 0)), -0.5, 1e-15);
  EXPECT_TRUE(u.bounds().min().isApprox(Vector3d(-1.5, -0.5, -0.5)));
  EXPECT_TRUE(u.bounds().max().isApprox(Vector3d(1.1, 0.5, 0.5)));
}

TEST(Primitives, RejectBadInput) {
  Pose<double> X;
  EXPECT_THAT(error_message([&] { Box<double>(X, {0.1, -0.2, 0.3}); }), HasSubstr("Box: every side length must be positive"));
  EXPECT_THAT(error_message([&] { Box<double>(X, {0.1, NAN, 0.3}); }), HasSubstr("Box: size: entry 1 is nan"));
  EXPECT_THAT(error_message([&] { Sphere<double>(X, 0.0); }), HasSubstr("Sphere: radius must be positive"));
  EXPECT_THAT(error_message([&] { Cylinder<double>(X, 0.1, -1.0); }), HasSubstr("Cylinder: length must be positive"));
  EXPECT_THAT(error_message([&] { Capsule<double>(X, 0.1, -1.0); }), HasSubstr("Capsule: length must be finite and >= 0"));
  Pose<double> scaled;
  scaled.R *= 1.01;
  EXPECT_THAT(error_message([&] { Sphere<double>(scaled, 0.1); }), HasSubstr("Sphere: pose X_W_S.R is not a rotation"));
  Pose<double> nan_pose;
  nan_pose.p.y() = NAN;
  EXPECT_THAT(error_message([&] { Capsule<double>(nan_pose, 0.1, 1.0); }), HasSubstr("Capsule: pose X_W_S.p: entry 1 is nan"));
  const Sphere<double> s(Vector3d::Zero(), 0.1);
  EXPECT_THAT(error_message([&] { (void)s.distance(Vector3d(0, NAN, 0)); }), HasSubstr("Sphere::distance: query point p_W: entry 1 is nan"));
  Matrix3X<double> P(3, 4);
  P.setZero();
  Eigen::VectorXd d(3);
  EXPECT_THAT(error_message([&] { s.distances(P, d); }), HasSubstr("Sphere::distances: output d (one entry per column of P_W): expected size 4, got 3"));
  d.resize(4);
  Matrix3X<double> G(3, 2);
  EXPECT_THAT(error_message([&] { s.distances(P, d, G); }), HasSubstr("gradients G_W (columns): expected size 4, got 2"));
  P(2, 3) = INFINITY;
  EXPECT_THAT(error_message([&] { s.distances(P, d); }), HasSubstr("query points P_W: entry (2, 3) is inf"));
}

}  // namespace
}  // namespace motiongen::collision
