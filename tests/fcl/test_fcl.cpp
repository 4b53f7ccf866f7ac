// collision/fcl.hpp (fcl_scene, ccd_hull, trajectory_validation): the FCL bridge against closed forms and the analytic primitives, each FCL
// trap it works around (with the raw FCL behaviour shown where it can be), trajectory
// validation across a thin wall, libccd on posed hulls, and bad input. Scenes are built in code.
#include <cmath>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_message.hpp"

#include "motiongen/collision/fcl.hpp"
#include "motiongen/collision/mesh_fill.hpp"
#include "motiongen/collision/primitives.hpp"
#include "motiongen/collision/voxel_sdf.hpp"
#include "motiongen/core/rng.hpp"

namespace motiongen::collision {
namespace {

using Eigen::Matrix3Xd;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using test::error_message;
using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Scene building --------------------------------------------------------------------------

Pose<double> at(double x, double y, double z,
                const Matrix3<double>& R = Matrix3<double>::Identity()) {
  return Pose<double>{R, Vector3d(x, y, z)};
}

SceneObject<double> primitive(const std::string& name, SceneShape shape, const Vector3d& size,
                              const Pose<double>& X) {
  SceneObject<double> o;
  o.name = name;
  o.shape = shape;
  o.size = size;
  o.X_W_O = X;
  return o;
}

SceneObject<double> box(const std::string& name, const Vector3d& size, const Pose<double>& X) {
  return primitive(name, SceneShape::kBox, size, X);
}

// An axis-aligned cube of half side h as 12 triangles, counter-clockwise seen from outside. Its
// top and bottom faces are split along the diagonal x = -y: a ray from (t, -t, z) runs along edges.
kinematics::TriangleMesh<double> cube_mesh(double h) {
  kinematics::TriangleMesh<double> m;
  m.vertices.resize(3, 8);
  for (int i = 0; i < 8; ++i)
    m.vertices.col(i) = Vector3d(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
  m.faces.resize(3, 12);
  m.faces << 0, 1, 4, 5, 0, 1, 2, 3, 0, 2, 1, 3,  //
      2, 2, 5, 7, 1, 5, 6, 6, 4, 4, 3, 7,         //
      1, 3, 6, 6, 4, 4, 3, 7, 2, 6, 5, 5;
  return m;
}

// The octahedron |x| + |y| + |z| <= r: rays along z through its apex meet four faces at a vertex.
kinematics::TriangleMesh<double> octahedron_mesh(double r) {
  kinematics::TriangleMesh<double> m;
  m.vertices.resize(3, 6);
  m.vertices << r, -r, 0, 0, 0, 0,  //
      0, 0, r, -r, 0, 0,            //
      0, 0, 0, 0, r, -r;
  m.faces.resize(3, 8);
  int f = 0;
  for (int sx : {0, 1})
    for (int sy : {2, 3})
      for (int sz : {4, 5}) {
        const bool flip = ((sx + sy + sz) % 2) != 0;  // keep every face outward
        m.faces.col(f++) = flip ? Eigen::Vector3i(sx, sz, sy) : Eigen::Vector3i(sx, sy, sz);
      }
  return m;
}

SceneObject<double> mesh(const std::string& name, const kinematics::TriangleMesh<double>& m,
                         const Pose<double>& X, bool surface = false) {
  SceneObject<double> o;
  o.name = name;
  o.shape = SceneShape::kMesh;
  o.mesh = m;
  o.X_W_O = X;
  o.surface = surface;
  return o;
}

Scene<double> scene_of(std::vector<SceneObject<double>> objects) {
  Scene<double> s;
  s.name = "test";
  s.objects = std::move(objects);
  return s;
}

Matrix3<double> random_rotation(Rng& rng) {
  Eigen::Vector4d q;
  rng.fill_normal(q);
  q.normalize();
  return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
}

// The analytic twin of a scene primitive (primitives.hpp), the truth for FCL's verdicts.
using Analytic = std::variant<Box<double>, Sphere<double>, Cylinder<double>, Capsule<double>>;
Analytic analytic(const SceneObject<double>& o) {
  switch (o.shape) {
    case SceneShape::kBox:
      return Box<double>(o.X_W_O, o.size);
    case SceneShape::kSphere:
      return Sphere<double>(o.X_W_O, o.size.x());
    case SceneShape::kCylinder:
      return Cylinder<double>(o.X_W_O, o.size.x(), o.size.y());
    default:
      return Capsule<double>(o.X_W_O, o.size.x(), o.size.y());
  }
}
double analytic_distance(const Analytic& a, const Vector3d& p) {
  return std::visit([&](const auto& s) { return s.distance(p); }, a);
}

// One sphere against a scene.
FclCheckResult check_sphere(const FclScene& scene, const Vector3d& c, double r,
                            const FclCheckOptions& options = {}) {
  FclSphereSet set(scene, VectorXd::Constant(1, r));
  FclCheckResult result;
  set.check(c, result, options);
  return result;
}

// ---- Known answers ---------------------------------------------------------------------------

TEST(FclScene, SphereBoxSeparatedAndPenetrating) {
  // collision-notes.md sec. 3.4: r = 0.1 against a 0.4 box at the origin.
  const FclScene scene(scene_of({box("crate", {0.4, 0.4, 0.4}, at(0, 0, 0))}));
  const FclCheckOptions all{.distance = true, .depth = true};
  const FclCheckResult far = check_sphere(scene, {0.5, 0, 0}, 0.1, all);
  EXPECT_FALSE(far.in_collision);
  EXPECT_EQ(far.colliding_spheres, 0);
  EXPECT_NEAR(far.min_distance, 0.2, 1e-12);
  EXPECT_EQ(far.nearest_object, "crate");
  EXPECT_EQ(far.nearest_sphere, 0);

  const FclCheckResult hit = check_sphere(scene, {0.25, 0, 0}, 0.1, all);
  EXPECT_TRUE(hit.in_collision);
  EXPECT_EQ(hit.colliding_spheres, 1);
  EXPECT_EQ(hit.sphere, 0);
  EXPECT_EQ(hit.object_index, 0);
  EXPECT_EQ(hit.object, "crate");
  EXPECT_EQ(hit.min_distance, 0.0);  // not FCL's -1 sentinel (trap 8)
  EXPECT_NEAR(hit.max_depth, 0.05, 1e-12);
  EXPECT_FALSE(hit.depth_unavailable);
  EXPECT_EQ(hit.solver_failures, 0);
}

TEST(FclScene, VerdictDistanceAndDepthMatchAnalyticPrimitives) {
  // Random posed primitives and random spheres: FCL's verdict equals the analytic one outside a
  // 1e-7 m band, and distances and depths agree with the closed forms.
  Rng rng(5);
  const SceneShape shapes[] = {SceneShape::kBox, SceneShape::kSphere, SceneShape::kCylinder,
                               SceneShape::kCapsule};
  int hits = 0, misses = 0;
  for (SceneShape shape : shapes)
    for (int pose = 0; pose < 3; ++pose) {
      const Vector3d size(rng.uniform(0.05, 0.3), rng.uniform(0.05, 0.4), rng.uniform(0.05, 0.3));
      const auto o = primitive(to_string(shape), shape, size,
                               at(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2),
                                  rng.uniform(-0.2, 0.2), random_rotation(rng)));
      const FclScene scene(scene_of({o}));
      const Analytic truth = analytic(o);
      FclSphereSet set(scene, VectorXd::Constant(1, 0.05));
      for (int trial = 0; trial < 400; ++trial) {
        Vector3d c;
        for (int a = 0; a < 3; ++a) c(a) = o.X_W_O.p(a) + rng.uniform(-0.35, 0.35);
        const double d = analytic_distance(truth, c) - 0.05;
        if (std::abs(d) < 1e-7) continue;
        FclCheckResult r;
        set.check(c, r, {.distance = true, .depth = true});
        ASSERT_EQ(r.in_collision, d < 0)
            << to_string(shape) << " at " << c.transpose() << ", d = " << d;
        if (d < 0) {
          ++hits;
          EXPECT_NEAR(r.max_depth, -d, 1e-6) << to_string(shape) << " at " << c.transpose();
        } else {
          ++misses;
          EXPECT_NEAR(r.min_distance, d, 1e-6) << to_string(shape) << " at " << c.transpose();
        }
      }
    }
  EXPECT_GT(hits, 600);
  EXPECT_GT(misses, 1500);
}

TEST(FclSphereSet, CountsEverySphereAndReportsTheLowestIndexPair) {
  // 112 random spheres against five posed primitives: the colliding count, the first pair (lowest
  // sphere, then its lowest object) and the minimum distance of a free set, against closed forms.
  Rng rng(8);
  std::vector<SceneObject<double>> objects = {
      box("table", {0.8, 0.6, 0.04}, at(0, 0, 0.05)),
      box("plate", {0.3, 0.2, 0.004}, at(0.2, -0.15, 0.5, random_rotation(rng))),
      primitive("ball", SceneShape::kSphere, {0.07, 0, 0}, at(0.25, 0.2, 0.25)),
      primitive("post", SceneShape::kCylinder, {0.04, 0.2, 0},
                at(-0.2, -0.2, 0.55, random_rotation(rng))),
      primitive("rail", SceneShape::kCapsule, {0.03, 0.15, 0},
                at(0.1, 0.2, 0.62, random_rotation(rng)))};
  const FclScene scene(scene_of(objects));
  std::vector<Analytic> truth;
  for (const auto& o : objects) truth.push_back(analytic(o));
  const int n = 112;
  VectorXd radii(n);
  for (int i = 0; i < n; ++i) radii(i) = rng.uniform(0.01, 0.06);
  FclSphereSet set(scene, radii);
  int configurations_with_hits = 0;
  for (int config = 0; config < 40; ++config) {
    Matrix3Xd P(3, n);
    for (int i = 0; i < n; ++i)
      P.col(i) = Vector3d(rng.uniform(-0.5, 0.5), rng.uniform(-0.4, 0.4), rng.uniform(0, 0.8));
    int count = 0, first_sphere = -1, first_object = -1;
    double min_gap = kInf;
    bool ambiguous = false;
    for (int i = 0; i < n; ++i) {
      bool colliding = false;
      for (std::size_t k = 0; k < truth.size(); ++k) {
        const double gap = analytic_distance(truth[k], P.col(i)) - radii(i);
        ambiguous |= std::abs(gap) < 1e-7;
        min_gap = std::min(min_gap, gap);
        if (gap < 0 && !colliding) {
          colliding = true;
          if (first_sphere < 0) first_sphere = i, first_object = static_cast<int>(k);
        }
      }
      count += colliding ? 1 : 0;
    }
    if (ambiguous) continue;
    FclCheckResult r;
    set.check(P, r, {.distance = true});
    ASSERT_EQ(r.colliding_spheres, count) << "configuration " << config;
    ASSERT_EQ(r.in_collision, count > 0);
    if (count > 0) {
      ++configurations_with_hits;
      EXPECT_EQ(r.sphere, first_sphere);
      EXPECT_EQ(r.object_index, first_object);
      EXPECT_EQ(r.object, objects[static_cast<std::size_t>(first_object)].name);
      EXPECT_EQ(r.min_distance, 0.0);
      FclCheckResult quick;
      set.check(P, quick, {.stop_at_first = true});
      EXPECT_TRUE(quick.in_collision);
      EXPECT_GE(quick.colliding_spheres, 1);
      EXPECT_LE(quick.colliding_spheres, count);
    } else {
      EXPECT_NEAR(r.min_distance, min_gap, 1e-6);
    }
  }
  EXPECT_GT(configurations_with_hits, 10);
}

TEST(FclSphereSet, FreeConfigurationReportsTheNearestPair) {
  const FclScene scene(scene_of(
      {box("left", {0.1, 0.1, 0.1}, at(-1, 0, 0)), box("right", {0.1, 0.1, 0.1}, at(1, 0, 0))}));
  FclSphereSet set(scene, Eigen::Vector2d(0.1, 0.05));
  Matrix3Xd P(3, 2);
  P << -0.5, 0.7, 0, 0, 0, 0;  // sphere 0: 0.35 from "left"; sphere 1: 0.2 from "right"
  FclCheckResult r;
  set.check(P, r, {.distance = true});
  EXPECT_FALSE(r.in_collision);
  EXPECT_NEAR(r.min_distance, 0.2, 1e-12);
  EXPECT_EQ(r.nearest_sphere, 1);
  EXPECT_EQ(r.nearest_object_index, 1);
  EXPECT_EQ(r.nearest_object, "right");
}

TEST(FclScene, EmptySceneIsFreeAtInfiniteDistance) {
  const FclScene scene(scene_of({}));
  EXPECT_EQ(scene.size(), 0);
  const FclCheckResult r = check_sphere(scene, {0, 0, 0}, 0.1, {.distance = true});
  EXPECT_FALSE(r.in_collision);
  EXPECT_EQ(r.min_distance, kInf);
}

// ---- Trap 2: fcl#508 -------------------------------------------------------------------------

TEST(FclScene, BoxBoxParallelFacesDistanceIsExact) {
  // Unit cubes 4 apart along y and along z: 3.0 through the bridge (GST_INDEP).
  for (int axis : {1, 2}) {
    Vector3d c = Vector3d::Zero();
    c(axis) = 4;
    const FclScene scene(scene_of({box("crate", {1, 1, 1}, at(c.x(), c.y(), c.z()))}));
    FclCheckResult r;
    scene.check(box("probe", {1, 1, 1}, at(0, 0, 0)), r, {.distance = true});
    EXPECT_FALSE(r.in_collision);
    EXPECT_NEAR(r.min_distance, 3.0, 1e-9) << "axis " << axis;
    EXPECT_EQ(r.nearest_object, "crate");
  }
}

TEST(FclTrap, DefaultLibccdBoxBoxDistanceIsWrongForParallelFaces) {
  // The documented bug (fcl#508) in Debian's FCL 0.7.0: FCL's default solver returns sqrt(10).
  // If this starts failing, FCL was fixed: update the header's trap 2.
  auto a = std::make_shared<::fcl::Boxd>(1, 1, 1), b = std::make_shared<::fcl::Boxd>(1, 1, 1);
  ::fcl::Transform3d X = ::fcl::Transform3d::Identity();
  X.translation() = Vector3d(0, 4, 0);
  const ::fcl::CollisionObjectd oa(a, X), ob(b, ::fcl::Transform3d::Identity());
  ::fcl::DistanceRequestd request;  // gjk_solver_type = GST_LIBCCD
  ::fcl::DistanceResultd result;
  EXPECT_NEAR(::fcl::distance(&oa, &ob, request, result), std::sqrt(10.0), 1e-6);
  request.gjk_solver_type = ::fcl::GST_INDEP;
  result.clear();
  EXPECT_NEAR(::fcl::distance(&oa, &ob, request, result), 3.0, 1e-9);
}

// fcl#493's touching boxes through GST_INDEP with signed distance requested.
void indep_signed_distance_of_touching_boxes() {
  Matrix3<double> R;
  R << 0.96193976625564348026, 0.15401279915737359216, 0.22572537250328919556,
      -0.19134171618254486313, 0.96936494951283913579, 0.15401279915737359216,
      -0.19509032201612822033, -0.19134171618254486313, 0.96193976625564348026;
  const ::fcl::Boxd half(0.5, 0.5, 0.5);
  ::fcl::Transform3d X1 = ::fcl::Transform3d::Identity(), X2 = ::fcl::Transform3d::Identity();
  X1.linear() = R;
  X2.linear() = R;
  X1.translation() = Vector3d(2.0770063995786869349, 0.48468247475641951239, 1.1543291419087275962);
  X2.translation() = Vector3d(2, 0, 1.25);
  ::fcl::DistanceRequestd request(true, true, 0, 0, 1e-6, ::fcl::GST_INDEP);
  ::fcl::DistanceResultd result;
  ::fcl::distance(&half, X1, &half, X2, request, result);
}

TEST(FclTrap, IndepSignedDistanceAbortsOnTouchingBoxes) {
  // Why the bridge never asks for a signed distance (trap 3): GST_INDEP has none, and for
  // touching boxes an assert() compiled into libfcl.so aborts the process (no try/catch helps).
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(indep_signed_distance_of_touching_boxes(), "isCollision");
}

// ---- Traps 1, 4, 5: closed meshes ------------------------------------------------------------

TEST(FclScene, SphereInsideClosedMeshCollides) {
  const auto cube = cube_mesh(0.2);
  const FclScene scene(scene_of({mesh("crate", cube, at(0, 0, 0))}));
  ASSERT_TRUE(scene.is_closed_mesh(0));
  const FclCheckOptions all{.distance = true, .depth = true};

  // What FCL alone says (trap 1): the sphere in the middle touches no triangle.
  {
    const auto& fcl_mesh = scene.fcl_object(0);
    const ::fcl::CollisionObjectd ball(std::make_shared<::fcl::Sphered>(0.05),
                                       ::fcl::Transform3d::Identity());
    ::fcl::CollisionRequestd request;
    ::fcl::CollisionResultd result;
    EXPECT_EQ(::fcl::collide(&ball, &fcl_mesh, request, result), 0u);
  }
  // Through the bridge: in collision, with the exact depth of a contained sphere (0.2 + 0.05).
  const FclCheckResult inside = check_sphere(scene, {0, 0, 0}, 0.05, all);
  EXPECT_TRUE(inside.in_collision);
  EXPECT_EQ(inside.object, "crate");
  EXPECT_EQ(inside.min_distance, 0.0);
  EXPECT_NEAR(inside.max_depth, 0.25, 1e-9);
  EXPECT_FALSE(inside.depth_unavailable);
  // Off-centre, with the ray through the top face's diagonal edge (x = -y).
  EXPECT_TRUE(check_sphere(scene, {0.1, -0.1, -0.05}, 0.05).in_collision);

  // Crossing the surface: in collision, depth unavailable from FCL (trap 4).
  const FclCheckResult crossing = check_sphere(scene, {0.22, 0, 0}, 0.05, all);
  EXPECT_TRUE(crossing.in_collision);
  EXPECT_TRUE(crossing.depth_unavailable);

  // Outside: an OBBRSS mesh distance, not DBL_MAX (trap 5).
  const FclCheckResult outside = check_sphere(scene, {0.5, 0, 0}, 0.05, all);
  EXPECT_FALSE(outside.in_collision);
  EXPECT_LT(outside.min_distance, 1e300);
  EXPECT_NEAR(outside.min_distance, 0.25, 1e-9);

  // The same triangles marked `surface` are a shell: the sphere inside touches nothing.
  const FclScene shell(scene_of({mesh("shell", cube, at(0, 0, 0), /*surface=*/true)}));
  EXPECT_FALSE(shell.is_closed_mesh(0));
  EXPECT_FALSE(check_sphere(shell, {0, 0, 0}, 0.05).in_collision);
  EXPECT_TRUE(check_sphere(shell, {0.22, 0, 0}, 0.05).in_collision);

  // A probe box inside the closed mesh collides too.
  FclCheckResult probe;
  scene.check(box("probe", {0.05, 0.05, 0.05}, at(0.05, -0.05, 0.0)), probe, {.distance = true});
  EXPECT_TRUE(probe.in_collision);
}

TEST(FclScene, MeshContainmentMatchesClosedFormsIncludingRaysThroughEdgesAndVertices) {
  Rng rng(3);
  const Matrix3<double> R = random_rotation(rng);
  const FclScene scene(scene_of({mesh("octahedron", octahedron_mesh(1.0), at(0, 0, 0)),
                                 mesh("cube", cube_mesh(0.5), at(3, 0, 0)),
                                 mesh("turned", octahedron_mesh(1.0), at(0, 3, 0, R))}));
  auto octahedron_inside = [](const Vector3d& p) { return p.cwiseAbs().sum() < 1.0; };
  int inside = 0, tested = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    Vector3d p(rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2));
    // A third of the points on the planes x = 0 or y = 0 or on the z axis: rays along mesh z run
    // through edges and (on the axis) through the apex where four faces meet.
    if (trial % 3 == 1) p(trial % 2) = 0;
    if (trial % 9 == 2) p.head<2>().setZero();
    if (std::abs(p.cwiseAbs().sum() - 1.0) < 1e-9) continue;
    ++tested;
    inside += octahedron_inside(p) ? 1 : 0;
    ASSERT_EQ(scene.mesh_contains(0, p), octahedron_inside(p)) << p.transpose();
    ASSERT_EQ(scene.mesh_contains(2, Vector3d(0, 3, 0) + R * p), octahedron_inside(p))
        << p.transpose();
    // The cube, with points under and over its faces' diagonals x = -y.
    Vector3d q = 0.6 * p;
    if (trial % 4 == 0) q.y() = -q.x();
    if (std::abs(q.cwiseAbs().maxCoeff() - 0.5) < 1e-9) continue;
    ASSERT_EQ(scene.mesh_contains(1, Vector3d(3, 0, 0) + q), q.cwiseAbs().maxCoeff() < 0.5)
        << q.transpose();
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(tested - inside, 1000);
}

// ---- Trap 6: results are cleared --------------------------------------------------------------

TEST(FclSphereSet, ResultsAreClearedBetweenQueries) {
  const FclScene scene(scene_of({box("crate", {0.4, 0.4, 0.4}, at(0, 0, 0))}));
  FclSphereSet set(scene, Eigen::Vector2d(0.1, 0.1));
  const FclCheckOptions all{.distance = true, .depth = true};
  FclCheckResult r;
  Matrix3Xd P(3, 2);
  P << 0.25, 0.0, 0, 0, 0, 0;  // both in collision
  set.check(P, r, all);
  ASSERT_TRUE(r.in_collision);
  ASSERT_EQ(r.colliding_spheres, 2);
  P << 0.6, -0.9, 0, 0, 0, 0;  // far: 0.3 and 0.6 from the box
  set.check(P, r, all);
  EXPECT_FALSE(r.in_collision);
  EXPECT_EQ(r.colliding_spheres, 0);
  EXPECT_EQ(r.sphere, -1);
  EXPECT_EQ(r.object, "");
  EXPECT_EQ(r.max_depth, 0.0);
  EXPECT_NEAR(r.min_distance, 0.3, 1e-12);
  // Nearer again, still free: the distance follows (a kept minimum would stay at 0.3).
  P << 0.35, -0.9, 0, 0, 0, 0;
  set.check(P, r, all);
  EXPECT_NEAR(r.min_distance, 0.05, 1e-12);
  P << 0.9, -0.9, 0, 0, 0, 0;
  set.check(P, r, all);
  EXPECT_NEAR(r.min_distance, 0.6, 1e-12);

  // The same for probes.
  FclCheckResult probe;
  scene.check(box("probe", {0.1, 0.1, 0.1}, at(0.2, 0, 0)), probe, all);
  ASSERT_TRUE(probe.in_collision);
  EXPECT_NEAR(probe.max_depth, 0.05, 1e-9);  // box-box contact depth (SAT)
  scene.check(box("probe", {0.1, 0.1, 0.1}, at(0, 0, 1.0)), probe, all);
  EXPECT_FALSE(probe.in_collision);
  EXPECT_NEAR(probe.min_distance, 0.75, 1e-9);
}

// ---- Trajectory validation ------------------------------------------------------------------

// A 2-dof "robot": three spheres in a row at (q0, q1 + 0.05 i, 0.3). Each joint moves every
// sphere by exactly |dq_j|: its motion bound is 1 per joint.
const VectorXd kUnitBound = VectorXd::Ones(2);
struct PlanarRobot {
  void operator()(const VectorXd& q, Matrix3Xd& P) const {
    P.resize(3, 3);
    for (int i = 0; i < 3; ++i) P.col(i) = Vector3d(q(0), q(1) + 0.05 * i, 0.3);
  }
};

TEST(ValidateTrajectory, CatchesAThinWallBetweenFreeWaypoints) {
  // A 1 cm wall at x = 0 (|y| < 0.25); the straight joint-space segment from x = -0.3 to 0.3
  // crosses it although both waypoints are free.
  const FclScene scene(scene_of({box("wall", {0.01, 0.5, 1.0}, at(0, 0, 0.3))}));
  const VectorXd radii = VectorXd::Constant(3, 0.03);
  MatrixXd Q(2, 2);
  Q << -0.3, 0.3, 0, 0;
  EXPECT_FALSE(check_sphere(scene, {-0.3, 0, 0.3}, 0.03).in_collision);
  EXPECT_FALSE(check_sphere(scene, {0.3, 0, 0.3}, 0.03).in_collision);

  const TrajectoryCheck r = validate_trajectory(scene, PlanarRobot{}, radii, Q, kUnitBound, 0.01);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.segment, 0);
  // 60 steps of 1 cm: x = -0.03 (i = 27) is the first with |x| < 0.005 + 0.03; x = -0.04 is free.
  EXPECT_DOUBLE_EQ(r.t, 27.0 / 60.0);
  EXPECT_NEAR(r.q(0), -0.03, 1e-12);
  EXPECT_EQ(r.configurations_checked, 28);
  EXPECT_EQ(r.sphere, 0);
  EXPECT_EQ(r.object, "wall");
  EXPECT_EQ(r.object_index, 0);
  EXPECT_EQ(r.colliding_spheres, 3);

  // Checking the waypoints only misses it: why segments are interpolated.
  const TrajectoryCheck coarse = validate_trajectory(scene, PlanarRobot{}, radii, Q, kUnitBound, 1.0);
  EXPECT_TRUE(coarse.valid);
  EXPECT_EQ(coarse.configurations_checked, 2);

  // The density follows the motion bound: a joint that moves the spheres half as far per radian
  // needs half the checks (30 for the same 1 cm of sphere travel).
  FclSphereSet set(scene, radii);
  const TrajectoryCheck per_joint =
      validate_trajectory(set, PlanarRobot{}, Q, Eigen::Vector2d(0.5, 1.0), 0.01);
  EXPECT_FALSE(per_joint.valid);
  EXPECT_DOUBLE_EQ(per_joint.t, 14.0 / 30.0);  // x = -0.02

  // Around the wall: valid, 1 + 50 + 60 + 50 configurations.
  MatrixXd detour(2, 4);
  detour << -0.3, -0.3, 0.3, 0.3, 0, 0.5, 0.5, 0;
  const TrajectoryCheck around = validate_trajectory(set, PlanarRobot{}, detour, kUnitBound, 0.01);
  EXPECT_TRUE(around.valid);
  EXPECT_EQ(around.segment, -1);
  EXPECT_EQ(around.q.size(), 0);
  EXPECT_EQ(around.configurations_checked, 161);

  // A colliding last waypoint is (N - 2, 1); a single colliding waypoint is (0, 0).
  MatrixXd into(2, 2);
  into << -0.3, 0.0, 0, 0;
  const TrajectoryCheck end = validate_trajectory(set, PlanarRobot{}, into, kUnitBound, 1.0);
  EXPECT_FALSE(end.valid);
  EXPECT_EQ(end.segment, 0);
  EXPECT_EQ(end.t, 1.0);
  const TrajectoryCheck single = validate_trajectory(set, PlanarRobot{}, into.rightCols(1), kUnitBound, 0.1);
  EXPECT_FALSE(single.valid);
  EXPECT_EQ(single.segment, 0);
  EXPECT_EQ(single.t, 0.0);
  EXPECT_EQ(single.configurations_checked, 1);
}

// ---- One rule for each fact, shared with the fields ------------------------------------------

// Two closed cubes that overlap, as one mesh object: the planner's fields (MeshSdf, the voxel
// solid fill) and the validator (FclScene) use one containment rule, the winding number, so the
// overlap is inside for all of them (an even-odd rule would call it outside).
TEST(OneRule, OverlappingClosedShellsAreInsideForFieldsAndValidator) {
  const auto a = cube_mesh(0.2);
  kinematics::TriangleMesh<double> two;
  two.vertices.resize(3, 16);
  two.vertices << a.vertices, a.vertices.colwise() + Vector3d(0.25, 0.05, 0.0);
  two.faces.resize(3, 24);
  two.faces << a.faces, (a.faces.array() + 8).matrix();
  ASSERT_TRUE(mesh_closedness(two).closed);
  const FclScene scene(scene_of({mesh("pair", two, at(0, 0, 0))}));
  const MeshContainment<double> inside(two.vertices, two.faces);
  const MeshSdf<double> field(two, at(0, 0, 0));
  GridSpec<double> spec;
  spec.min_G = Vector3d(-0.4, -0.4, -0.4);
  spec.max_G = Vector3d(0.6, 0.4, 0.4);
  spec.resolution = 0.01;
  OccupancyGrid<double> grid(spec);
  add_mesh(grid, two, at(0, 0, 0), MeshFill::kSolid);
  const VoxelSdf<double> voxels(grid);
  struct Probe {
    Vector3d p;
    int winding;
  };
  for (const Probe& probe : {Probe{{0.12, 0.01, 0.013}, 2}, Probe{{-0.12, 0.0, 0.0}, 1},
                             Probe{{0.38, 0.1, -0.05}, 1}, Probe{{0.12, -0.3, 0.0}, 0}}) {
    const bool in = probe.winding != 0;
    EXPECT_EQ(inside.winding(probe.p), probe.winding) << probe.p.transpose();
    EXPECT_EQ(scene.mesh_contains(0, probe.p), in) << probe.p.transpose();
    EXPECT_EQ(field.distance(probe.p) < 0, in) << probe.p.transpose();
    EXPECT_EQ(voxels.distance(probe.p) < 0, in) << probe.p.transpose();
    // A small sphere at the probe, wholly inside or wholly outside: the validator's verdict.
    EXPECT_EQ(check_sphere(scene, probe.p, 0.01).in_collision, in) << probe.p.transpose();
  }
}

// Closedness: one rule (every edge in exactly two faces of opposite orientation) for the fields
// and the validator. A cube with one flipped face has every edge in two faces (the old even-count
// rule of the validator accepted it) but is rejected by both, with the same description.
TEST(OneRule, AFlippedFaceIsNotClosedForFieldsOrValidator) {
  auto flipped = cube_mesh(0.2);
  std::swap(flipped.faces(1, 3), flipped.faces(2, 3));
  const MeshClosedness c = mesh_closedness(flipped);
  ASSERT_FALSE(c.closed);
  EXPECT_STREQ(c.problem, "orientation");
  const std::string fcl = error_message([&] { FclScene(scene_of({mesh("lid", flipped, at(0, 0, 0))})); });
  const std::string fill = error_message([&] { MeshSdf<double>(flipped, at(0, 0, 0), "lid"); });
  EXPECT_THAT(fcl, HasSubstr(c.describe()));
  EXPECT_THAT(fill, HasSubstr(c.describe()));
  EXPECT_THAT(fcl, HasSubstr("object 'lid' (#0) (mesh) is not a closed mesh"));
}

// Object names: the validator applies check_scene's rule (non-empty, unique), with its message.
TEST(OneRule, ObjectNamesFollowCheckScene) {
  const Scene<double> unnamed = scene_of({box("", {0.1, 0.1, 0.1}, at(0, 0, 0))});
  const std::string by_check = error_message([&] { check_scene(unnamed); });
  EXPECT_THAT(by_check, HasSubstr("objects[0]: field 'name' is empty"));
  EXPECT_EQ(error_message([&] { FclScene{unnamed}; }), by_check);
  const Scene<double> twice = scene_of({box("a", {1, 1, 1}, at(0, 0, 0)), box("a", {1, 1, 1}, at(2, 0, 0))});
  EXPECT_EQ(error_message([&] { FclScene{twice}; }), error_message([&] { check_scene(twice); }));
}

// ---- libccd hulls --------------------------------------------------------------------------

Matrix3Xd unit_cube_vertices() {
  Matrix3Xd v(3, 8);
  for (int i = 0; i < 8; ++i)
    v.col(i) = Vector3d(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
  return v;
}

TEST(ConvexHull, GjkAndMprIntersectionOfTwoBoxes) {
  const ConvexHull a(unit_cube_vertices());
  for (CcdMethod method : {CcdMethod::kGjk, CcdMethod::kMpr}) {
    EXPECT_TRUE(hulls_intersect(a, ConvexHull(unit_cube_vertices(), at(0.9, 0.3, -0.2)), method));
    EXPECT_FALSE(hulls_intersect(a, ConvexHull(unit_cube_vertices(), at(1.1, 0.3, -0.2)), method));
    // Rotated 45 degrees about z: its vertical edge reaches x = c - sqrt(2)/2.
    const Matrix3<double> Rz = Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_TRUE(hulls_intersect(
        a, ConvexHull(unit_cube_vertices(), at(0.5 + std::sqrt(0.5) - 0.01, 0, 0, Rz)), method));
    EXPECT_FALSE(hulls_intersect(
        a, ConvexHull(unit_cube_vertices(), at(0.5 + std::sqrt(0.5) + 0.01, 0, 0, Rz)), method));
  }
}

TEST(ConvexHull, EpaAndMprPenetrationOfTwoBoxesMatchClosedForms) {
  const ConvexHull a(unit_cube_vertices());
  const Matrix3<double> Rz = Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitZ()).toRotationMatrix();
  // b overlaps a by 0.1 along x (face-face), and a 45-degree cube whose edge enters a's +x face by
  // 0.05 (SAT: the x axis has the least overlap). Moving b by depth along +x separates them.
  struct Case {
    Pose<double> X_W_B;
    double depth;
  };
  const Case cases[] = {{at(0.9, 0.0, 0.0), 0.1},
                        {at(0.5 + std::sqrt(0.5) - 0.05, 0, 0, Rz), 0.05}};
  for (const Case& c : cases)
    for (CcdMethod method : {CcdMethod::kGjk, CcdMethod::kMpr}) {
      const ConvexHull b(unit_cube_vertices(), c.X_W_B);
      const HullPenetration p = hull_penetration(a, b, method);
      const char* name = method == CcdMethod::kGjk ? "GJK+EPA" : "MPR";
      ASSERT_TRUE(p.intersecting) << name;
      EXPECT_NEAR(p.depth, c.depth, 1e-5) << name;
      EXPECT_NEAR(p.direction_W.x(), 1.0, 1e-5) << name << ": " << p.direction_W.transpose();
      // Moved by a little more than the depth along the direction, b no longer touches a.
      ConvexHull moved = b;
      moved.set_pose(Pose<double>{c.X_W_B.R, c.X_W_B.p + (p.depth + 1e-4) * p.direction_W});
      EXPECT_FALSE(hulls_intersect(a, moved, CcdMethod::kGjk)) << name;
    }
  // Separated: no penetration.
  EXPECT_FALSE(hull_penetration(a, ConvexHull(unit_cube_vertices(), at(2, 0, 0))).intersecting);
  EXPECT_FALSE(hull_penetration(a, ConvexHull(unit_cube_vertices(), at(2, 0, 0)), CcdMethod::kMpr)
                   .intersecting);
}

TEST(ConvexHull, TorsoHullSinkingIntoATable) {
  // An octagonal-prism torso (radius 0.15, 0.6 tall) whose bottom is 2 cm below a table top.
  Matrix3Xd torso(3, 16);
  for (int i = 0; i < 8; ++i) {
    const double phi = M_PI / 8 + i * M_PI / 4;
    torso.col(i) = Vector3d(0.15 * std::cos(phi), 0.15 * std::sin(phi), -0.3);
    torso.col(i + 8) = Vector3d(0.15 * std::cos(phi), 0.15 * std::sin(phi), 0.3);
  }
  Matrix3Xd table = unit_cube_vertices();
  table.row(2) *= 0.04;  // 1 x 1 x 0.04, top at z = 0
  const ConvexHull top(table, at(0, 0, -0.02));
  const ConvexHull body(torso, at(0.1, -0.05, 0.28));
  for (CcdMethod method : {CcdMethod::kGjk, CcdMethod::kMpr}) {
    EXPECT_TRUE(hulls_intersect(top, body, method));
    const HullPenetration p = hull_penetration(top, body, method);
    ASSERT_TRUE(p.intersecting);
    EXPECT_NEAR(p.depth, 0.02, 1e-5);
    EXPECT_NEAR(p.direction_W.z(), 1.0, 1e-5);
  }
  EXPECT_FALSE(hulls_intersect(top, ConvexHull(torso, at(0.1, -0.05, 0.31))));
}

// ---- Bad input ------------------------------------------------------------------------------

TEST(FclBadInput, SphereSetAndCheckNameTheArgument) {
  const FclScene scene(scene_of({box("crate", {0.4, 0.4, 0.4}, at(0, 0, 0))}));
  EXPECT_THAT(error_message([&] { FclSphereSet(scene, Eigen::Vector3d(0.1, -0.1, 0.1)); }),
              HasSubstr("FclSphereSet: radii entry 1 must be positive and finite, got -0.1"));
  EXPECT_THAT(error_message([&] { FclSphereSet(scene, Eigen::Vector3d(0.1, 0.0, 0.1)); }),
              HasSubstr("radii entry 1 must be positive"));
  EXPECT_THAT(error_message([&] { FclSphereSet(scene, VectorXd()); }),
              HasSubstr("at least one sphere"));
  FclSphereSet set(scene, Eigen::Vector3d(0.1, 0.1, 0.1));
  FclCheckResult r;
  EXPECT_THAT(error_message([&] { set.check(Matrix3Xd::Zero(3, 2), r); }),
              HasSubstr("FclSphereSet::check: centres (3 x spheres): expected 3x3, got 3x2"));
  EXPECT_THAT(error_message([&] { set.check(MatrixXd::Zero(4, 3), r); }),
              HasSubstr("expected 3x3, got 4x3"));
  Matrix3Xd P = Matrix3Xd::Zero(3, 3);
  P(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(error_message([&] { set.check(P, r); }),
              HasSubstr("FclSphereSet::check: centres: entry (1, 2) is nan"));
}

TEST(FclBadInput, SceneObjectsAreValidatedByName) {
  EXPECT_THAT(
      error_message([] {
        FclScene(scene_of({box("crate", {0.4, -0.1, 0.4}, at(0, 0, 0))}));
      }),
      HasSubstr("object 'crate' (#0) (box): size.y must be positive and finite, got -0.10"));
  EXPECT_THAT(
      error_message([] {
        FclScene(scene_of({primitive("post", SceneShape::kCylinder, {0.1, 0, 0}, at(0, 0, 0))}));
      }),
      HasSubstr("object 'post' (#0) (cylinder): length (size.y) must be positive"));
  EXPECT_THAT(
      error_message([] {
        FclScene(scene_of({box("a", {1, 1, 1}, at(0, 0, 0)), box("a", {1, 1, 1}, at(2, 0, 0))}));
      }),
      HasSubstr("object 'a' (objects[1]): field 'name': duplicate object name (also objects[0])"));
  Pose<double> skew = at(0, 0, 0);
  skew.R(0, 1) = 0.2;
  EXPECT_THAT(error_message([&] {
                FclScene(scene_of({box("crate", {1, 1, 1}, skew)}));
              }),
              HasSubstr("object 'crate' (#0): pose X_W_O.R is not a rotation"));
  // An open mesh not marked `surface`, and a face index out of range.
  auto open = cube_mesh(0.2);
  open.faces.conservativeResize(3, 11);
  EXPECT_THAT(error_message([&] { FclScene(scene_of({mesh("bin", open, at(0, 0, 0))})); }),
              HasSubstr("object 'bin' (#0) (mesh) is not a closed mesh: edge"));
  EXPECT_NO_THROW(FclScene(scene_of({mesh("bin", open, at(0, 0, 0), /*surface=*/true)})));
  auto broken = cube_mesh(0.2);
  broken.faces(1, 4) = 8;
  EXPECT_THAT(error_message([&] { FclScene(scene_of({mesh("bin", broken, at(0, 0, 0))})); }),
              HasSubstr("object 'bin' (#0) (mesh): face 4 has vertex index 8, outside [0, 8)"));
  const FclScene scene(scene_of({mesh("bin", cube_mesh(0.2), at(0, 0, 0))}));
  FclCheckResult r;
  EXPECT_THAT(error_message([&] { scene.check(mesh("probe", cube_mesh(0.1), at(0, 0, 0)), r); }),
              HasSubstr("probe 'probe': a probe must be a primitive"));
  EXPECT_THAT(error_message([&] { (void)scene.name(1); }),
              HasSubstr("object index 1 out of range [0, 1)"));
}

TEST(FclBadInput, TrajectoryAndHullArgumentsAreNamed) {
  const FclScene scene(scene_of({box("wall", {0.01, 0.5, 1.0}, at(0, 0, 0.3))}));
  const VectorXd radii = VectorXd::Constant(3, 0.03);
  MatrixXd Q(2, 2);
  Q << -0.3, 0.3, 0, 0;
  EXPECT_THAT(error_message([&] { validate_trajectory(scene, PlanarRobot{}, radii, Q, kUnitBound, 0.0); }),
              HasSubstr("validate_trajectory: delta (the largest sphere travel between checks) must be positive and "
                        "finite, got 0"));
  FclSphereSet set(scene, radii);
  EXPECT_THAT(error_message([&] {
                validate_trajectory(set, PlanarRobot{}, Q, Eigen::Vector3d(1, 1, 1), 0.01);
              }),
              HasSubstr("validate_trajectory: motion_bound (one entry per joint)"));
  EXPECT_THAT(
      error_message([&] { validate_trajectory(set, PlanarRobot{}, Q, Eigen::Vector2d(1, -1), 0.01); }),
      HasSubstr("validate_trajectory: motion_bound entry 1 must be finite and >= 0, got -1"));
  EXPECT_THAT(error_message([&] { validate_trajectory(set, PlanarRobot{}, MatrixXd(2, 0), kUnitBound, 0.1); }),
              HasSubstr("Q (dof x N waypoints) must not be empty"));
  MatrixXd bad = Q;
  bad(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(error_message([&] { validate_trajectory(set, PlanarRobot{}, bad, kUnitBound, 0.1); }),
              HasSubstr("validate_trajectory: Q: entry (1, 1) is inf"));
  EXPECT_THAT(error_message([&] { validate_trajectory(set, PlanarRobot{}, Q, kUnitBound, 1e-12); }),
              HasSubstr("needs"));
  auto two_spheres = [](const VectorXd& q, Matrix3Xd& P) { P = Matrix3Xd::Constant(3, 2, q(0)); };
  EXPECT_THAT(error_message([&] { validate_trajectory(set, two_spheres, Q, kUnitBound, 0.1); }),
              HasSubstr("centres_at(q, P) output P: expected 3x3, got 3x2"));
  auto nan_spheres = [](const VectorXd&, Matrix3Xd& P) {
    P.setConstant(std::numeric_limits<double>::quiet_NaN());
  };
  EXPECT_THAT(error_message([&] { validate_trajectory(set, nan_spheres, Q, kUnitBound, 0.1); }),
              HasSubstr("centres_at(q, P) at segment 0, t = 0: P: entry (0, 0) is nan"));

  EXPECT_THAT(error_message([] { ConvexHull(MatrixXd::Zero(2, 4)); }),
              HasSubstr("ConvexHull: vertices_H must be 3 x V with V >= 1, got 2x4"));
  Matrix3Xd v = unit_cube_vertices();
  v(2, 5) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(error_message([&] { ConvexHull{v}; }),
              HasSubstr("ConvexHull: vertices_H: entry (2, 5) is nan"));
  EXPECT_THAT(error_message([] {
                hulls_intersect(ConvexHull(unit_cube_vertices()), ConvexHull(unit_cube_vertices()),
                                CcdMethod::kGjk, {.max_iterations = 0});
              }),
              HasSubstr("CcdOptions: max_iterations must be positive"));
}

}  // namespace
}  // namespace motiongen::collision
