// voxel_grid.hpp and voxel_sdf.hpp, and the conformance suite run over every SignedDistanceField
// type: conservative rasterization (thin obstacles, point sets), the one-sided error bounds at
// 1 cm, trilinear gradients, posed grids, outside-grid counting, bad input, no allocation.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "error_message.hpp"
#include "sdf_test_util.hpp"

#include "motiongen/collision/collision.hpp"

namespace motiongen::collision {
namespace {

using ::testing::HasSubstr;
using Eigen::Vector3d;
using test::random_point;
using motiongen::test::error_message;

// Documented one-sided bounds at h = 1 cm (README "Accuracy"): grid minus true distance.
constexpr double kH = 0.01;
constexpr double kOverEstimateBound = 0.45 * kH;   // dangerous side, below the 1 cm padding
constexpr double kUnderEstimateBound = 2.0 * kH;   // safe side, conservative marking

// The reference scene's region, and a grid posed by a rotation about z that covers it.
const AlignedBox3<double> kSceneRegion(Vector3d(-0.5, -0.4, 0.0), Vector3d(0.5, 0.4, 0.8));

GridSpec<double> posed_spec(const Pose<double>& X_W_G, const AlignedBox3<double>& region_W, double h, double pad) {
  const Pose<double> X_G_W = X_W_G.inverse();
  const AlignedBox3<double> region_G =
      detail::transformed_box<double>(X_G_W, region_W.center(), region_W.sizes() / 2);
  return {X_W_G, region_G.min() - Vector3d::Constant(pad), region_G.max() + Vector3d::Constant(pad), h};
}

const Pose<double> kGridPose{Eigen::AngleAxisd(0.3, Vector3d(0.1, 0.2, 1.0).normalized()).toRotationMatrix(),
                             {0.01, -0.02, 0.03}};

VoxelSdf<double> scene_field() {
  OccupancyGrid<double> grid(posed_spec(kGridPose, kSceneRegion, kH, 0.03));
  const auto stats = grid.add(test::reference_scene());
  EXPECT_FALSE(stats.touches_border);
  return VoxelSdf<double>(grid);
}

// ---- Conformance suite over every SignedDistanceField type -----------------------------------

// Per type: the field, the analytic truth, where to sample, the error tolerance and whether its
// gradient norm is 1 everywhere (analytic) or only approximately away from the medial axis.
template <class F> struct Case;
template <> struct Case<Box<double>> {
  static Box<double> make() { return {Pose<double>{test::random_rotation(*rng()), {0.1, 0.0, 0.2}}, {0.3, 0.1, 0.2}}; }
  static Rng* rng() { static Rng r(1); return &r; }
};
template <> struct Case<Sphere<double>> {
  static Sphere<double> make() { return {Vector3d(0.1, -0.1, 0.3), 0.15}; }
};
template <> struct Case<Cylinder<double>> {
  static Cylinder<double> make() {
    return {Pose<double>{Eigen::AngleAxisd(0.6, Vector3d::UnitX()).toRotationMatrix(), {0, 0.1, 0}}, 0.1, 0.4};
  }
};
template <> struct Case<Capsule<double>> {
  static Capsule<double> make() {
    return {Pose<double>{Eigen::AngleAxisd(-0.8, Vector3d::UnitY()).toRotationMatrix(), {0, 0, 0.1}}, 0.08, 0.3};
  }
};
template <> struct Case<PrimitiveUnion<double>> {
  static PrimitiveUnion<double> make() { return test::reference_scene(); }
};
template <> struct Case<VoxelSdf<double>> {
  static VoxelSdf<double> make() { return scene_field(); }
};

template <class F>
class SdfConformance : public ::testing::Test {
 protected:
  static constexpr bool kGrid = std::is_same_v<F, VoxelSdf<double>>;
  SdfConformance() : field_(Case<F>::make()) {}

  // The exact field the type approximates (itself for analytic types).
  double truth(const Vector3d& p) const {
    if constexpr (kGrid) return scene_.distance(p);
    else return field_.distance(p);
  }
  AlignedBox3<double> sample_box() const {
    if constexpr (kGrid) return kSceneRegion;  // inside the grid, which is padded by 3 cm
    else {
      AlignedBox3<double> b = field_.bounds();
      return AlignedBox3<double>(b.min() - Vector3d::Constant(0.2), b.max() + Vector3d::Constant(0.2));
    }
  }
  double tolerance() const { return kGrid ? kUnderEstimateBound : 1e-12; }

  F field_;
  PrimitiveUnion<double> scene_ = test::reference_scene();
  Rng rng_{42};
};

using FieldTypes = ::testing::Types<Box<double>, Sphere<double>, Cylinder<double>, Capsule<double>,
                                    PrimitiveUnion<double>, VoxelSdf<double>>;
TYPED_TEST_SUITE(SdfConformance, FieldTypes);

TYPED_TEST(SdfConformance, SignInsideAndOutside) {
  int inside = 0, outside = 0;
  const double tol = this->tolerance();
  for (int s = 0; s < 20000; ++s) {
    const Vector3d p = random_point(this->rng_, this->sample_box());
    const double d = this->field_.distance(p), d_true = this->truth(p);
    if (d_true < -tol) {
      EXPECT_LT(d, 0.0) << "inside point " << p.transpose() << ", true " << d_true;
      ++inside;
    } else if (d_true > tol) {
      EXPECT_GT(d, 0.0) << "outside point " << p.transpose() << ", true " << d_true;
      ++outside;
    }
  }
  EXPECT_GT(inside, 20);
  EXPECT_GT(outside, 1000);
}

TYPED_TEST(SdfConformance, GradientNormIsOneAwayFromTheMedialAxis) {
  // Analytic types: |grad| = 1 everywhere. Grids: outside points at least 3 voxels from the
  // surface and 2 cm from where two primitives are equally near (the outer medial surfaces of
  // the union); the interpolated gradient of the exact EDT of a voxel staircase is not exactly
  // unit, so the grid gets a tolerance on the worst point and a tight one on the mean.
  const auto& parts = this->scene_.parts();
  int checked = 0;
  double worst = 0, mean = 0;
  for (int s = 0; s < 5000; ++s) {
    const Vector3d p = random_point(this->rng_, this->sample_box());
    Vector3d g;
    (void)this->field_.distance(p, &g);
    if constexpr (TestFixture::kGrid) {
      std::vector<double> ds;
      for (const auto& part : parts) ds.push_back(std::visit([&](const auto& x) { return x.distance(p); }, part));
      std::sort(ds.begin(), ds.end());
      if (ds[0] < 3 * kH || ds[1] - ds[0] < 0.02) continue;
    }
    worst = std::max(worst, std::abs(g.norm() - 1.0));
    mean += std::abs(g.norm() - 1.0);
    ++checked;
  }
  mean /= checked;
  if (TestFixture::kGrid) std::cout << "  grid | |grad| - 1 |: max " << worst << ", mean " << mean << " (" << checked << " points)\n";
  EXPECT_LT(worst, TestFixture::kGrid ? 0.25 : 1e-12);
  EXPECT_LT(mean, TestFixture::kGrid ? 0.03 : 1e-12);
  EXPECT_GT(checked, 500);
}

TYPED_TEST(SdfConformance, BoundsContainTheZeroLevelSet) {
  // Walk points onto the surface (p <- p - d grad d) and check that bounds() holds them; for the
  // analytic types every point outside bounds() is also outside the obstacle.
  const AlignedBox3<double> b = this->field_.bounds();
  const AlignedBox3<double> slack(b.min() - Vector3d::Constant(1e-9), b.max() + Vector3d::Constant(1e-9));
  int on_surface = 0;
  for (int s = 0; s < 2000; ++s) {
    Vector3d p = random_point(this->rng_, this->sample_box());
    if (!b.contains(p) && !TestFixture::kGrid) {
      EXPECT_GT(this->field_.distance(p), 0.0);
    }
    Vector3d g;
    double d = 1;
    for (int it = 0; it < 20 && std::abs(d) > 1e-6; ++it) {
      d = this->field_.distance(p, &g);
      if (g.isZero()) break;
      p -= d * g / g.squaredNorm();
    }
    if (std::abs(this->field_.distance(p)) > 1e-6) continue;
    EXPECT_TRUE(slack.contains(p)) << "zero level at " << p.transpose();
    ++on_surface;
  }
  EXPECT_GT(on_surface, 1000);
}

TYPED_TEST(SdfConformance, BatchedQueriesMatchSingleQueriesWithoutAllocating) {
  Matrix3X<double> P(3, 112), G(3, 112);
  for (Index i = 0; i < P.cols(); ++i) P.col(i) = random_point(this->rng_, this->sample_box());
  Eigen::VectorXd d(112), d2(112);
  SdfQueryStats s1, s2;
  {
    motiongen::test::AllocationCounter guard;
    s1 = this->field_.distances(P, d);
    s2 = this->field_.distances(P, d2, G);
    Vector3d g;
    volatile double sink = this->field_.distance(P.col(0)) + this->field_.distance(P.col(1), &g);
    (void)sink;
    EXPECT_EQ(guard.count(), 0u);
  }
  EXPECT_EQ(s1.outside_count, 0);
  EXPECT_EQ(s2.outside_count, 0);
  for (Index i = 0; i < P.cols(); ++i) {
    Vector3d g;
    const double di = this->field_.distance(P.col(i), &g);
    // Not bitwise: with FMA (-march=native) GCC may contract the batched and the single call
    // differently.
    EXPECT_NEAR(d(i), di, 1e-14);
    EXPECT_NEAR(d2(i), di, 1e-14);
    EXPECT_LT((G.col(i) - g).norm(), 1e-13);
  }
  // Blocks of a bigger matrix bind without a copy.
  Eigen::VectorXd d_block(10);
  EXPECT_NO_THROW(this->field_.distances(P.middleCols(5, 10), d_block));
  EXPECT_EQ(d_block(0), d(5));
}

// ---- Error bounds at 1 cm ----------------------------------------------------------------------

struct ErrorStats {
  double max_over = -1, max_under = -1, mean_abs = 0;
  long n = 0;
};

// Grid minus true distance at random points with |true distance| < 10 cm.
template <class F>
ErrorStats measure(const VoxelSdf<double>& field, const F& truth, Rng& rng, const AlignedBox3<double>& box, int samples) {
  ErrorStats e;
  for (int s = 0; s < samples; ++s) {
    const Vector3d p = random_point(rng, box);
    const double d_true = truth.distance(p);
    if (std::abs(d_true) > 0.1) continue;
    const double err = field.distance(p) - d_true;
    e.max_over = std::max(e.max_over, err);
    e.max_under = std::max(e.max_under, -err);
    e.mean_abs += std::abs(err);
    ++e.n;
  }
  e.mean_abs /= double(std::max<long>(e.n, 1));
  return e;
}

TEST(VoxelSdf, OneSidedErrorBoundsAtOneCentimetre) {
  Rng rng(7);
  ErrorStats all;
  auto record = [&](const char* what, const ErrorStats& e) {
    std::cout << "  " << what << ": max over-estimate " << e.max_over * 1e3 << " mm, max under-estimate "
              << e.max_under * 1e3 << " mm, mean |err| " << e.mean_abs * 1e3 << " mm (" << e.n << " points)\n";
    all.max_over = std::max(all.max_over, e.max_over);
    all.max_under = std::max(all.max_under, e.max_under);
    EXPECT_GT(e.n, 5000);
  };
  // The scene in a posed grid.
  {
    const VoxelSdf<double> field = scene_field();
    record("scene (posed grid)", measure(field, test::reference_scene(), rng, kSceneRegion, 400000));
  }
  // Each primitive type at random poses and sub-voxel offsets.
  const AlignedBox3<double> region(Vector3d::Constant(-0.25), Vector3d::Constant(0.25));
  for (int trial = 0; trial < 4; ++trial) {
    const Pose<double> X = test::random_pose(rng, 0.02);
    const Pose<double> X_W_G{test::random_rotation(rng), Vector3d(rng.uniform(0, kH), rng.uniform(0, kH), 0)};
    PrimitiveUnion<double> shapes[] = {
        PrimitiveUnion<double>({Box<double>(X, {0.2, 0.1, 0.003})}),  // a 3 mm plate
        PrimitiveUnion<double>({Box<double>(X, {0.2, 0.15, 0.1})}),
        PrimitiveUnion<double>({Sphere<double>(X, 0.08)}),
        PrimitiveUnion<double>({Cylinder<double>(X, 0.05, 0.2)}),
        PrimitiveUnion<double>({Capsule<double>(X, 0.004, 0.15)}),  // a cable thinner than a voxel
    };
    const char* names[] = {"3 mm plate", "box", "sphere", "cylinder", "4 mm capsule"};
    for (int k = 0; k < 5; ++k) {
      OccupancyGrid<double> grid(posed_spec(X_W_G, region, kH, 0.02));
      ASSERT_FALSE(grid.add(shapes[k]).touches_border);
      const VoxelSdf<double> field(grid);
      record(names[k], measure(field, shapes[k], rng, region, 100000));
    }
  }
  std::cout << "  overall: max over-estimate " << all.max_over * 1e3 << " mm (bound " << kOverEstimateBound * 1e3
            << "), max under-estimate " << all.max_under * 1e3 << " mm (bound " << kUnderEstimateBound * 1e3 << ")\n";
  EXPECT_LT(all.max_over, kOverEstimateBound);
  EXPECT_LT(all.max_under, kUnderEstimateBound);
}

// ---- Rasterization -----------------------------------------------------------------------------

TEST(OccupancyGrid, MarksEveryVoxelAnObstacleTouches) {
  // Points sampled inside thin, rotated obstacles: the voxel that holds each must be marked.
  Rng rng(9);
  const GridSpec<double> spec{kGridPose, Vector3d(-0.2, -0.2, -0.2), Vector3d(0.2, 0.2, 0.2), kH};
  for (int trial = 0; trial < 5; ++trial) {
    OccupancyGrid<double> grid(spec);
    const Box<double> plate(test::random_pose(rng, 0.01), {0.2, 0.15, 0.001});  // 1 mm sheet
    const Capsule<double> wire(test::random_pose(rng, 0.01), 0.001, 0.2);      // 2 mm wire
    EXPECT_GT(grid.add(plate).marked, 0);
    EXPECT_GT(grid.add(wire).marked, 0);
    const Pose<double> X_G_W = kGridPose.inverse();
    for (int s = 0; s < 20000; ++s) {
      const Vector3d p = random_point(rng, plate.bounds());
      if (plate.distance(p) > 0 && wire.distance(p) > 0) continue;
      const Vector3d u = (X_G_W * p - spec.min_G) / kH;
      ASSERT_TRUE(grid.occupied(Index(std::floor(u.x())), Index(std::floor(u.y())), Index(std::floor(u.z()))))
          << "obstacle point " << p.transpose() << " in an unmarked voxel";
    }
    // And the field still sees the sheet: negative on it.
    const VoxelSdf<double> field(grid);
    EXPECT_LT(field.distance(plate.pose().p), 0.0);
  }
}

TEST(OccupancyGrid, PointSetsMarkTheirVoxelsAndCountOutsiders) {
  OccupancyGrid<double> grid(GridSpec<double>{Pose<double>{}, Vector3d::Zero(), Vector3d(0.1, 0.1, 0.1), kH});
  EXPECT_TRUE((grid.geometry().dims() == GridDims(10, 10, 10)).all());
  Matrix3X<double> P(3, 4);
  P << 0.055, 0.055, 0.2, 0.0, 0.055, 0.055, 0.05, 0.0, 0.055, 0.056, 0.05, 0.1;
  const RasterStats s = grid.add_points(P);
  EXPECT_EQ(s.marked, 2);  // two points share voxel (5, 5, 5); (0, 0, 10 h) lands in (0, 0, 9)
  EXPECT_EQ(s.outside_points, 1);
  EXPECT_TRUE(s.touches_border);
  EXPECT_TRUE(grid.occupied(5, 5, 5));
  EXPECT_TRUE(grid.occupied(0, 0, 9));
  EXPECT_EQ(grid.occupied_count(), 2);
  const VoxelSdf<double> field(grid);
  EXPECT_NEAR(field.value(5, 5, 5), -kH / 2, 1e-9);
  EXPECT_NEAR(field.value(6, 5, 5), kH / 2, 1e-9);
  EXPECT_NEAR(field.value(5, 5, 8), 2.5 * kH, 1e-8);  // float storage
}

TEST(OccupancyGrid, ReportsObstaclesThatReachTheBorder) {
  OccupancyGrid<double> grid(GridSpec<double>{Pose<double>{}, Vector3d::Zero(), Vector3d(0.2, 0.2, 0.2), kH});
  EXPECT_FALSE(grid.add(Sphere<double>(Vector3d(0.1, 0.1, 0.1), 0.05)).touches_border);
  EXPECT_TRUE(grid.add(Sphere<double>(Vector3d(0.1, 0.1, 0.19), 0.05)).touches_border);
  EXPECT_EQ(grid.add(Sphere<double>(Vector3d(1.0, 1.0, 1.0), 0.05)).marked, 0);  // entirely outside
}

// ---- Queries -----------------------------------------------------------------------------------

TEST(VoxelSdf, GradientsMatchFiniteDifferences) {
  Rng rng(13);
  test::expect_gradients_match(scene_field(), rng, kSceneRegion, 2000);
}

TEST(VoxelSdf, PosedGridEqualsTheSameGridMovedWithTheScene) {
  // Moving scene and grid together by T leaves the field unchanged at moved points.
  Rng rng(17);
  const Pose<double> T = test::random_pose(rng, 1.0);
  PrimitiveUnion<double> moved;
  const PrimitiveUnion<double> scene = test::reference_scene();
  for (const auto& part : scene.parts())
    std::visit([&](const auto& x) {
      using P = std::decay_t<decltype(x)>;
      if constexpr (std::is_same_v<P, Box<double>>) moved.add(Box<double>(T * x.pose(), x.size()));
      else if constexpr (std::is_same_v<P, Sphere<double>>) moved.add(Sphere<double>(T * x.pose(), x.radius()));
      else moved.add(P(T * x.pose(), x.radius(), x.length()));
    }, part);
  GridSpec<double> spec = posed_spec(kGridPose, kSceneRegion, kH, 0.03);
  const VoxelSdf<double> a = scene_field();
  spec.X_W_G = T * spec.X_W_G;
  OccupancyGrid<double> grid(spec);
  grid.add(moved);
  const VoxelSdf<double> b(grid);
  // Voxel-for-voxel equal up to rounding at the conservative-marking threshold.
  long differ = 0;
  for (std::size_t i = 0; i < a.values().size(); ++i) differ += std::abs(a.values()[i] - b.values()[i]) > 1e-6f;
  EXPECT_LT(differ, long(a.values().size() / 10000));
  for (int s = 0; s < 1000; ++s) {
    const Vector3d p = random_point(rng, kSceneRegion);
    Vector3d ga, gb;
    const double da = a.distance(p, &ga), db = b.distance(T * p, &gb);
    if (std::abs(da - db) > 1e-6) continue;  // near a voxel that flipped
    EXPECT_NEAR(da, db, 1e-6);
    EXPECT_TRUE((T.R * ga).isApprox(gb, 1e-5) || ga.norm() < 1e-9);
  }
}

TEST(VoxelSdf, PointsOutsideTheGridAreCountedAndReadAsCollision) {
  const VoxelSdf<double> field = scene_field();
  Matrix3X<double> P(3, 5), G(3, 5);
  const AlignedBox3<double> b = field.bounds();
  P.col(0) = kSceneRegion.center();                             // inside
  P.col(1) = b.max() + Vector3d::Constant(0.1);                 // outside the world AABB
  P.col(2) = kGridPose * Vector3d(field.geometry().max_G() + Vector3d(1e-3, -0.05, -0.05));  // just past a face
  P.col(3) = kGridPose * (field.geometry().min_G() + Vector3d::Constant(1e-3));               // in the rim
  P.col(4) = kGridPose * Vector3d(field.geometry().min_G() - Vector3d(0.0, 1e-3, -0.05));     // just outside
  Eigen::VectorXd d(5);
  G.setOnes();
  const SdfQueryStats s = field.distances(P, d, G);
  EXPECT_EQ(s.outside_count, 3);
  EXPECT_EQ(field.distances(P, d).outside_count, 3);
  for (int i : {1, 2, 4}) {
    EXPECT_EQ(d(i), kOutsideDistance<double>);
    EXPECT_TRUE(G.col(i).isZero(0));
    EXPECT_FALSE(field.contains(P.col(i)));
  }
  EXPECT_TRUE(field.contains(P.col(3)));
  EXPECT_GT(d(3), 0.0);
  EXPECT_GT(d(0), kOutsideDistance<double>);
}

// The batched block bounds run a vectorized kernel in chunks (an axis-aligned one for Matrix3X
// centres, a general one for posed grids and strided blocks) with a padded tail: every layout and
// count must give the one-at-a-time bound, under both outside policies.
TEST(VoxelSdf, BatchedLowerBoundsEqualOneAtATimeForEveryLayoutCountAndPolicy) {
  OccupancyGrid<double> aligned_grid(posed_spec(Pose<double>{}, kSceneRegion, kH, 0.03));
  aligned_grid.add(test::reference_scene());
  const VoxelSdf<double> aligned(aligned_grid), posed = scene_field();
  Rng rng(23);
  const AlignedBox3<double> wide(kSceneRegion.min() - Vector3d::Constant(0.2), kSceneRegion.max() + Vector3d::Constant(0.2));
  for (const VoxelSdf<double>* base : {&aligned, &posed}) {
    for (OutsidePolicy policy : {OutsidePolicy::kCollision, OutsidePolicy::kLowerBound}) {
      VoxelSdf<double> f = *base;  // a copy: same samples, its own policy
      f.set_outside_policy(policy);
      ASSERT_EQ(f.values().size(), base->values().size());
      ASSERT_TRUE(std::equal(f.values().begin(), f.values().end(), base->values().begin()));
      for (Index n : {0, 1, 15, 16, 17, 33, 200}) {
        Eigen::MatrixXd M(6, n);  // rows 0-2 as a strided block (outer stride 6)
        for (Index i = 0; i < n; ++i) M.col(i) << random_point(rng, wide), 9.0, 9.0, 9.0;
        const Matrix3X<double> P = M.topRows(3);
        Eigen::VectorXd lb(n), lb_strided(n);
        f.lower_bounds(P, lb);
        f.lower_bounds(M.topRows(3), lb_strided);
        Index outside = 0;
        for (Index i = 0; i < n; ++i) {
          const double one = f.lower_bound(P.col(i));
          ASSERT_NEAR(lb(i), one, 1e-9) << "n " << n << " point " << i;
          ASSERT_NEAR(lb_strided(i), one, 1e-9) << "n " << n << " point " << i;
          ASSERT_LE(lb(i), f.distance(P.col(i)) + 1e-12);
          outside += !f.contains(P.col(i));
        }
        if (n == 200) {
          EXPECT_GT(outside, 10);  // the outside branch is exercised
        }
      }
    }
  }
  // Outside under kLowerBound: the largest per-axis excess, no larger than the Euclidean bound.
  VoxelSdf<double> f = aligned;
  f.set_outside_policy(OutsidePolicy::kLowerBound);
  const Vector3d corner = f.bounds().max() + Vector3d(0.3, 0.4, 0.0);
  EXPECT_NEAR(f.lower_bound(corner) - f.lower_bound(f.bounds().max() + Vector3d(0.0, 0.4, 0.0)), 0.0, 1e-9);
  EXPECT_LT(f.lower_bound(corner), f.distance(corner));
}

TEST(VoxelSdf, RejectsBadInput) {
  GridSpec<double> spec{Pose<double>{}, Vector3d::Zero(), Vector3d::Ones(), 0.0};
  EXPECT_THAT(error_message([&] { GridGeometry<double> g(spec); }), HasSubstr("GridSpec: resolution must be positive"));
  spec.resolution = 0.1;
  spec.max_G.y() = -1;
  EXPECT_THAT(error_message([&] { GridGeometry<double> g(spec); }),
              HasSubstr("max_G must exceed min_G on every axis; axis 1 has min 0, max -1"));
  spec.max_G.y() = 1;
  spec.min_G.z() = NAN;
  EXPECT_THAT(error_message([&] { GridGeometry<double> g(spec); }), HasSubstr("GridSpec: min_G: entry 2 is nan"));
  spec.min_G.z() = 0;
  spec.X_W_G.R(0, 1) = 0.5;
  EXPECT_THAT(error_message([&] { GridGeometry<double> g(spec); }), HasSubstr("GridSpec: X_W_G.R is not a rotation"));
  spec.X_W_G.R.setIdentity();
  spec.resolution = 1e-4;
  EXPECT_THAT(error_message([&] { GridGeometry<double> g(spec); }), HasSubstr("GridSpec: too many voxels"));
  spec.resolution = 0.1;
  OccupancyGrid<double> grid(spec);
  EXPECT_THAT(error_message([&] { grid.set_occupied(10, 0, 0); }), HasSubstr("voxel (10, 0, 0) outside dims (10, 10, 10)"));
  Matrix3X<double> P = Matrix3X<double>::Zero(3, 2);
  P(0, 1) = NAN;
  EXPECT_THAT(error_message([&] { grid.add_points(P); }), HasSubstr("add_points: points P_W: entry (0, 1) is nan"));
  const VoxelSdf<double> field(grid);
  Eigen::VectorXd d(1);
  EXPECT_THAT(error_message([&] { field.distances(P, d); }), HasSubstr("VoxelSdf::distances: output d"));
  EXPECT_THAT(error_message([&] { (void)field.distance(Vector3d(NAN, 0, 0)); }),
              HasSubstr("VoxelSdf::distance: query point p_W: entry 0 is nan"));
  EXPECT_THAT(error_message([&] { (void)field.value(0, -1, 0); }), HasSubstr("VoxelSdf::value: voxel (0, -1, 0)"));
}

}  // namespace
}  // namespace motiongen::collision
