// mesh_fill.hpp and scene_field.hpp: mesh closedness, conservative surface and solid
// rasterization of meshes (against the analytic primitives and a brute-force exact reference),
// rows through vertices and edges, thin sheets, border reporting, the field's one-sided error
// bounds near a filled mesh, the exact mesh SDF, and the scene's environment field (border cuts,
// objects outside the region, the analytic union).
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_message.hpp"
#include "scene_test_util.hpp"

#include "motiongen/collision/mesh_fill.hpp"
#include "motiongen/collision/primitives.hpp"
#include "motiongen/collision/scene_field.hpp"
#include "motiongen/collision/voxel_sdf.hpp"

namespace motiongen::collision {
namespace {

using Eigen::Vector3d;
using motiongen::test::error_message;
using test::box_mesh;
using test::Mesh;
using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kReach = 0.8660254037844386;  // sqrt(3)/2: the marking radius in voxels

GridSpec<double> cube_spec(double half, double h,
                           const Pose<double>& X_W_G = Pose<double>::identity()) {
  return {X_W_G, Vector3d::Constant(-half), Vector3d::Constant(half), h};
}

Pose<double> posed(const Matrix3<double>& R, const Vector3d& p) {
  return Pose<double>{R, p};
}

// Voxels where two grids differ, not counting ties: centres within `tie` voxels of the marking
// threshold (or of the surface) of the exact field, where round-off may decide either way.
template <class F>
Index mismatches(const OccupancyGrid<double>& a, const OccupancyGrid<double>& b, const F& exact,
                 double tie = 1e-7) {
  const GridGeometry<double>& g = a.geometry();
  const double h = g.resolution();
  Index count = 0;
  for (Index k = 0; k < g.dims()(2); ++k)
    for (Index j = 0; j < g.dims()(1); ++j)
      for (Index i = 0; i < g.dims()(0); ++i) {
        if (a.occupied(i, j, k) == b.occupied(i, j, k)) continue;
        const double d = exact.distance(g.centre_W(i, j, k)) / h;
        if (std::abs(d - kReach) > tie && std::abs(d) > tie) ++count;
      }
  return count;
}

// Voxels whose marking differs from the definition (exact distance from the centre to the
// nearest triangle <= sqrt(3)/2 h), brute force over all faces; ties are not counted.
Index surface_mismatches(const OccupancyGrid<double>& grid, const Mesh& mesh_O,
                         const Pose<double>& X_W_O) {
  const GridGeometry<double>& g = grid.geometry();
  Matrix3X<double> V(3, mesh_O.vertices.cols());
  for (Index c = 0; c < V.cols(); ++c) V.col(c) = X_W_O * mesh_O.vertices.col(c);
  Index wrong = 0;
  for (Index k = 0; k < g.dims()(2); ++k)
    for (Index j = 0; j < g.dims()(1); ++j)
      for (Index i = 0; i < g.dims()(0); ++i) {
        const Vector3d c = g.centre_W(i, j, k);
        double best = 1e9;
        for (Index f = 0; f < mesh_O.faces.cols(); ++f) {
          const Vector3d q = closest_point_on_triangle<double>(
              c, V.col(mesh_O.faces(0, f)), V.col(mesh_O.faces(1, f)), V.col(mesh_O.faces(2, f)));
          best = std::min(best, (c - q).norm() / g.resolution());
        }
        if (std::abs(best - kReach) > 1e-7 && grid.occupied(i, j, k) != (best <= kReach)) ++wrong;
      }
  return wrong;
}

// ---- closedness ------------------------------------------------------------------------------

TEST(MeshClosedness, ClosedMeshesAreClosed) {
  const MeshClosedness box = mesh_closedness(box_mesh({0.1, 0.2, 0.3}));
  EXPECT_TRUE(box.closed) << box.describe();
  EXPECT_EQ(box.edges, 18);  // 12 sides + 6 quad diagonals
  EXPECT_EQ(mesh_closedness(test::icosahedron(0.1)).edges, 30);
  EXPECT_TRUE(mesh_closedness(test::icosahedron(0.1)).closed);
  EXPECT_EQ(mesh_closedness(test::octahedron(0.1)).edges, 12);
  EXPECT_NO_THROW(check_closed_mesh(box_mesh({0.1, 0.2, 0.3}), "box"));
}

TEST(MeshClosedness, MissingFaceLeavesABoundaryEdge) {
  Mesh m = box_mesh({0.1, 0.1, 0.1});
  const Eigen::Vector3i removed = m.faces.col(4);
  m.faces.col(4) = m.faces.col(11);
  m = test::first_faces(m, 11);
  const MeshClosedness c = mesh_closedness(m);
  ASSERT_FALSE(c.closed);
  EXPECT_STREQ(c.problem, "boundary");
  EXPECT_EQ(c.uses, 1);
  // The first bad edge is an edge of the removed triangle.
  auto in_removed = [&](int v) { return (removed.array() == v).any(); };
  EXPECT_TRUE(in_removed(c.vertex_a) && in_removed(c.vertex_b)) << c.describe();
  EXPECT_THAT(error_message([&] { check_closed_mesh(m, "open_box"); }),
              AllOf(HasSubstr("open_box"), HasSubstr("not a closed mesh"), HasSubstr("hole"),
                    HasSubstr("edge (" + std::to_string(c.vertex_a) + ", " +
                              std::to_string(c.vertex_b) + ")")));
}

TEST(MeshClosedness, FlippedFaceIsAnOrientationError) {
  Mesh m = box_mesh({0.1, 0.1, 0.1});
  std::swap(m.faces(1, 7), m.faces(2, 7));
  const MeshClosedness c = mesh_closedness(m);
  ASSERT_FALSE(c.closed);
  EXPECT_STREQ(c.problem, "orientation");
  EXPECT_TRUE(c.face == 7 || c.other_face == 7) << c.describe();
  EXPECT_THAT(error_message([&] { check_closed_mesh(m, "flipped_box"); }),
              AllOf(HasSubstr("flipped_box"), HasSubstr("same direction"), HasSubstr("face 7")));
}

TEST(MeshClosedness, EdgeOfThreeFacesIsNonManifold) {
  const Mesh box = box_mesh({0.1, 0.1, 0.1});
  // A fin on an edge of face 0.
  const Mesh m = test::with_extra_face(box, {0.3, 0.3, 0.3},
                                       Eigen::Vector3i(box.faces(0, 0), box.faces(1, 0), 8));
  const MeshClosedness c = mesh_closedness(m);
  ASSERT_FALSE(c.closed);
  // The fin's other two edges are boundaries used only by face 12; the shared edge, used by 3
  // faces, has face 0 as its lowest face and is reported first.
  EXPECT_STREQ(c.problem, "non-manifold");
  EXPECT_EQ(c.uses, 3);
  EXPECT_EQ(c.face, 0);
}

TEST(MeshClosedness, BadIndicesAndDegenerateFacesAreErrors) {
  Mesh m = box_mesh({0.1, 0.1, 0.1});
  m.faces(2, 3) = 42;
  EXPECT_THAT(error_message([&] { (void)mesh_closedness(m, "crate"); }),
              AllOf(HasSubstr("crate"), HasSubstr("face 3"), HasSubstr("vertex 42"),
                    HasSubstr("8 vertices")));
  m = box_mesh({0.1, 0.1, 0.1});
  m.faces(2, 5) = m.faces(1, 5);
  EXPECT_THAT(error_message([&] { (void)mesh_closedness(m, "crate"); }),
              AllOf(HasSubstr("crate"), HasSubstr("face 5"), HasSubstr("degenerate")));
  m = box_mesh({0.1, 0.1, 0.1});
  m.vertices(1, 2) = std::nan("");
  EXPECT_THAT(error_message([&] { (void)mesh_closedness(m, "crate"); }),
              AllOf(HasSubstr("crate"), HasSubstr("vertices"), HasSubstr("nan")));
}

// ---- solid and surface fill -------------------------------------------------------------------

TEST(MeshFill, SolidBoxEqualsTheAnalyticBoxRasterization) {
  Rng rng(3);
  for (int trial = 0; trial < 3; ++trial) {
    const Vector3d size(0.17, 0.11, 0.07);
    const Pose<double> X_W_O = posed(test::random_rotation(rng), {0.01, -0.02, 0.015});
    const Pose<double> X_W_G = posed(test::random_rotation(rng), {0.005, 0.0, -0.01});
    OccupancyGrid<double> from_mesh(cube_spec(0.16, 0.01, X_W_G)),
        from_box(cube_spec(0.16, 0.01, X_W_G));
    const MeshRasterStats stats =
        add_mesh(from_mesh, box_mesh(size), X_W_O, MeshFill::kSolid, "box");
    const Box<double> box(X_W_O, size);
    const RasterStats ref = from_box.add(box);
    EXPECT_EQ(mismatches(from_mesh, from_box, box), 0) << "trial " << trial;
    EXPECT_NEAR(static_cast<double>(stats.marked), static_cast<double>(ref.marked), 2.0);
    EXPECT_GT(stats.marked, 0.17 * 0.11 * 0.07 / 1e-6);  // at least the volume in voxels
    EXPECT_FALSE(stats.touches_border);
    EXPECT_EQ(stats.fallback_rows, 0);
    EXPECT_GT(stats.crossings, 0);
    // The centre and the voxels around it are inside.
    const auto c = test::voxel_of(from_mesh.geometry(), X_W_O.p);
    EXPECT_TRUE(from_mesh.occupied(c(0), c(1), c(2)));
  }
}

TEST(MeshFill, SolidFillEqualsTheBruteForceExactReference) {
  Rng rng(5);
  const std::vector<Mesh> meshes = {test::icosahedron(0.09),
                                    test::tetrahedron({-0.08, -0.06, -0.05}, {0.09, -0.04, -0.03},
                                                      {0.0, 0.1, -0.04}, {0.01, 0.0, 0.1}),
                                    test::octahedron(0.08)};
  for (std::size_t n = 0; n < meshes.size(); ++n) {
    const Pose<double> X_W_O = posed(test::random_rotation(rng), {0.003, -0.004, 0.002});
    const Pose<double> X_W_G = posed(test::random_rotation(rng), {0.0, 0.002, 0.0});
    OccupancyGrid<double> fast(cube_spec(0.13, 0.01, X_W_G)),
        reference(cube_spec(0.13, 0.01, X_W_G));
    const MeshRasterStats stats = add_mesh(fast, meshes[n], X_W_O, MeshFill::kSolid, "mesh");
    const MeshSdf<double> exact(meshes[n], X_W_O);
    reference.add(exact);  // per voxel over all faces: the definition of the conservative rule
    EXPECT_EQ(mismatches(fast, reference, exact), 0) << "mesh " << n;
    EXPECT_GT(reference.occupied_count(), 1000) << "mesh " << n;
    EXPECT_EQ(stats.fallback_rows, 0) << "mesh " << n;
  }
}

TEST(MeshFill, IcosahedronCountLiesBetweenItsInscribedAndCircumscribedSpheres) {
  const double r = 0.1, h = 0.01;
  const double inradius = r * 0.7946544722917661;  // of a regular icosahedron
  OccupancyGrid<double> ico(cube_spec(0.15, h)), outer(cube_spec(0.15, h)),
      inner(cube_spec(0.15, h));
  const Pose<double> X = posed(
      Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix(), {0.002, 0, 0});
  add_mesh(ico, test::icosahedron(r), X, MeshFill::kSolid, "icosahedron");
  outer.add(Sphere<double>(X.p, r));
  inner.add(Sphere<double>(X.p, inradius));
  EXPECT_LT(ico.occupied_count(), outer.occupied_count());
  EXPECT_GT(ico.occupied_count(), inner.occupied_count());
  // The voxels whose centre is inside match the icosahedron's volume (sampling error ~ surface).
  const double volume = 5.0 / 12.0 * (3 + std::sqrt(5.0)) * std::pow(r / 0.9510565162951535, 3);
  Index inside = 0;
  const MeshSdf<double> exact(test::icosahedron(r), X);
  const GridGeometry<double>& g = ico.geometry();
  for (Index k = 0; k < g.dims()(2); ++k)
    for (Index j = 0; j < g.dims()(1); ++j)
      for (Index i = 0; i < g.dims()(0); ++i) inside += exact.distance(g.centre_W(i, j, k)) < 0;
  EXPECT_NEAR(inside * h * h * h, volume, 0.03 * volume);
}

TEST(MeshFill, RowsThroughVerticesAndEdgesFillCorrectly) {
  // Vertices exactly on voxel centres and edges along rows: every row here meets vertices or
  // edges, which a naive ray test counts twice or not at all.
  const double h = 0.01;
  OccupancyGrid<double> grid(cube_spec(0.1, h));
  const Vector3d centre = grid.geometry().centre_W(10, 10, 10);
  const Mesh octa = test::octahedron(6 * h, centre);
  const MeshRasterStats stats =
      add_mesh(grid, octa, Pose<double>::identity(), MeshFill::kSolid, "octahedron");
  EXPECT_EQ(stats.fallback_rows, 0);
  OccupancyGrid<double> reference(cube_spec(0.1, h));
  const MeshSdf<double> exact(octa, Pose<double>::identity());
  reference.add(exact);
  EXPECT_EQ(mismatches(grid, reference, exact), 0);

  // An axis-aligned box whose faces and vertices lie on planes and rows of voxel centres.
  OccupancyGrid<double> boxes(cube_spec(0.1, h)), box_ref(cube_spec(0.1, h));
  const Vector3d size(8 * h, 6 * h, 4 * h);
  const Pose<double> X{Matrix3<double>::Identity(), grid.geometry().centre_W(10, 10, 10)};
  const MeshRasterStats s2 = add_mesh(boxes, box_mesh(size), X, MeshFill::kSolid, "box");
  EXPECT_EQ(s2.fallback_rows, 0);
  box_ref.add(Box<double>(X, size));
  EXPECT_EQ(mismatches(boxes, box_ref, Box<double>(X, size)), 0);
  // Its interior: the 9 x 7 x 5 centres inside or on the faces, and the conservative shell.
  EXPECT_EQ(boxes.occupied_count(), box_ref.occupied_count());
}

TEST(MeshFill, OverlappingClosedShellsFillTheirUnion) {
  // Two overlapping cubes in one mesh (CAD exports often look like this): the nonzero winding
  // rule fills the overlap that a parity rule would leave empty.
  Mesh a = box_mesh({0.1, 0.1, 0.1}), b = box_mesh({0.1, 0.1, 0.1});
  b.vertices.colwise() += Vector3d(0.05, 0.03, 0.02);
  Mesh both;
  both.vertices.resize(3, 16);
  both.vertices << a.vertices, b.vertices;
  both.faces.resize(3, 24);
  both.faces << a.faces, (b.faces.array() + 8).matrix();
  const Pose<double> X =
      posed(Eigen::AngleAxisd(0.4, Vector3d(0, 1, 1).normalized()).toRotationMatrix(),
            {0.001, 0.002, 0.003});
  OccupancyGrid<double> grid(cube_spec(0.16, 0.01)), reference(cube_spec(0.16, 0.01));
  add_mesh(grid, both, X, MeshFill::kSolid, "two_cubes");
  PrimitiveUnion<double> u;
  u.add(Box<double>(X, {0.1, 0.1, 0.1}));
  u.add(Box<double>(X * Pose<double>{Matrix3<double>::Identity(), {0.05, 0.03, 0.02}},
                    {0.1, 0.1, 0.1}));
  reference.add(u);
  EXPECT_EQ(mismatches(grid, reference, u), 0);
  const auto overlap = test::voxel_of(grid.geometry(), X * Vector3d(0.025, 0.015, 0.01));
  EXPECT_TRUE(grid.occupied(overlap(0), overlap(1), overlap(2)));
}

TEST(MeshFill, SurfaceFillOfAnOpenMeshMarksOnlyTheShell) {
  const Mesh open =
      test::first_faces(box_mesh({0.12, 0.12, 0.12}), 10);  // the last side (+z) removed
  ASSERT_FALSE(mesh_closedness(open).closed);
  OccupancyGrid<double> grid(cube_spec(0.1, 0.01));
  const MeshRasterStats stats =
      add_mesh(grid, open, Pose<double>::identity(), MeshFill::kSurface, "open_box");
  EXPECT_GT(stats.marked, 0);
  EXPECT_EQ(stats.crossings, 0);
  const GridGeometry<double>& g = grid.geometry();
  const auto centre = test::voxel_of(g, Vector3d(0.001, 0.001, 0.001));
  EXPECT_FALSE(grid.occupied(centre(0), centre(1), centre(2)));  // 6 cm from every wall
  // Every marked voxel is within the marking radius of the remaining triangles and vice versa.
  EXPECT_EQ(surface_mismatches(grid, open, Pose<double>::identity()), 0);
}

TEST(MeshFill, SliverTrianglesInAPosedGridMatchTheBruteForceRule) {
  // Long thin triangles across the grid in random directions: their candidate voxels come from
  // per-row slices, not from their (large) bounding boxes; none may be missed.
  Rng rng(31);
  std::vector<Vector3d> v;
  std::vector<std::array<int, 3>> f;
  for (int t = 0; t < 12; ++t) {
    const Vector3d a(rng.uniform(-0.14, 0.14), rng.uniform(-0.14, 0.14), rng.uniform(-0.14, 0.14));
    const Vector3d b(rng.uniform(-0.14, 0.14), rng.uniform(-0.14, 0.14), rng.uniform(-0.14, 0.14));
    const Vector3d side =
        (b - a).cross(Vector3d(rng.normal(), rng.normal(), rng.normal())).normalized();
    const int k = static_cast<int>(v.size());
    v.insert(v.end(), {a, b, 0.5 * (a + b) + rng.uniform(0.0005, 0.02) * side});
    f.push_back({k, k + 1, k + 2});
  }
  const Mesh slivers = test::make_mesh(v, f);
  const Pose<double> X_W_O = posed(test::random_rotation(rng), {0.004, 0.003, -0.002});
  OccupancyGrid<double> grid(cube_spec(0.2, 0.01, posed(test::random_rotation(rng), {0, 0, 0})));
  const MeshRasterStats stats = add_mesh(grid, slivers, X_W_O, MeshFill::kSurface, "slivers");
  EXPECT_GT(stats.marked, 500);
  EXPECT_EQ(surface_mismatches(grid, slivers, X_W_O), 0);
}

TEST(MeshFill, SolidFillOfAnOpenMeshIsAnErrorNamingTheMesh) {
  const Mesh open = test::first_faces(box_mesh({0.12, 0.12, 0.12}), 11);
  OccupancyGrid<double> grid(cube_spec(0.1, 0.01));
  EXPECT_THAT(
      error_message(
          [&] { add_mesh(grid, open, Pose<double>::identity(), MeshFill::kSolid, "lid_missing"); }),
      AllOf(HasSubstr("lid_missing"), HasSubstr("not a closed mesh"), HasSubstr("surface")));
  EXPECT_EQ(grid.occupied_count(), 0);  // checked before anything is marked
}

TEST(MeshFill, ThinSheetsAreMarkedConservatively) {
  // A 2 mm slab (closed, solid) and a zero-thickness sheet (two triangles, surface), both tilted,
  // in 1 cm voxels: every point sampled on or in them lies in a marked voxel.
  Rng rng(11);
  const Pose<double> X =
      posed(Eigen::AngleAxisd(0.7, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix(),
            {0.0031, -0.0017, 0.0043});
  OccupancyGrid<double> slab_grid(cube_spec(0.2, 0.01)), sheet_grid(cube_spec(0.2, 0.01));
  add_mesh(slab_grid, box_mesh({0.25, 0.18, 0.002}), X, MeshFill::kSolid, "slab");
  const Mesh sheet =
      test::make_mesh({{-0.12, -0.09, 0}, {0.12, -0.09, 0}, {0.12, 0.09, 0}, {-0.12, 0.09, 0}},
                      {{0, 1, 2}, {0, 2, 3}});
  add_mesh(sheet_grid, sheet, X, MeshFill::kSurface, "sheet");
  Index missed_slab = 0, missed_sheet = 0;
  for (int s = 0; s < 4000; ++s) {
    const Vector3d q(rng.uniform(-0.125, 0.125), rng.uniform(-0.09, 0.09),
                     rng.uniform(-0.001, 0.001));
    const auto v = test::voxel_of(slab_grid.geometry(), X * q);
    missed_slab += !slab_grid.occupied(v(0), v(1), v(2));
    const Vector3d on(std::clamp(q.x(), -0.12, 0.12), q.y(), 0.0);
    const auto w = test::voxel_of(sheet_grid.geometry(), X * on);
    missed_sheet += !sheet_grid.occupied(w(0), w(1), w(2));
  }
  EXPECT_EQ(missed_slab, 0);
  EXPECT_EQ(missed_sheet, 0);
  // A thin sheet gets a band a few voxels thick, not a whole region.
  EXPECT_LT(sheet_grid.occupied_count(), 0.25 * 0.18 / 1e-4 * 4);
}

TEST(MeshFill, TouchesBorderIsReportedAsForPrimitives) {
  const Vector3d size(0.1, 0.1, 0.1);
  for (const double x :
       {0.0, 0.093, 0.12}) {  // inside, reaching the outer layer, cut by the border
    const Pose<double> X{Matrix3<double>::Identity(), {x, 0.001, -0.002}};
    OccupancyGrid<double> mesh_grid(cube_spec(0.15, 0.01)), box_grid(cube_spec(0.15, 0.01));
    const MeshRasterStats m = add_mesh(mesh_grid, box_mesh(size), X, MeshFill::kSolid, "box");
    const RasterStats b = box_grid.add(Box<double>(X, size));
    EXPECT_EQ(m.touches_border, b.touches_border) << "x = " << x;
    EXPECT_EQ(m.touches_border, x > 0.05) << "x = " << x;
    EXPECT_EQ(mismatches(mesh_grid, box_grid, Box<double>(X, size)), 0) << "x = " << x;
  }
  // Entirely outside the grid: nothing is marked.
  OccupancyGrid<double> grid(cube_spec(0.15, 0.01));
  const MeshRasterStats far =
      add_mesh(grid, box_mesh(size), Pose<double>{Matrix3<double>::Identity(), {1, 1, 1}},
               MeshFill::kSolid, "far");
  EXPECT_EQ(far.marked, 0);
  EXPECT_EQ(grid.occupied_count(), 0);
}

TEST(MeshFill, FieldNearAFilledMeshAgreesWithTheAnalyticBoxWithinTheDocumentedBounds) {
  // collision/README.md "Accuracy at h = 1 cm": over-estimate <= 0.45 h, under-estimate <= 2 h.
  const double h = 0.01;
  Rng rng(17);
  const Vector3d size(0.22, 0.14, 0.09);
  const Pose<double> X = posed(test::random_rotation(rng), {0.01, 0.0, -0.01});
  OccupancyGrid<double> grid(cube_spec(0.25, h, posed(test::random_rotation(rng), {0, 0, 0})));
  ASSERT_FALSE(add_mesh(grid, box_mesh(size), X, MeshFill::kSolid, "box").touches_border);
  const VoxelSdf<double> field(grid);
  const Box<double> box(X, size);
  double over = -1, under = -1;
  int samples = 0;
  while (samples < 3000) {
    const Vector3d p(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2));
    const double d = box.distance(p);
    if (std::abs(d) >= 0.1) continue;
    ++samples;
    const double e = field.distance(p) - d;
    over = std::max(over, e);
    under = std::max(under, -e);
  }
  EXPECT_LE(over, 0.45 * h);
  EXPECT_LE(under, 2.0 * h);
  EXPECT_GT(under, 0.3 * h);  // the conservative bias is there (the test is not vacuous)
}

// ---- exact mesh SDF ---------------------------------------------------------------------------

TEST(MeshSdf, EqualsTheAnalyticBoxDistanceAndGradient) {
  Rng rng(23);
  const Vector3d size(0.3, 0.2, 0.1);
  const Pose<double> X = posed(test::random_rotation(rng), {0.1, -0.2, 0.3});
  const MeshSdf<double> mesh(box_mesh(size), X, "box");
  const Box<double> box(X, size);
  EXPECT_TRUE(mesh.bounds().isApprox(box.bounds(), 1e-12));
  for (int s = 0; s < 500; ++s) {
    const Vector3d p =
        X * Vector3d(rng.uniform(-0.3, 0.3), rng.uniform(-0.25, 0.25), rng.uniform(-0.2, 0.2));
    Vector3d g_mesh, g_box;
    const double d_mesh = mesh.distance(p, &g_mesh), d_box = box.distance(p, &g_box);
    EXPECT_NEAR(d_mesh, d_box, 1e-12);
    if (d_box > 1e-6) {
      EXPECT_LT((g_mesh - g_box).norm(), 1e-9);  // outside: unique nearest point
    }
  }
  EXPECT_LT(mesh.distance(X.p), 0);
  EXPECT_NEAR(mesh.distance(X.p), -0.05, 1e-12);
}

TEST(MeshSdf, RejectsAnOpenMesh) {
  const Mesh open = test::first_faces(box_mesh({0.1, 0.1, 0.1}), 11);
  EXPECT_THAT(error_message([&] { MeshSdf<double>(open, Pose<double>::identity(), "bowl"); }),
              AllOf(HasSubstr("bowl"), HasSubstr("not a closed mesh")));
}

// ---- the environment field of a scene ---------------------------------------------------------

Scene<double> small_scene() {
  Scene<double> s;
  s.name = "bench";
  s.source = "/tmp/bench.json";
  s.region = Eigen::AlignedBox<double, 3>(Vector3d(-0.3, -0.3, -0.2), Vector3d(0.3, 0.3, 0.4));
  s.resolution = 0.02;
  s.environment_margin = 0.04;
  SceneObject<double> top;
  top.name = "top";
  top.shape = SceneShape::kBox;
  top.size = {0.3, 0.3, 0.03};
  top.X_W_O.p = {0.05, 0, 0.1};
  SceneObject<double> ball;
  ball.name = "ball";
  ball.shape = SceneShape::kSphere;
  ball.size = {0.05, 0, 0};
  ball.X_W_O.p = {-0.1, 0.1, 0.2};
  SceneObject<double> can;
  can.name = "can";
  can.shape = SceneShape::kCylinder;
  can.size = {0.03, 0.1, 0};
  can.X_W_O.p = {0.1, -0.1, 0.2};
  SceneObject<double> bar;
  bar.name = "bar";
  bar.shape = SceneShape::kCapsule;
  bar.size = {0.02, 0.15, 0};
  bar.X_W_O = {Eigen::AngleAxisd(1.2, Vector3d::UnitX()).toRotationMatrix(), {0.0, 0.0, 0.25}};
  SceneObject<double> block;
  block.name = "block";
  block.shape = SceneShape::kMesh;
  block.mesh = test::icosahedron(0.06);
  block.mesh_file = "icosahedron.stl";
  block.X_W_O.p = {-0.1, -0.1, 0.0};
  s.objects = {top, ball, can, bar, block};
  return s;
}

TEST(SceneField, BuildsTheEnvironmentFieldWithItsMarginAndTimings) {
  const Scene<double> scene = small_scene();
  const EnvironmentField<double> field = build_environment_field(scene);
  EXPECT_STREQ(field.name(), "environment");
  EXPECT_EQ(field.margin(), 0.04);
  EXPECT_EQ(field.sdf().resolution(), 0.02);
  EXPECT_TRUE((field.sdf().geometry().dims() == GridDims(30, 30, 30)).all());
  EXPECT_TRUE(field.bounds().isApprox(scene.region));
  EXPECT_EQ(field.stats().voxels, 27000);
  EXPECT_GT(field.stats().occupied, 0);
  EXPECT_GE(field.stats().rasterize_ms, 0.0);
  EXPECT_GT(field.stats().edt_ms, 0.0);
  ASSERT_EQ(field.objects().size(), 5u);
  for (const auto& o : field.objects()) {
    EXPECT_GT(o.marked, 0) << o.name;
    EXPECT_FALSE(o.touches_border) << o.name;
  }
  // Inside every object, and within the documented bounds of the exact union elsewhere.
  for (const auto& o : scene.objects) EXPECT_LT(field.distance(o.X_W_O.p), 0) << o.name;
  const PrimitiveUnion<double> exact = scene_primitive_union(scene);
  const MeshSdf<double> block(scene.objects[4].mesh, scene.objects[4].X_W_O);
  Rng rng(29);
  for (int s = 0; s < 500; ++s) {
    const Vector3d p(rng.uniform(-0.25, 0.25), rng.uniform(-0.25, 0.25), rng.uniform(-0.15, 0.35));
    const double d = std::min(exact.distance(p), block.distance(p));
    EXPECT_LE(field.distance(p) - d, 0.45 * 0.02) << p.transpose();
    EXPECT_GE(field.distance(p) - d, -2.0 * 0.02) << p.transpose();
  }
  // The grid's lower bounds pass through when VoxelSdf has them.
  if constexpr (requires(const EnvironmentField<double>& e, const Vector3d& p) {
                  e.lower_bound(p);
                }) {
    for (int s = 0; s < 100; ++s) {
      const Vector3d p(rng.uniform(-0.25, 0.25), rng.uniform(-0.25, 0.25),
                       rng.uniform(-0.15, 0.35));
      EXPECT_LE(field.lower_bound(p), field.distance(p));
      EXPECT_EQ(field.lower_bound(p), field.sdf().lower_bound(p));
    }
  }
  // A coarser field on request.
  EXPECT_TRUE(
      (build_environment_field(scene, 0.04).sdf().geometry().dims() == GridDims(15, 15, 15)).all());
}

TEST(SceneField, PrimitiveUnionIsExactAndLeavesMeshesOut) {
  const Scene<double> scene = small_scene();
  const PrimitiveUnion<double> u = scene_primitive_union(scene);
  ASSERT_EQ(u.size(), 4u);
  const Box<double> top(scene.objects[0].X_W_O, scene.objects[0].size);
  EXPECT_NEAR(u.distance(Vector3d(0.15, 0.1, 0.05)), top.distance(Vector3d(0.15, 0.1, 0.05)),
              1e-15);
  EXPECT_NEAR(top.distance(Vector3d(0.15, 0.1, 0.05)), 0.035, 1e-15);
  EXPECT_NEAR(u.distance(Vector3d(-0.1, 0.1, 0.2)), -0.05, 1e-15);  // the ball's centre
  EXPECT_NEAR(u.distance(Vector3d(0.1, -0.1, 0.2)), -0.03, 1e-15);  // the can's axis
  EXPECT_GT(u.distance(scene.objects[4].X_W_O.p), 0);               // the mesh is not in it
  EXPECT_THAT(error_message([&] { (void)scene_primitive(scene, 4); }),
              AllOf(HasSubstr("scene 'bench'"), HasSubstr("object 'block' (objects[4])"),
                    HasSubstr("shape")));
}

TEST(SceneField, BorderCutIsAnErrorNamingSceneFileAndObject) {
  Scene<double> scene = small_scene();
  scene.objects[0].size = {0.7, 0.3, 0.03};  // wider than the region
  EXPECT_THAT(
      error_message([&] { build_environment_field(scene); }),
      AllOf(HasSubstr("scene 'bench' (/tmp/bench.json)"), HasSubstr("object 'top' (objects[0])"),
            HasSubstr("border"), HasSubstr("border_cut_allowed")));
  scene.objects[0].border_cut_allowed = true;
  const EnvironmentField<double> field = build_environment_field(scene);
  EXPECT_TRUE(field.objects()[0].touches_border);
  EXPECT_LT(field.distance(Vector3d(0.28, 0, 0.1)), 0);

  // A mesh reaching the border, the same way.
  scene = small_scene();
  scene.objects[4].X_W_O.p = {-0.27, -0.1, 0.0};
  EXPECT_THAT(error_message([&] { build_environment_field(scene); }),
              AllOf(HasSubstr("/tmp/bench.json"), HasSubstr("object 'block' (objects[4])"),
                    HasSubstr("border_cut_allowed")));
  scene.objects[4].border_cut_allowed = true;
  EXPECT_NO_THROW(build_environment_field(scene));
}

TEST(SceneField, ObjectEntirelyOutsideTheRegionIsAnError) {
  Scene<double> scene = small_scene();
  scene.objects[1].X_W_O.p = {2.0, 0.0, 0.0};
  scene.objects[1].border_cut_allowed = true;  // no cut to allow: it is not in the region at all
  EXPECT_THAT(error_message([&] { build_environment_field(scene); }),
              AllOf(HasSubstr("/tmp/bench.json"), HasSubstr("object 'ball' (objects[1])"),
                    HasSubstr("entirely outside the region")));
}

TEST(SceneField, BadObjectsAndScenesNameSceneObjectAndField) {
  Scene<double> scene = small_scene();
  scene.objects[2].size = {0.03, -0.1, 0};
  EXPECT_THAT(error_message([&] { build_environment_field(scene); }),
              AllOf(HasSubstr("/tmp/bench.json"), HasSubstr("object 'can' (objects[2])"),
                    HasSubstr("length")));
  scene = small_scene();
  scene.objects[4].mesh = test::first_faces(scene.objects[4].mesh, 19);  // open, and not a surface
  EXPECT_THAT(error_message([&] { build_environment_field(scene); }),
              AllOf(HasSubstr("/tmp/bench.json"), HasSubstr("object 'block' (objects[4])"),
                    HasSubstr("not a closed mesh")));
  scene.objects[4].surface = true;
  EXPECT_NO_THROW(build_environment_field(scene));
  scene = small_scene();
  scene.resolution = 0;
  EXPECT_THAT(error_message([&] { build_environment_field(scene); }),
              AllOf(HasSubstr("/tmp/bench.json"), HasSubstr("resolution")));
  scene = small_scene();
  scene.objects[3].name = "top";
  EXPECT_THAT(
      error_message([&] { build_environment_field(scene); }),
      AllOf(HasSubstr("object 'top' (objects[3])"), HasSubstr("duplicate"), HasSubstr("name")));
  scene = small_scene();
  scene.environment_margin = -0.01;
  EXPECT_THAT(error_message([&] { build_environment_field(scene); }),
              HasSubstr("environment_margin"));
}

}  // namespace
}  // namespace motiongen::collision
