// Distance fields: SDF build time for a shelf-like scene at 1 cm over a 2 x 2 x 1.5 m region
// (thesis ch. 4.5.1 reports 0.32 s on an i7-6700HQ for its shelf), and the query of 112 points
// (the Centauro sphere count) with and without gradients, against the analytic union.
//
// The environment field of examples/scenes/shelf_hard.json (1 cm, 2 x 2 x 2 m, 8 M voxels) is
// built three ways in the same run (issue 13): `BM_ShelfHardBuild_Before` is the build as it was
// before the threaded EDT (its code copied below, namespace `before`), `BM_ShelfHardBuild/T` is
// build_environment_field on T threads. Wall-clock times (UseRealTime); counters split them into
// rasterization and EDT. Compare the medians of --benchmark_repetitions runs.
#include <chrono>
#include <cstdint>
#include <limits>
#include <vector>

#include <benchmark/benchmark.h>

#include "motiongen/collision/collision.hpp"
#include "motiongen/core/rng.hpp"
#if MOTIONGEN_BENCH_SCENE_FILE
#include "motiongen/collision/scene_file.hpp"
#endif

namespace {

using namespace motiongen;
using namespace motiongen::collision;
using Eigen::Vector3d;

// Four 40 x 40 x 40 cm cells with 4 cm walls, 0.7 m in front of the robot, plus a table top.
PrimitiveUnion<double> shelf() {
  PrimitiveUnion<double> scene;
  auto box = [&](Vector3d centre, Vector3d size) { scene.add(Box<double>(Pose<double>{Matrix3<double>::Identity(), centre}, size)); };
  const double x0 = 0.9, wall = 0.04, cell = 0.4, width = 2 * cell + 3 * wall, z0 = 0.5;
  for (int i = 0; i < 3; ++i) {  // three horizontal boards
    box({x0, 0.0, z0 + i * (cell + wall)}, {cell + wall, width, wall});
    box({x0, -0.5 * width + 0.5 * wall + i * (cell + wall), z0 + 0.5 * (cell + wall)}, {cell + wall, wall, cell + 2 * wall});
    box({x0, -0.5 * width + 0.5 * wall + i * (cell + wall), z0 + 1.5 * (cell + wall)}, {cell + wall, wall, cell + 2 * wall});
  }
  box({x0 + 0.5 * (cell + wall), 0.0, z0 + cell + wall}, {wall, width, 2 * cell + 3 * wall});  // back wall
  box({0.6, 0.0, 0.3}, {0.6, 1.2, 0.04});                                                       // table top
  return scene;
}

GridSpec<double> workspace(double h) {
  return {Pose<double>{}, Vector3d(-0.2, -1.0, 0.0), Vector3d(1.8, 1.0, 1.5), h};  // 2 x 2 x 1.5 m
}

void BM_SdfBuild_Shelf1cm(benchmark::State& state) {
  const PrimitiveUnion<double> scene = shelf();
  for (auto _ : state) {
    OccupancyGrid<double> grid(workspace(0.01));
    grid.add(scene);
    VoxelSdf<double> field(grid);
    benchmark::DoNotOptimize(field.values().data());
  }
  state.counters["voxels"] = double(OccupancyGrid<double>(workspace(0.01)).geometry().voxel_count());
}
BENCHMARK(BM_SdfBuild_Shelf1cm)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_SdfBuild_EdtOnly1cm(benchmark::State& state) {
  OccupancyGrid<double> grid(workspace(0.01));
  grid.add(shelf());
  for (auto _ : state) {
    auto values = signed_distance_transform(grid.occupancy(), grid.geometry().dims());
    benchmark::DoNotOptimize(values.data());
  }
}
BENCHMARK(BM_SdfBuild_EdtOnly1cm)->Unit(benchmark::kMillisecond)->Iterations(5);

// ---- The environment field of shelf_hard.json -------------------------------------------------

const Scene<double>& shelf_hard() {
#if MOTIONGEN_BENCH_SCENE_FILE
  static const Scene<double> scene = load_scene(std::string(MOTIONGEN_MODELS_DIR) + "/../scenes/shelf_hard.json");
#else
  // Without the scene-file reader: the file's seven boxes (examples/scenes/shelf_hard.json).
  static const Scene<double> scene = [] {
    Scene<double> sc;
    sc.name = "shelf_hard";
    sc.region = AlignedBox3<double>(Vector3d(-0.5, -1.0, -0.7), Vector3d(1.5, 1.0, 1.3));
    auto box = [&](const char* name, Vector3d size, Vector3d xyz) {
      SceneObject<double> o;
      o.name = name;
      o.size = size;
      o.X_W_O.p = xyz;
      sc.objects.push_back(o);
    };
    box("shelf_back", {0.04, 0.92, 0.92}, {0.97, 0, 0.35});
    box("shelf_bottom", {0.4, 0.92, 0.04}, {0.75, 0, -0.09});
    box("shelf_middle", {0.4, 0.92, 0.04}, {0.75, 0, 0.35});
    box("shelf_top", {0.4, 0.92, 0.04}, {0.75, 0, 0.79});
    box("shelf_wall_left", {0.4, 0.04, 0.84}, {0.75, 0.44, 0.35});
    box("shelf_wall_centre", {0.4, 0.04, 0.84}, {0.75, 0, 0.35});
    box("shelf_wall_right", {0.4, 0.04, 0.84}, {0.75, -0.44, 0.35});
    return sc;
  }();
#endif
  return scene;
}

// The build before issue 13, kept here to be timed beside the new one: the serial FH transform
// of every line of both signs, then the scaling, a copy into the sample buffer and the serial
// lower-bound table (verbatim from edt.hpp, voxel_sdf.hpp and scene_field.hpp of 52bc0ad).
namespace before {

void fh_transform_1d(float* data, Index n, Index stride, double* f, Index* v, double* z) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (Index q = 0; q < n; ++q) f[q] = data[q * stride];
  Index k = -1;
  for (Index q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    const double fq = f[q] + double(q) * double(q);
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    double s = (fq - (f[v[k]] + double(v[k]) * double(v[k]))) / (2.0 * double(q - v[k]));
    while (s <= z[k]) {
      --k;
      s = (fq - (f[v[k]] + double(v[k]) * double(v[k]))) / (2.0 * double(q - v[k]));
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) return;
  Index j = 0;
  for (Index q = 0; q < n; ++q) {
    while (z[j + 1] < double(q)) ++j;
    const double dq = double(q - v[j]);
    data[q * stride] = static_cast<float>(dq * dq + f[v[j]]);
  }
}

void squared_distance_transform(std::vector<float>& f, const GridDims& dims) {
  const Index n_max = dims.maxCoeff();
  std::vector<double> f_line(static_cast<std::size_t>(n_max)), z(static_cast<std::size_t>(n_max + 1));
  std::vector<Index> v(static_cast<std::size_t>(n_max));
  const Index nx = dims(0), ny = dims(1), nz = dims(2);
  for (Index zi = 0; zi < nz; ++zi)
    for (Index y = 0; y < ny; ++y)
      fh_transform_1d(f.data() + nx * (y + ny * zi), nx, 1, f_line.data(), v.data(), z.data());
  for (Index zi = 0; zi < nz; ++zi)
    for (Index x = 0; x < nx; ++x)
      fh_transform_1d(f.data() + x + nx * ny * zi, ny, nx, f_line.data(), v.data(), z.data());
  for (Index y = 0; y < ny; ++y)
    for (Index x = 0; x < nx; ++x)
      fh_transform_1d(f.data() + x + nx * y, nz, nx * ny, f_line.data(), v.data(), z.data());
}

std::vector<float> signed_distance_transform(const std::vector<std::uint8_t>& occupied, const GridDims& dims) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const std::size_t n = occupied.size();
  std::vector<float> out(n), in(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = occupied[i] ? 0.0f : kInf;
    in[i] = occupied[i] ? kInf : 0.0f;
  }
  squared_distance_transform(out, dims);
  squared_distance_transform(in, dims);
  const double cap = std::sqrt(double(dims(0) * dims(0) + dims(1) * dims(1) + dims(2) * dims(2)));
  for (std::size_t i = 0; i < n; ++i) {
    if (occupied[i]) {
      const double d = in[i] == kInf ? cap : std::sqrt(double(in[i])) - 0.5;
      out[i] = static_cast<float>(-d);
    } else {
      const double d = out[i] == kInf ? cap : std::sqrt(double(out[i])) - 0.5;
      out[i] = static_cast<float>(d);
    }
  }
  return out;
}

// VoxelSdf's constructor before: the EDT, metres, the sample buffer, the 4^3 block minima and
// the border minimum; returns the samples and the table.
struct Field {
  collision::detail::SampleBuffer values;
  std::vector<float> block_min;
  float border_min = 0;
};

Field voxel_sdf(const OccupancyGrid<double>& grid) {
  const GridDims& n = grid.geometry().dims();
  Field field;
  {
    std::vector<float> v = signed_distance_transform(grid.occupancy(), n);
    const float h = static_cast<float>(grid.geometry().resolution());
    for (auto& x : v) x *= h;
    field.values = collision::detail::SampleBuffer(v);
  }
  const Index B = 4;
  GridDims bd;
  for (int a = 0; a < 3; ++a) bd(a) = (n(a) - 2) / B + 1;
  field.block_min.assign(static_cast<std::size_t>(bd.prod()), 0.0f);
  for (Index bz = 0; bz < bd(2); ++bz)
    for (Index by = 0; by < bd(1); ++by)
      for (Index bx = 0; bx < bd(0); ++bx) {
        float m = std::numeric_limits<float>::infinity();
        const Index z1 = std::min(n(2) - 1, B * bz + B), y1 = std::min(n(1) - 1, B * by + B);
        const Index x1 = std::min(n(0) - 1, B * bx + B);
        for (Index k = B * bz; k <= z1; ++k)
          for (Index j = B * by; j <= y1; ++j) {
            const float* row = field.values.data() + grid.geometry().index(0, j, k);
            for (Index i = B * bx; i <= x1; ++i) m = std::min(m, row[i]);
          }
        field.block_min[static_cast<std::size_t>(bx + bd(0) * (by + bd(1) * bz))] = m;
      }
  float m = std::numeric_limits<float>::infinity();
  for (Index k = 0; k < n(2); ++k)
    for (Index j = 0; j < n(1); ++j)
      for (Index i = 0; i < n(0); ++i) {
        if (!(i == 0 || j == 0 || k == 0 || i == n(0) - 1 || j == n(1) - 1 || k == n(2) - 1)) {
          i = n(0) - 2;
          continue;
        }
        m = std::min(m, field.values[static_cast<std::size_t>(grid.geometry().index(i, j, k))]);
      }
  field.border_min = m;
  return field;
}

}  // namespace before

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void BM_ShelfHardBuild_Before(benchmark::State& state) {
  const Scene<double>& scene = shelf_hard();
  double raster_ms = 0, edt_ms = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    const OccupancyGrid<double> grid = rasterize_scene(scene);
    benchmark::DoNotOptimize(grid.occupied_count());
    raster_ms += ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    before::Field field = before::voxel_sdf(grid);
    benchmark::DoNotOptimize(field.values.data());
    edt_ms += ms_since(t0);
  }
  state.counters["rasterize_ms"] = raster_ms / double(state.iterations());
  state.counters["edt_ms"] = edt_ms / double(state.iterations());
}
BENCHMARK(BM_ShelfHardBuild_Before)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_ShelfHardBuild(benchmark::State& state) {
  const Scene<double>& scene = shelf_hard();
  const FieldBuildOptions options{static_cast<int>(state.range(0))};
  double raster_ms = 0, edt_ms = 0;
  for (auto _ : state) {
    const EnvironmentField<double> field = build_environment_field(scene, options);
    benchmark::DoNotOptimize(field.sdf().values().data());
    raster_ms += field.stats().rasterize_ms;
    edt_ms += field.stats().edt_ms;
  }
  state.counters["rasterize_ms"] = raster_ms / double(state.iterations());
  state.counters["edt_ms"] = edt_ms / double(state.iterations());
}
BENCHMARK(BM_ShelfHardBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// 112 spatially coherent points (a robot's spheres lie along its arms): random walks near the shelf.
Matrix3X<double> query_points(Rng& rng) {
  Matrix3X<double> P(3, 112);
  for (Index arm = 0; arm < 2; ++arm) {
    Vector3d p(0.1, arm == 0 ? 0.3 : -0.3, 0.9);
    for (Index s = 0; s < 56; ++s) {
      p += Vector3d(rng.uniform(0.0, 0.012), rng.uniform(-0.006, 0.006), rng.uniform(-0.006, 0.006));
      P.col(arm * 56 + s) = p;
    }
  }
  return P;
}

template <bool kGradient, class F>
void run_queries(benchmark::State& state, const F& field) {
  Rng rng(1);
  std::vector<Matrix3X<double>> pool;
  for (int i = 0; i < 64; ++i) pool.push_back(query_points(rng));
  Eigen::VectorXd d(112);
  Matrix3X<double> G(3, 112);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& P = pool[k++ & 63];
    if constexpr (kGradient) field.distances(P, d, G);
    else field.distances(P, d);
    benchmark::DoNotOptimize(d.data());
    benchmark::DoNotOptimize(G.data());
  }
  state.counters["ns_per_point"] = benchmark::Counter(double(state.iterations()) * 112, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

const VoxelSdf<double>& shelf_field() {
  static const VoxelSdf<double> field = [] {
    OccupancyGrid<double> grid(workspace(0.01));
    grid.add(shelf());
    return VoxelSdf<double>(grid);
  }();
  return field;
}

void BM_VoxelQuery112(benchmark::State& state) { run_queries<false>(state, shelf_field()); }
void BM_VoxelQuery112_Gradient(benchmark::State& state) { run_queries<true>(state, shelf_field()); }
void BM_UnionQuery112(benchmark::State& state) { run_queries<false>(state, shelf()); }
void BM_UnionQuery112_Gradient(benchmark::State& state) { run_queries<true>(state, shelf()); }
BENCHMARK(BM_VoxelQuery112);
BENCHMARK(BM_VoxelQuery112_Gradient);
BENCHMARK(BM_UnionQuery112);
BENCHMARK(BM_UnionQuery112_Gradient);

}  // namespace

BENCHMARK_MAIN();
