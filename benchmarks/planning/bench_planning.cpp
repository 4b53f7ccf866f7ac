// STOMP's hot paths on Centauro (14 DoF, 112 spheres) in the Easy shelf scene (thesis ch. 4.5.2),
// one run so that ratios are meaningful: the baseline is one collision_report of one
// configuration (environment field, static-body field, self-collision), against
//   - one evaluation of a whole candidate (TrajectoryProblem::evaluate: the batched keyframe
//     report, the bisection's intermediate checks, the five cost components) on the joint-space
//     line from Neutral to Bottom, N = 10 and 20 interior keyframes (counters: checks per
//     evaluation, so the cost per check can be compared with the baseline);
//   - the noise of one rollout (14 dimensions × N, from the precomputed factor);
//   - STOMP iterations on that problem (K = 10 rollouts) on 1 and 2 threads.
// The start and goal are examples/planning/shelf_configurations.json's Easy Neutral and Bottom.
#include <benchmark/benchmark.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "motiongen/collision/collision.hpp"
#include "motiongen/collision/scene_file.hpp"
#include "common/centauro.hpp"
#include "motiongen/planning/costs.hpp"
#include "motiongen/planning/plan.hpp"
#include "motiongen/planning/stomp.hpp"
#include "motiongen/planning/trajectory_problem.hpp"

namespace {

using namespace motiongen;
namespace mc = motiongen::collision;
namespace mp = motiongen::planning;
using Eigen::MatrixXd;
using Eigen::VectorXd;

using bench::centauro;

VectorXd configuration(const char* name) {
  const std::string file = std::string(MOTIONGEN_EXAMPLES_DIR) + "/planning/shelf_configurations.json";
  std::ifstream in(file);
  check(static_cast<bool>(in), "bench_planning: cannot open ", file);
  const auto j = nlohmann::json::parse(in);
  const auto& v = j.at("easy").at(name);
  const auto& values = v.is_object() ? v.at("q") : v;
  VectorXd q(centauro().nq());
  check(static_cast<Index>(values.size()) == q.size(), file, ": easy.", name, " has ", values.size(), " values");
  for (Index i = 0; i < q.size(); ++i) q(i) = values[static_cast<std::size_t>(i)].get<double>();
  return q;
}

// The shelf experiment's collision matrix (examples/planning/shelf_world.hpp says why links 2 and
// 4 of each arm are allowed).
mc::AllowedCollisionMatrix shelf_acm(const mc::SphereRobot<double>& robot) {
  auto acm = mc::AllowedCollisionMatrix::adjacent_and_rigid(centauro());
  acm.allow_overlapping_at(robot, centauro().neutral_configuration(), 0.01);
  for (const char* arm : {"arm1_", "arm2_"}) acm.allow(centauro(), std::string(arm) + "2", std::string(arm) + "4");
  return acm;
}

struct World {
  mc::Scene<double> scene = mc::load_scene(std::string(MOTIONGEN_MODELS_DIR) + "/../scenes/shelf_easy.json");
  mc::SphereRobot<double> robot{centauro(), {"left_hand_tcp", "right_hand_tcp"}};
  mc::EnvironmentField<double> env = mc::build_environment_field(scene);
  mc::StaticBodyField<double> body{centauro(), mc::StaticBodyOptions<double>{}};
  mc::AllowedCollisionMatrix acm = shelf_acm(robot);
  mc::SelfCollisionPairs<double> self{robot, acm, 0.01};
  std::vector<std::uint8_t> mask = body.sphere_mask(robot);
  VectorXd start = configuration("neutral"), goal = configuration("bottom");

  auto parts() const {
    return mc::collision_parts(mc::environment_part(env.sdf(), scene.environment_margin),
                               mc::static_body_part(body.field(), scene.static_body_margin, mask), mc::self_part(self));
  }
  auto problem() const {
    mc::CollisionOptions<double> options;
    options.padding = scene.padding;
    mp::TrajectorySettings ts;
    ts.start = start;
    ts.goal = goal;
    mp::ObstacleCost obstacle;
    obstacle.severity = mp::ObstacleSeverity::kOverlapVolume;
    obstacle.distance_max = scene.environment_margin + 0.05;
    return mp::TrajectoryProblem(robot, parts(), options, ts, obstacle, mp::JointLimitsCost(centauro()),
                                 mp::DurationCost{0.5, 20.0, 0.5, 1000.0}, mp::TorqueCost<double>(centauro(), 0.5));
  }
  double duration(int keyframes) const {
    return mp::initial_duration(start, goal, mp::JointLimitVectors::of(centauro()), keyframes + 1, 0.5, 20.0);
  }
};

const World& world() {
  static const World w;
  return w;
}

void BM_CollisionReportOneConfiguration(benchmark::State& state) {
  const World& w = world();
  const auto parts = w.parts();
  mc::CollisionOptions<double> options;
  options.padding = w.scene.padding;
  mc::CollisionScratch<mc::SphereRobot<double>> scratch(w.robot);
  mc::CollisionResult<double> result(parts.size(), w.robot.num_spheres());
  const VectorXd q = 0.5 * (w.start + w.goal);
  for (auto _ : state) {
    mc::collision_report(w.robot, parts, options, q, scratch, std::span<mc::CollisionResult<double>>(&result, 1));
    benchmark::DoNotOptimize(result.parts[0].min_clearance);
  }
}
BENCHMARK(BM_CollisionReportOneConfiguration);

void BM_TrajectoryEvaluate(benchmark::State& state) {
  const World& w = world();
  const int n = static_cast<int>(state.range(0));
  const auto problem = w.problem();
  auto ws = problem.make_workspace();
  const MatrixXd Q = mp::straight_line(problem, n);
  const VectorXd extra = VectorXd::Constant(1, w.duration(n));
  VectorXd costs(n);
  for (auto _ : state) {
    const auto ev = problem.evaluate(Q, extra, 1, ws, costs);
    benchmark::DoNotOptimize(ev.state_cost);
  }
  const auto& stats = ws.stats;
  state.counters["checks"] = static_cast<double>(stats.keyframe_checks + stats.intermediate_checks);
  state.counters["intermediate"] = static_cast<double>(stats.intermediate_checks);
}
BENCHMARK(BM_TrajectoryEvaluate)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_StompNoise(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const mp::StompMatrices mats(n);
  const VectorXd sigma = VectorXd::Constant(14, 0.2);
  Rng rng(1);
  MatrixXd eps(14, n);
  VectorXd z(n);
  for (auto _ : state) {
    mp::stomp_noise(mats, sigma, rng, eps, z);
    benchmark::DoNotOptimize(eps.data());
  }
}
BENCHMARK(BM_StompNoise)->Arg(10)->Arg(20);

// Five STOMP iterations (K = 10 rollouts, N = 10) from the joint line, the argument the thread
// count; the convergence and feasibility stops are off so every repetition runs five.
void BM_StompFiveIterations(benchmark::State& state) {
  const World& w = world();
  const auto problem = w.problem();
  mp::StompOptions o;
  o.keyframes = 10;
  o.max_iterations = 5;
  o.noise_stddev = VectorXd::Constant(1, 0.2);
  o.extra_noise_stddev = VectorXd::Constant(1, 0.3);
  o.convergence_window = 1000;
  o.threads = static_cast<int>(state.range(0));
  o.seed = 1;
  const MatrixXd initial = mp::straight_line(problem, o.keyframes);
  const VectorXd extra = VectorXd::Constant(1, w.duration(o.keyframes));
  for (auto _ : state) {
    const auto r = mp::stomp(problem, initial, extra, o);
    benchmark::DoNotOptimize(r.cost);
  }
}
BENCHMARK(BM_StompFiveIterations)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
