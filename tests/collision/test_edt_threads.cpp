// The threaded EDT of issue 13 (edt.hpp, voxel_sdf.hpp, scene_field.hpp): any thread count gives
// the serial field bit for bit, and the fast serial path gives the values of the plain
// Felzenszwalb-Huttenlocher transform it replaced (every line of both signs, division form,
// kept below as the reference); bad thread counts are errors naming the entry point.
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_message.hpp"

#include "motiongen/collision/collision.hpp"
#include "motiongen/core/rng.hpp"

namespace motiongen::collision {
namespace {

using ::testing::HasSubstr;
using Eigen::Vector3d;
using motiongen::test::error_message;

// ---- The reference: the plain FH transform as it was before issue 13 --------------------------

void reference_1d(float* data, Index n, Index stride) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> f(static_cast<std::size_t>(n)), z(static_cast<std::size_t>(n + 1));
  std::vector<Index> v(static_cast<std::size_t>(n));
  for (Index q = 0; q < n; ++q) f[q] = data[q * stride];
  Index k = -1;
  for (Index q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    const double fq = f[q] + double(q) * double(q);
    if (k < 0) {
      k = 0, v[0] = q, z[0] = -kInf, z[1] = kInf;
      continue;
    }
    double s = (fq - (f[v[k]] + double(v[k]) * double(v[k]))) / (2.0 * double(q - v[k]));
    while (s <= z[k]) {
      --k;
      s = (fq - (f[v[k]] + double(v[k]) * double(v[k]))) / (2.0 * double(q - v[k]));
    }
    ++k, v[k] = q, z[k] = s, z[k + 1] = kInf;
  }
  if (k < 0) return;
  Index j = 0;
  for (Index q = 0; q < n; ++q) {
    while (z[j + 1] < double(q)) ++j;
    const double dq = double(q - v[j]);
    data[q * stride] = static_cast<float>(dq * dq + f[v[j]]);
  }
}

void reference_squared(std::vector<float>& f, const GridDims& d) {
  for (Index z = 0; z < d(2); ++z)
    for (Index y = 0; y < d(1); ++y) reference_1d(f.data() + d(0) * (y + d(1) * z), d(0), 1);
  for (Index z = 0; z < d(2); ++z)
    for (Index x = 0; x < d(0); ++x) reference_1d(f.data() + x + d(0) * d(1) * z, d(1), d(0));
  for (Index y = 0; y < d(1); ++y)
    for (Index x = 0; x < d(0); ++x) reference_1d(f.data() + x + d(0) * y, d(2), d(0) * d(1));
}

std::vector<float> reference_signed(const std::vector<std::uint8_t>& occ, const GridDims& d) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<float> out(occ.size()), in(occ.size());
  for (std::size_t i = 0; i < occ.size(); ++i) out[i] = occ[i] ? 0.0f : kInf, in[i] = occ[i] ? kInf : 0.0f;
  reference_squared(out, d);
  reference_squared(in, d);
  const double cap = std::sqrt(double(d(0) * d(0) + d(1) * d(1) + d(2) * d(2)));
  for (std::size_t i = 0; i < occ.size(); ++i) {
    const float s = occ[i] ? in[i] : out[i];
    const double v = s == kInf ? cap : std::sqrt(double(s)) - 0.5;
    out[i] = static_cast<float>(occ[i] ? -v : v);
  }
  return out;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Odd sizes, one-voxel-thick dims, lines shorter than the thread count, and a larger block.
const GridDims kShapes[] = {{17, 13, 11}, {1, 9, 7}, {9, 1, 7}, {9, 7, 1}, {8, 1, 1}, {1, 1, 1},
                            {2, 2, 2},    {5, 6, 2}, {31, 3, 17}, {3, 40, 5}, {64, 33, 21}};
const int kThreads[] = {1, 2, 3, 7, 64};

// Random occupancy of one density, or a few solid boxes (the shape of a scene: large empty runs).
std::vector<std::uint8_t> random_occupancy(Rng& rng, const GridDims& n, double density, bool boxes) {
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(n.prod()), 0);
  if (!boxes) {
    for (auto& o : occ) o = rng.uniform() < density ? 1 : 0;
    return occ;
  }
  for (int b = 0; b < 3; ++b) {
    Index lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = rng.uniform_index(n(a));
      hi[a] = std::min<Index>(n(a), lo[a] + 1 + rng.uniform_index(std::max<Index>(1, n(a) / 3)));
    }
    for (Index z = lo[2]; z < hi[2]; ++z)
      for (Index y = lo[1]; y < hi[1]; ++y)
        for (Index x = lo[0]; x < hi[0]; ++x) occ[static_cast<std::size_t>(x + n(0) * (y + n(1) * z))] = 1;
  }
  return occ;
}

TEST(EdtThreads, SignedTransformOnAnyThreadCountEqualsTheReferenceBitForBit) {
  Rng rng(13);
  int grids = 0;
  for (const auto& n : kShapes)
    for (double density : {0.0, 0.03, 0.3, 0.9, 1.0})
      for (bool boxes : {false, true}) {
        if (boxes && density != 0.03) continue;
        const std::vector<std::uint8_t> occ = random_occupancy(rng, n, density, boxes);
        const std::vector<float> ref = reference_signed(occ, n);
        for (int t : kThreads) {
          const std::vector<float> got = signed_distance_transform(occ, n, FieldBuildOptions{t});
          ASSERT_TRUE(same_bits(got, ref)) << "dims " << n.transpose() << ", density " << density << ", boxes "
                                           << boxes << ", threads " << t;
        }
        ++grids;
      }
  EXPECT_EQ(grids, 11 * 6);
}

TEST(EdtThreads, SquaredTransformOfSampledFunctionsOnAnyThreadCountEqualsTheReference) {
  // Integer samples, +inf (no site), +0 and -0 (a line of +0 is skipped, one with -0 is not).
  Rng rng(5);
  for (const auto& n : kShapes) {
    std::vector<float> f(static_cast<std::size_t>(n.prod()));
    for (auto& v : f) {
      const double u = rng.uniform();
      v = u < 0.5 ? std::numeric_limits<float>::infinity() : u < 0.6 ? -0.0f : u < 0.8 ? 0.0f
                                                                       : float(rng.uniform_index(50));
    }
    std::vector<float> ref = f;
    reference_squared(ref, n);
    for (int t : kThreads) {
      std::vector<float> got = f;
      squared_distance_transform(got, n, FieldBuildOptions{t});
      ASSERT_TRUE(same_bits(got, ref)) << "dims " << n.transpose() << ", threads " << t;
    }
  }
}

TEST(EdtThreads, VoxelSdfAndItsLowerBoundsAreTheSameOnAnyThreadCount) {
  OccupancyGrid<double> grid(GridSpec<double>{Pose<double>::identity(), Vector3d(-0.3, -0.25, -0.2),
                                              Vector3d(0.31, 0.2, 0.17), 0.01});
  grid.add(Box<double>(Pose<double>{Matrix3<double>::Identity(), {0.05, 0.0, 0.0}}, {0.2, 0.1, 0.04}));
  grid.add(Sphere<double>(Pose<double>{Matrix3<double>::Identity(), {-0.15, 0.05, 0.05}}, 0.06));
  const VoxelSdf<double> serial(grid);
  Rng rng(2);
  Matrix3X<double> P(3, 2000);
  for (Index c = 0; c < P.cols(); ++c)
    P.col(c) = Vector3d(rng.uniform(-0.31, 0.32), rng.uniform(-0.26, 0.21), rng.uniform(-0.21, 0.18));
  Eigen::VectorXd lb_serial(P.cols()), lb(P.cols());
  serial.lower_bounds(P, lb_serial);
  for (int t : {2, 3, 5, 200}) {
    const VoxelSdf<double> threaded(grid, FieldBuildOptions{t});
    ASSERT_EQ(threaded.values().size(), serial.values().size());
    EXPECT_EQ(std::memcmp(threaded.values().data(), serial.values().data(), serial.values().size() * sizeof(float)), 0)
        << "threads " << t;
    threaded.lower_bounds(P, lb);
    EXPECT_EQ(lb, lb_serial) << "threads " << t;
  }
  // Block size and options together.
  const VoxelSdf<double> blocks8(grid, 8), blocks8_threaded(grid, 8, FieldBuildOptions{2});
  blocks8.lower_bounds(P, lb_serial);
  blocks8_threaded.lower_bounds(P, lb);
  EXPECT_EQ(lb, lb_serial);
}

Scene<double> two_box_scene() {
  Scene<double> scene;
  scene.name = "two_boxes";
  scene.region = AlignedBox3<double>(Vector3d(-0.4, -0.3, -0.2), Vector3d(0.4, 0.3, 0.3));
  for (int i = 0; i < 2; ++i) {
    SceneObject<double> o;
    o.name = i == 0 ? "board" : "post";
    o.size = i == 0 ? Vector3d(0.3, 0.2, 0.03) : Vector3d(0.04, 0.04, 0.3);
    o.X_W_O.p = i == 0 ? Vector3d(0.1, 0.0, 0.0) : Vector3d(-0.2, 0.1, 0.05);
    scene.objects.push_back(o);
  }
  return scene;
}

TEST(EdtThreads, EnvironmentFieldIsTheSameOnAnyThreadCountAndRecordsIt) {
  const Scene<double> scene = two_box_scene();
  const EnvironmentField<double> serial = build_environment_field(scene);
  EXPECT_EQ(serial.stats().threads, 1);
  for (int t : {2, 4}) {
    const EnvironmentField<double> threaded = build_environment_field(scene, FieldBuildOptions{t});
    EXPECT_EQ(threaded.stats().threads, t);
    EXPECT_EQ(threaded.stats().occupied, serial.stats().occupied);
    ASSERT_EQ(threaded.sdf().values().size(), serial.sdf().values().size());
    EXPECT_EQ(std::memcmp(threaded.sdf().values().data(), serial.sdf().values().data(),
                          serial.sdf().values().size() * sizeof(float)),
              0)
        << "threads " << t;
  }
  // With a resolution too.
  const EnvironmentField<double> coarse = build_environment_field(scene, 0.02, FieldBuildOptions{2});
  EXPECT_EQ(coarse.stats().threads, 2);
  EXPECT_EQ(coarse.stats().voxels, 40 * 30 * 25);
}

TEST(EdtThreads, RejectsThreadCountsOutsideOneTo256) {
  const GridDims n(3, 3, 3);
  std::vector<float> f(27, 0.0f);
  const std::vector<std::uint8_t> occ(27, 0);
  OccupancyGrid<double> grid(GridSpec<double>{});
  const Scene<double> scene = two_box_scene();
  for (int t : {0, -2}) {
    const std::string got = "FieldBuildOptions::threads must be >= 1, got " + std::to_string(t);
    EXPECT_THAT(error_message([&] { squared_distance_transform(f, n, FieldBuildOptions{t}); }),
                AllOf(HasSubstr("squared_distance_transform: options"), HasSubstr(got)));
    EXPECT_THAT(error_message([&] { (void)signed_distance_transform(occ, n, FieldBuildOptions{t}); }),
                AllOf(HasSubstr("signed_distance_transform: options"), HasSubstr(got)));
    EXPECT_THAT(error_message([&] { VoxelSdf<double> sdf(grid, FieldBuildOptions{t}); }),
                AllOf(HasSubstr("VoxelSdf: options"), HasSubstr(got)));
    EXPECT_THAT(error_message([&] { (void)build_environment_field(scene, FieldBuildOptions{t}); }),
                AllOf(HasSubstr("scene 'two_boxes': build_environment_field: options"), HasSubstr(got)));
  }
  EXPECT_THAT(error_message([&] { (void)signed_distance_transform(occ, n, FieldBuildOptions{257}); }),
              HasSubstr("signed_distance_transform: options: FieldBuildOptions::threads must be <= 256, got 257"));
}

}  // namespace
}  // namespace motiongen::collision
