// Distance fields: SDF build time for a shelf-like scene at 1 cm over a 2 x 2 x 1.5 m region
// (thesis ch. 4.5.1 reports 0.32 s on an i7-6700HQ for its shelf), and the query of 112 points
// (the Centauro sphere count) with and without gradients, against the analytic union.
#include <benchmark/benchmark.h>

#include "motiongen/collision/collision.hpp"
#include "motiongen/core/rng.hpp"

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
