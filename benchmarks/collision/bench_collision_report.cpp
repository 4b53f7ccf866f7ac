// Collision on Centauro in the shelf scene (thesis ch. 4.4.1, 4.5.1), one run so that ratios are
// meaningful: the environment field's build at 1 cm (the thesis: 0.32 s on an i7-6700HQ); the
// per-configuration cost of 112 spheres against the environment and static-body fields (with
// exact lower bounds, every sphere exactly, with gradients), self-collision (with its pair
// counts) against brute force, the whole collision_report (one configuration and batches of K), and the same configurations checked
// exactly by FCL's broadphase (unpadded spheres against the exact scene).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

#include "motiongen/collision/collision.hpp"
#include "motiongen/collision/fcl.hpp"
#include "motiongen/collision/scene_file.hpp"
#include "motiongen/core/rng.hpp"
#include "common/centauro.hpp"

namespace {

using namespace motiongen;
using namespace motiongen::collision;
using Eigen::Vector3d;
using Eigen::VectorXd;

using bench::centauro;

const Scene<double>& shelf() {
  static const Scene<double> scene = load_scene(std::string(MOTIONGEN_MODELS_DIR) + "/../scenes/shelf_easy.json");
  return scene;
}

struct World {
  SphereRobot<double> robot{centauro()};
  EnvironmentField<double> env_field = build_environment_field(shelf());
  const VoxelSdf<double>& env = env_field.sdf();
  StaticBodyField<double> body{centauro(), StaticBodyOptions<double>{}};
  AllowedCollisionMatrix acm = make_acm(robot);
  SelfCollisionPairs<double> self{robot, acm, 0.01};
  std::vector<std::uint8_t> body_mask = body.sphere_mask(robot);
  using Parts = CollisionParts<FieldPart<VoxelSdf<double>>, FieldPart<VoxelSdf<double>>, SelfCollisionPart<double>>;
  Parts parts = collision_parts(environment_part(env, shelf().environment_margin),
                                static_body_part(body.field(), shelf().static_body_margin, body_mask), self_part(self));
  CollisionOptions<double> options;
  std::vector<VectorXd> configurations;  // a pool the loops cycle through

  FclScene exact{shelf()};

  World() {
    options.padding = shelf().padding;
    // Straight joint-space paths, 16 points each (the coherent sequence a trajectory optimizer
    // evaluates), between random configurations near the home pose (normal, 0.6 rad per joint,
    // within the limits) that are free with their margins, as a planning problem's start and
    // goal are; points along the paths may collide.
    Rng rng(1);
    CollisionScratch<SphereRobot<double>> scratch(robot);
    CollisionResult<double> report(parts.size(), robot.num_spheres());
    long tries = 0;
    auto random_q = [&] {
      for (;;) {
        VectorXd q(robot.dof());
        const VectorXd home = centauro().neutral_configuration();
        for (int i = 0; i < robot.dof(); ++i)
          q(i) = std::clamp(home(i) + 0.6 * rng.normal(), robot.lower_limits()(i), robot.upper_limits()(i));
        collision_report(robot, parts, options, q, scratch, report);
        ++tries;
        if (report[0].within_margin == 0 && report[1].within_margin == 0 && report[0].outside_count == 0)
          return q;
        if (tries > 200000) throw std::runtime_error("bench_collision_report: no free configuration found");
      }
    };
    for (int path = 0; path < 16; ++path) {
      const VectorXd a = random_q(), b = random_q();
      for (int k = 0; k < 16; ++k) configurations.push_back(a + (b - a) * (k / 15.0));
    }
  }
  static AllowedCollisionMatrix make_acm(const SphereRobot<double>& r) {
    auto acm = AllowedCollisionMatrix::adjacent_and_rigid(centauro());
    acm.allow_overlapping_at(r, centauro().neutral_configuration(), 0.01);
    return acm;
  }
};

const World& world() {
  static const World w;
  return w;
}

// Sphere centres of the whole pool, computed once, so field queries are timed alone.
const std::vector<Matrix3X<double>>& pool_centres() {
  static const std::vector<Matrix3X<double>> pool = [] {
    const World& w = world();
    auto data = w.robot.make_data();
    std::vector<Matrix3X<double>> out;
    for (const auto& q : w.configurations) {
      Matrix3X<double> P(3, w.robot.num_spheres());
      sphere_centers(w.robot, data, q, P);
      out.push_back(P);
    }
    return out;
  }();
  return pool;
}

void BM_SphereCenters112(benchmark::State& state) {
  const World& w = world();
  auto data = w.robot.make_data();
  Matrix3X<double> P(3, w.robot.num_spheres());
  std::size_t k = 0;
  for (auto _ : state) {
    sphere_centers(w.robot, data, w.configurations[k++ % w.configurations.size()], P);
    benchmark::DoNotOptimize(P.data());
  }
}
BENCHMARK(BM_SphereCenters112);

// Both fields for 112 given centres. kMode 0: exact lower bounds first (the default path), min
// clearance exact; 1: the same, exact only below 10 cm (activation = d_max); 2: every sphere's
// exact value; 3: every value and gradient.
// Through the parts' evaluate(), as collision_report calls them per configuration.
template <int kMode>
void BM_TwoFields112(benchmark::State& state) {
  const World& w = world();
  const auto& pool = pool_centres();
  const Index n = w.robot.num_spheres();
  CollisionResult<double> result(2, n);
  PartReport<double>& env = result[0];
  PartReport<double>& body = result[1];
  env.gradient.resize(3, n);
  body.gradient.resize(3, n);
  PartScratch<double> scratch(n);
  CollisionOptions<double> options;
  options.padding = 0.01;
  options.activation_distance = kMode == 1 ? 0.1 : std::numeric_limits<double>::infinity();
  options.all_distances = kMode == 2 || kMode == 3;
  options.gradients = kMode == 3;
  const double volume = w.robot.total_volume();
  const auto env_part = environment_part(w.env, 0.05);
  const auto body_part = static_body_part(w.body.field(), 0.01, w.body_mask);
  std::size_t k = 0;
  double exact = 0, outside = 0, near = 0, bounds = 0;
  for (auto _ : state) {
    const std::size_t c = k++ % pool.size();
    const PartInput<double> input{pool[c], {}, w.robot.radii(), volume, options};
    env_part.evaluate(input, scratch, env);
    body_part.evaluate(input, scratch, body);
    benchmark::DoNotOptimize(env.eta);
    benchmark::DoNotOptimize(body.eta);
    exact += double(env.exact_queries + body.exact_queries);
    bounds += double(env.bound_queries + body.bound_queries);
    outside += double(env.outside_count);
    near += double(env.within_margin + body.within_margin);
  }
  state.counters["exact_per_config"] = exact / double(state.iterations());
  state.counters["outside_per_config"] = outside / double(state.iterations());
  state.counters["bounds_per_config"] = bounds / double(state.iterations());
  state.counters["within_margin_per_config"] = near / double(state.iterations());
}
void BM_TwoFields112_Bounded(benchmark::State& s) { BM_TwoFields112<0>(s); }

// The default path with the environment field's lower-bound blocks of 4 (the default), 8 and 16
// voxels: table size against bound tightness.
void BM_TwoFields112_BlockSize(benchmark::State& state) {
  static std::map<Index, VoxelSdf<double>> fields;
  const Index block = state.range(0);
  if (!fields.count(block)) fields.emplace(block, VoxelSdf<double>(rasterize_scene(shelf()), block));
  const VoxelSdf<double>& env = fields.at(block);
  const World& w = world();
  const auto& pool = pool_centres();
  const Index n = w.robot.num_spheres();
  CollisionResult<double> result(2, n);
  PartReport<double>& e = result[0];
  PartReport<double>& b = result[1];
  PartScratch<double> scratch(n);
  CollisionOptions<double> options;
  options.padding = 0.01;
  const auto env_part = environment_part(env, 0.05);
  const auto body_part = static_body_part(w.body.field(), 0.01, w.body_mask);
  std::size_t k = 0;
  double exact = 0;
  for (auto _ : state) {
    const std::size_t c = k++ % pool.size();
    const PartInput<double> input{pool[c], {}, w.robot.radii(), w.robot.total_volume(), options};
    env_part.evaluate(input, scratch, e);
    body_part.evaluate(input, scratch, b);
    benchmark::DoNotOptimize(e.eta);
    exact += double(e.exact_queries + b.exact_queries);
  }
  state.counters["exact_per_config"] = exact / double(state.iterations());
}
BENCHMARK(BM_TwoFields112_BlockSize)->Arg(4)->Arg(8)->Arg(16);
// The batched block lower bounds of 112 centres alone (the vectorized pass of the default path):
// range 0 = the environment field (outside: kOutsideDistance), 1 = the static-body field
// (outside: the border bound).
void BM_LowerBounds112(benchmark::State& state) {
  const World& w = world();
  const VoxelSdf<double>& field = state.range(0) == 0 ? w.env : w.body.field();
  const auto& pool = pool_centres();
  VectorXd lb(w.robot.num_spheres());
  std::size_t k = 0;
  for (auto _ : state) {
    field.lower_bounds(pool[k++ % pool.size()], lb);
    benchmark::DoNotOptimize(lb.data());
  }
}
BENCHMARK(BM_LowerBounds112)->Arg(0)->Arg(1);
void BM_TwoFields112_BoundedActivation10cm(benchmark::State& s) { BM_TwoFields112<1>(s); }
void BM_TwoFields112_EverySphere(benchmark::State& s) { BM_TwoFields112<2>(s); }
void BM_TwoFields112_Gradients(benchmark::State& s) { BM_TwoFields112<3>(s); }

BENCHMARK(BM_TwoFields112_Bounded);
BENCHMARK(BM_TwoFields112_BoundedActivation10cm);
BENCHMARK(BM_TwoFields112_EverySphere);
BENCHMARK(BM_TwoFields112_Gradients);

void BM_SelfCollision112(benchmark::State& state) {
  const World& w = world();
  const auto& pool = pool_centres();
  SelfCollisionResult<double> r;
  std::size_t k = 0;
  double tested = 0;
  for (auto _ : state) {
    w.self.evaluate(pool[k++ % pool.size()], 0.01, r);
    benchmark::DoNotOptimize(r.min_clearance);
    tested += double(r.sphere_pairs_tested);
  }
  state.counters["pairs_admitted"] = double(w.self.num_sphere_pairs());
  state.counters["pairs_all"] = double(w.self.num_all_pairs());
  state.counters["pairs_tested"] = tested / double(state.iterations());
}
BENCHMARK(BM_SelfCollision112);

// Brute force over every sphere pair of different links (what the ACM and the link pre-test save).
void BM_SelfCollision112_BruteForce(benchmark::State& state) {
  const World& w = world();
  const auto& pool = pool_centres();
  const Index n = w.robot.num_spheres();
  VectorXd pen(n);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& P = pool[k++ % pool.size()];
    pen.setZero();
    for (Index i = 0; i < n; ++i)
      for (Index j = i + 1; j < n; ++j) {
        if (w.robot.sphere_link(i) == w.robot.sphere_link(j)) continue;
        const double o = w.robot.radii()(i) + w.robot.radii()(j) + 0.03 - (P.col(i) - P.col(j)).norm();
        if (o > 0) {
          pen(i) = std::max(pen(i), o);
          pen(j) = std::max(pen(j), o);
        }
      }
    benchmark::DoNotOptimize(pen.data());
  }
}
BENCHMARK(BM_SelfCollision112_BruteForce);

// The whole call the planner makes per configuration: FK to centres, both fields, self.
void BM_CollisionReport(benchmark::State& state) {
  const World& w = world();
  CollisionScratch<SphereRobot<double>> scratch(w.robot);
  CollisionResult<double> report(w.parts.size(), w.robot.num_spheres());
  std::size_t k = 0;
  for (auto _ : state) {
    collision_report(w.robot, w.parts, w.options, w.configurations[k++ % w.configurations.size()], scratch, report);
    benchmark::DoNotOptimize(report[0].eta);
  }
}
BENCHMARK(BM_CollisionReport);

// The batched call over K = range(0) configurations (K rollouts at one STOMP timestep, or one
// rollout's K waypoints): one validation, one FK pass, then the parts per configuration. Time per
// batch; items_per_second counts configurations.
void BM_CollisionReportBatch(benchmark::State& state) {
  const World& w = world();
  const Index K = state.range(0);
  const Index pool = static_cast<Index>(w.configurations.size());
  MatrixX<double> Q(w.robot.dof(), pool);
  for (Index k = 0; k < pool; ++k) Q.col(k) = w.configurations[static_cast<std::size_t>(k)];
  CollisionScratch<SphereRobot<double>> scratch(w.robot, K);
  auto results = make_collision_results(w.robot, w.parts, K);
  Index start = 0;
  for (auto _ : state) {
    collision_report(w.robot, w.parts, w.options, Q.middleCols(start, K), scratch, results);
    benchmark::DoNotOptimize(results[0][0].eta);
    start = (start + K) % (pool - K + 1);
  }
  state.SetItemsProcessed(state.iterations() * K);  // items/s = configurations per second
}
BENCHMARK(BM_CollisionReportBatch)->Arg(1)->Arg(20);

// FCL's broadphase on the same configurations: FK to centres, then the exact verdict.
void BM_FclCheck112(benchmark::State& state) {
  const World& w = world();
  FclSphereSet spheres(w.exact, w.robot.radii());
  FclCheckResult result;
  auto data = w.robot.make_data();
  Matrix3X<double> P(3, w.robot.num_spheres());
  std::size_t k = 0;
  double colliding = 0;
  for (auto _ : state) {
    sphere_centers(w.robot, data, w.configurations[k++ % w.configurations.size()], P);
    spheres.check(P, result);
    colliding += result.in_collision;
  }
  state.counters["colliding_fraction"] = colliding / double(state.iterations());
}
BENCHMARK(BM_FclCheck112);

void BM_EnvironmentFieldBuild_ShelfEasy1cm(benchmark::State& state) {
  double edt = 0;
  for (auto _ : state) {
    const auto field = build_environment_field(shelf());
    edt += field.stats().edt_ms;
    benchmark::DoNotOptimize(field.sdf().values().data());
  }
  state.counters["edt_ms"] = edt / double(state.iterations());
  state.counters["voxels"] = double(world().env_field.stats().voxels);
}
BENCHMARK(BM_EnvironmentFieldBuild_ShelfEasy1cm)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
