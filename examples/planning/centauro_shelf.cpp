// centauro_shelf: the unconstrained dual-arm shelf experiment of thesis ch. 4.5.2 (tables 4.1 and
// 4.2) on the simulated Centauro model: six problems between the neutral, bottom-row and top-row
// configurations, "Easy" and "Hard" shelves, planned by motiongen's STOMP with two obstacle costs
// ("Ours": the original STOMP's sum of penetration depths, "Ours-OV": the worst-case overlap
// volume) and by OMPL's RRTConnect and KPIECE1 with the thesis's tuned parameters, all on the
// same sphere model and fields, and every result validated exactly (FCL on the exact scene, the
// static body's primitives, unpadded sphere pairs). TrajOpt (Tesseract) is not packaged for
// Debian: its rows show the thesis's published numbers, marked as not run here.
//
// Writes to --out: tables.md (the tables beside the thesis's), summary.json (per method and task),
// attempts.csv (every attempt), eef_paths.csv (end-effector paths of the first attempt of each
// method and problem), cost_history.csv (STOMP's cost per iteration), and the figures drawn by
// plot_centauro_shelf.py when matplotlib is there. Everything runs on the simulated model.
#include <algorithm>
#include <array>
#include <memory>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/plot.hpp"
#include "common/robots.hpp"
#include "motiongen/planning/costs.hpp"
#include "motiongen/planning/initial_trajectory.hpp"
#include "motiongen/planning/plan.hpp"
#include "motiongen/planning/problem_file.hpp"
#include "motiongen/planning/trajectory_problem.hpp"
#include "ompl_baseline.hpp"
#include "shelf_world.hpp"

namespace {

using namespace motiongen;
namespace mc = motiongen::collision;
namespace mp = motiongen::planning;
namespace ex = motiongen::examples;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using json = nlohmann::json;

// ---- the thesis's tables 4.1 and 4.2 (for the side-by-side columns) --------------------------
struct Published {
  double success, mean, sd, min, max, joint, left, right, combined;
};
const std::map<std::string, std::map<std::string, Published>> kThesis = {
    {"Easy",
     {{"RRTConnect", {0.98, 1.1, 1.25, 0.07, 6.62, 18.6, 130, 139, 269}},
      {"KPIECE", {1.0, 1.98, 2.61, 0.05, 21.2, 18.9, 142, 141, 283}},
      {"TrajOpt", {1.0, 2.27, 1.69, 0.19, 5.0, 10.8, 67, 69, 137}},
      {"Ours", {1.0, 1.51, 0.28, 1.02, 2.91, 11.1, 71, 70, 141}},
      {"Ours-OV", {1.0, 1.52, 0.31, 1.0, 2.72, 11.1, 71, 70, 141}}}},
    {"Hard",
     {{"RRTConnect", {0.87, 8.15, 9.07, 0.17, 50.2, 31.6, 197, 226, 423}},
      {"KPIECE", {0.69, 7.78, 9.98, 0.25, 59.8, 26.5, 180, 199, 379}},
      {"TrajOpt", {1.0, 5.28, 2.77, 1.45, 11.6, 12.0, 77, 79, 156}},
      {"Ours", {1.0, 3.67, 3.73, 1.19, 26.8, 12.6, 83, 80, 163}},
      {"Ours-OV", {1.0, 2.04, 0.99, 1.07, 9.3, 12.4, 81, 79, 160}}}}};

struct Method {
  std::string name;
  bool stomp = true;
  mp::ObstacleSeverity severity = mp::ObstacleSeverity::kOverlapVolume;
  std::string ompl_planner;
};

struct Attempt {
  std::string task, problem, method, field;
  int attempt = 0;
  bool success = false;
  std::string failure;
  double runtime_s = 0, runtime_without_field_s = 0, runtime_2threads_s = 0;
  double joint_path = 0, eef_left = 0, eef_right = 0;
  int iterations = 0;
  double duration = 0;
};

// ---- configurations -------------------------------------------------------------------------
struct Configurations {
  std::map<std::string, std::map<std::string, VectorXd>> by_task;  // "easy"/"hard" → name → q
};

Configurations load_configurations(const std::filesystem::path& file, const kinematics::Model<double>& model) {
  std::ifstream in(file);
  check(static_cast<bool>(in), file.string(), ": cannot open the shelf configurations");
  const json j = json::parse(in);
  const auto& names = j.at("joints");
  check(static_cast<Index>(names.size()) == model.nq(), file.string(), ": 'joints' has ", names.size(),
        " names, the planning model ", model.nq());
  for (int i = 0; i < model.nq(); ++i)
    check(names[static_cast<std::size_t>(i)].get<std::string>() == model.joint_name(i), file.string(), ": joints[", i,
          "] is '", names[static_cast<std::size_t>(i)].get<std::string>(), "', the model's joint ", i, " is '",
          model.joint_name(i), "'");
  Configurations c;
  for (const char* task : {"easy", "hard"})
    for (const char* name : {"neutral", "bottom", "top"}) {
      const auto& v = j.at(task).at(name);
      const auto& values = v.is_object() ? v.at("q") : v;
      check(static_cast<Index>(values.size()) == model.nq(), file.string(), ": ", task, ".", name, " has ",
            values.size(), " values, expected ", model.nq());
      VectorXd q(model.nq());
      for (Index i = 0; i < q.size(); ++i) q(i) = values[static_cast<std::size_t>(i)].get<double>();
      c.by_task[task][name] = q;
    }
  return c;
}

// ---- the planners' collision check ----------------------------------------------------------
// What the planners check, per problem: the environment field (the 1 cm voxel field, or the exact
// analytic union of the scene's primitives), the static body field and the self-collision pairs,
// with a padding and two margins. Nominal: the scene's (1 cm padding, 5 cm and 1 cm margins).
//
// Near-contact starts and goals: the voxel field reads obstacles about 0.9 voxel fatter than they
// are, so a start or goal that the exact check accepts can be rejected. The rule, in order:
//   1. the voxel field with the scene's padding and margins, when it accepts both;
//   2. else the exact analytic field (the shelf is made of boxes) with the same padding and margins;
//   3. else the padding and margins are lowered, for this problem only, to the largest values at
//      which both endpoints are accepted (1 mm below each endpoint's clearance): the padding for
//      self-collision (two padded spheres), then each field's margin;
// and a start or goal that the exact check rejects is an error. Every result is validated exactly
// whatever the planners checked. The tables count the problems in each class.
struct CheckSettings {
  bool exact_field = false;
  double padding = 0.01, environment_margin = 0.05, static_body_margin = 0.01;
  std::string label() const {
    std::ostringstream o;
    o << (exact_field ? "exact" : "voxel") << " field, padding " << padding * 100 << " cm, margins "
      << environment_margin * 100 << " / " << static_body_margin * 100 << " cm";
    return o.str();
  }
};

template <class EnvField>
auto planning_parts(ex::ShelfWorld& world, const EnvField& env, const CheckSettings& cs,
                    const mc::SelfCollisionPairs<double>& pairs) {
  return mc::collision_parts(mc::environment_part(env, cs.environment_margin),
                             mc::static_body_part(world.static_body().field(), cs.static_body_margin, world.static_mask()),
                             mc::self_part(pairs));
}

template <class Parts>
struct FieldCheck {
  const mc::SphereRobot<double>* robot;
  Parts parts;
  mc::CollisionOptions<double> options;
  mc::CollisionScratch<mc::SphereRobot<double>> scratch;
  mc::CollisionResult<double> result;
  FieldCheck(const mc::SphereRobot<double>& r, Parts p, double padding)
      : robot(&r), parts(std::move(p)), scratch(r), result(parts.size(), r.num_spheres()) {
    options.padding = padding;
  }
  bool free(const VectorXd& q) {
    mc::collision_report(*robot, parts, options, q, scratch, std::span<mc::CollisionResult<double>>(&result, 1));
    for (const auto& p : result.parts)
      if (p.within_margin > 0 || p.colliding > 0 || p.outside_count > 0) return false;
    return true;
  }
};

// The planners' check for one problem (the rule above), with its own self-collision pairs.
struct ProblemCheck {
  CheckSettings settings;
  int rule = 1;  // 1, 2 or 3
  std::unique_ptr<mc::SelfCollisionPairs<double>> pairs;
};

template <class EnvField>
bool endpoints_free(ex::ShelfWorld& world, const EnvField& env, const CheckSettings& cs, const VectorXd& a,
                    const VectorXd& b) {
  const mc::SelfCollisionPairs<double> pairs(world.robot(), world.acm(), cs.padding, 0.1);
  FieldCheck check(world.robot(), planning_parts(world, env, cs, pairs), cs.padding);
  return check.free(a) && check.free(b);
}

ProblemCheck choose_check(ex::ShelfWorld& world, const mc::PrimitiveUnion<double>& exact_env, const VectorXd& start,
                          const VectorXd& goal, const std::string& what) {
  for (const VectorXd* q : {&start, &goal})
    check(world.clearances(*q).exact_free, what, ": the ", q == &start ? "start" : "goal",
          " collides by the exact check (unpadded spheres against the exact scene)");
  ProblemCheck pc;
  CheckSettings cs;
  cs.padding = world.scene().padding;
  cs.environment_margin = world.scene().environment_margin;
  cs.static_body_margin = world.scene().static_body_margin;
  if (!endpoints_free(world, world.environment().sdf(), cs, start, goal)) {
    pc.rule = 2;
    cs.exact_field = true;
    if (!endpoints_free(world, exact_env, cs, start, goal)) {
      pc.rule = 3;
      // Clearances of the unpadded spheres at both endpoints (exact field, exact pairs).
      double self = std::numeric_limits<double>::infinity(), env = self, body = self;
      for (const VectorXd* q : {&start, &goal}) {
        const auto c = world.clearances(*q);
        self = std::min(self, c.exact_self);
        env = std::min(env, c.exact_env);
        body = std::min(body, c.static_body + cs.padding);  // the static body's field, unpadded
      }
      cs.padding = std::clamp((self - 0.001) / 2, 0.0, cs.padding);
      cs.environment_margin = std::clamp(env - cs.padding - 0.001, 0.0, cs.environment_margin);
      cs.static_body_margin = std::clamp(body - cs.padding - 0.001, 0.0, cs.static_body_margin);
      check(endpoints_free(world, exact_env, cs, start, goal), what,
            ": no padding and margins accept both endpoints (", cs.label(), ")");
    }
  }
  pc.settings = cs;
  pc.pairs = std::make_unique<mc::SelfCollisionPairs<double>>(world.robot(), world.acm(), cs.padding, 0.1);
  return pc;
}

// STOMP's settings and the costs: the shelf experiment's defaults, or a problem file's
// (plan_problem_file below) with the two that problem format 1 has no key for (the control cost's
// weight and the stop rule) from the command line.
struct Settings {
  int keyframes = 10, rollouts = 10, reuse = 5, max_iterations = 1000;
  double time_limit_s = 60, noise = 0.2, decay = 1.0, h = 10, control_weight = 0.1;
  double check_delta = 0.02, validation_delta = 0.005, initial_duration_s = 0;
  bool cartesian_initial = false;
  // d_max 7 cm: the shelf scenes' 2 cm environment margin + 5 cm; duration and torque at half weight.
  mp::CostSpec costs{mp::ObstacleSeverity::kOverlapVolume, 1.0, 1.0, 1.0, 0.5, 0.5, 0.07, 1000.0, {}};
  std::vector<mp::OrientationConstraint> orientation;  // costs.orientation with frame indices
  // Stop at the first trajectory feasible under every cost (the runtime the tables compare with
  // OMPL's time to a first path), or run on until the cost converges or the time limit.
  bool stop_at_first_feasible = true;
  double ompl_time_limit_s = 60;
};

std::string fmt(double v, int precision = 2);

template <class EnvField>
mp::PlanResult plan_stomp(ex::ShelfWorld& world, const kinematics::Model<double>& model, const EnvField& env,
                          const ProblemCheck& pc, mp::ObstacleSeverity severity, const VectorXd& start,
                          const VectorXd& goal, std::uint64_t seed, int threads, const Settings& st) {
  mc::CollisionOptions<double> options;
  options.padding = pc.settings.padding;
  mp::TrajectorySettings ts;
  ts.start = start;
  ts.goal = goal;
  ts.check_delta = st.check_delta;
  const mp::CostSpec& cs = st.costs;
  mp::ObstacleCost obstacle;
  obstacle.severity = severity;
  obstacle.weight = cs.obstacle_weight;
  obstacle.distance_max = cs.obstacle_distance_max;
  obstacle.infeasible = cs.infeasible_cost;
  mp::JointLimitsCost limits(model);
  limits.weight = cs.limits_weight;
  limits.infeasible = cs.infeasible_cost;
  mp::TorqueCost<double> torque(model, cs.torque_weight);
  torque.infeasible = cs.infeasible_cost;
  // Last, so the component totals below keep their indices (the shelf problems have none).
  const mp::OrientationCost orientation{st.orientation, cs.orientation_weight, cs.infeasible_cost};
  const mp::TrajectoryProblem problem(world.robot(), planning_parts(world, env, pc.settings, *pc.pairs), options, ts,
                                      obstacle, limits, mp::DurationCost{0.5, 20.0, cs.duration_weight, cs.infeasible_cost},
                                      torque, orientation);
  mp::PlanOptions po;
  po.stomp.keyframes = st.keyframes;
  po.stomp.rollouts = st.rollouts;
  po.stomp.reuse_best = st.reuse;
  po.stomp.max_iterations = st.max_iterations;
  po.stomp.time_limit_s = st.time_limit_s;
  po.stomp.noise_stddev = VectorXd::Constant(1, st.noise);
  po.stomp.extra_noise_stddev = VectorXd::Constant(1, 0.3);
  po.stomp.noise_decay = st.decay;
  po.stomp.h = st.h;
  po.initial_duration_s = st.initial_duration_s;
  po.stomp.control_cost_weight = st.control_weight;
  po.stomp.seed = seed;
  po.stomp.stop_at_first_feasible = st.stop_at_first_feasible;
  po.stomp.threads = threads;
  po.validation.delta = st.validation_delta;
  auto checker = world.exact_checker();
  MatrixXd initial = mp::straight_line(problem, st.keyframes);
  if (st.cartesian_initial) {
    std::vector<kinematics::Chain> arms;  // root to each reported frame (Centauro: torso_2 is fixed)
    for (int f = 0; f < world.robot().num_frames(); ++f)
      arms.push_back(kinematics::make_chain(model, model.link_name(0), world.robot().frame_name(f)));
    kinematics::IkOptions<double> ik;
    ik.max_iterations = 100;
    initial = mp::cartesian_line(model, arms, start, goal, st.keyframes, ik).Q;
  }
  auto r = mp::plan(problem, world.robot(), initial, checker, mp::JointLimitVectors::of(model), po);
  if (!r.success && !r.stomp.feasible && r.path.cols() == st.keyframes + 2) {
    // Which costs keep the returned trajectory infeasible: each component's total over the
    // transitions (obstacle, joint limits, duration, torque) and the transitions at or above the
    // infeasibility constant (1000), in the phase STOMP reached.
    auto ws = problem.make_workspace();
    Eigen::VectorXd costs(st.keyframes), extra = Eigen::VectorXd::Constant(1, r.duration);
    (void)problem.evaluate(r.path, extra, r.stomp.phase, ws, costs);
    const auto& totals = decltype(problem)::component_totals(ws);
    std::ostringstream o;
    o << "; components obstacle " << fmt(totals[0]) << ", joint limits " << fmt(totals[1]) << ", duration "
      << fmt(totals[2]) << ", torque " << fmt(totals[3]);
    if (!st.orientation.empty()) o << ", orientation " << fmt(totals[4]);
    o << "; infeasible transitions (of " << ws.transition.size()
      << ", 1 = from the start):";
    for (Index i = 0; i < ws.transition.size(); ++i)
      if (ws.transition(i) >= 1000) o << " " << i + 1;
    r.failure += o.str();
  }
  return r;
}

// ---- statistics -----------------------------------------------------------------------------
struct Stats {
  int attempts = 0, successes = 0;
  double mean = 0, sd = 0, min = 0, max = 0, mean_without_field = 0, mean_2threads = 0;
  double joint = 0, left = 0, right = 0;
};

Stats stats_of(const std::vector<Attempt>& all, const std::string& method, const std::string& task) {
  Stats s;
  std::vector<double> t;
  for (const auto& a : all) {
    if (a.method != method || a.task != task) continue;
    ++s.attempts;
    if (!a.success) continue;
    ++s.successes;
    t.push_back(a.runtime_s);
    s.mean_without_field += a.runtime_without_field_s;
    s.mean_2threads += a.runtime_2threads_s;
    s.joint += a.joint_path;
    s.left += a.eef_left;
    s.right += a.eef_right;
  }
  if (t.empty()) return s;
  const double n = static_cast<double>(t.size());
  s.mean = std::accumulate(t.begin(), t.end(), 0.0) / n;
  for (double v : t) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = t.size() > 1 ? std::sqrt(s.sd / (n - 1)) : 0.0;
  s.min = *std::min_element(t.begin(), t.end());
  s.max = *std::max_element(t.begin(), t.end());
  s.mean_without_field /= n;
  s.mean_2threads /= n;
  s.joint /= n;
  s.left /= n;
  s.right /= n;
  return s;
}

std::string fmt(double v, int precision) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(precision) << v;
  return o.str();
}

// ---- one planning problem file (--problem) -----------------------------------------------------
// The problem's own robot, scene, endpoints, costs and STOMP settings (problem_format.md), the
// planners' check chosen by the near-contact rule above, motiongen's STOMP (the file's obstacle
// cost), exact validation. Writes summary.json, path.csv (the keyframes) and trajectory.csv (the
// timed trajectory) to --out.

// IK for tip-pose endpoints: one chain per tip frame from the model's root, solved in turn from
// the seed; chains that share a joint cannot be solved one after the other and are an error.
VectorXd solve_endpoint(const mp::PlanningProblem& p, const mp::EndpointSpec& e, const std::string& name,
                        const kinematics::Model<double>& model) {
  if (!e.from_tip_poses) return e.q;
  VectorXd q = e.ik_seed.size() > 0 ? e.ik_seed : model.neutral_configuration();
  std::vector<int> owner(static_cast<std::size_t>(model.nq()), -1);
  kinematics::Data<double> data(model);
  kinematics::IkWorkspace<double> ws(model);
  kinematics::IkResult<double> res(model);
  kinematics::IkOptions<double> io;
  io.restarts = 20;
  for (std::size_t i = 0; i < p.robot.tip_frames.size(); ++i) {
    const kinematics::Chain chain = kinematics::make_chain(model, model.link_name(0), p.robot.tip_frames[i]);
    for (int j : chain.q_indices) {
      check(owner[static_cast<std::size_t>(j)] < 0, p.file.string(), ": field '", name, ".tip_poses': tip frames '",
            p.robot.tip_frames[static_cast<std::size_t>(std::max(owner[static_cast<std::size_t>(j)], 0))], "' and '",
            p.robot.tip_frames[i], "' share joint '", model.joint_name(j),
            "'; give this endpoint as a configuration (q) instead");
      owner[static_cast<std::size_t>(j)] = static_cast<int>(i);
    }
    kinematics::solve_ik(model, data, chain, kinematics::IkTarget<double>::from_pose(e.tip_poses[i]), q, io, ws, res);
    check(res.converged, p.file.string(), ": field '", name, ".tip_poses[", i, "]': IK for '", p.robot.tip_frames[i],
          "' did not converge (", kinematics::to_string(res.status), "; position error ", res.position_error,
          " m, rotation error ", res.rotation_error, " rad): the pose may be out of reach");
    q = res.q;
  }
  return q;
}

int plan_problem_file(const ex::Options& opt, const std::filesystem::path& file, Settings st, int threads_override) {
  const mp::PlanningProblem p = mp::load_problem(file);
  auto urdf = kinematics::load_urdf_file(p.robot.urdf);
  urdf = kinematics::with_acceleration_limits(urdf, p.robot.limits);
  mp::check_problem_against_model(p, urdf);
  const auto model =
      p.robot.locked.empty() ? urdf : kinematics::ModelBuilder<double>(urdf).lock_joints(p.robot.locked).build();
  for (int i = 0; i < model.nq(); ++i)
    check(p.robot.joints[static_cast<std::size_t>(i)] == model.joint_name(i), file.string(), ": field 'robot.joints[",
          i, "]': is '", p.robot.joints[static_cast<std::size_t>(i)], "', the planning model's joint ", i, " is '",
          model.joint_name(i), "' (list the planning joints in the model's order)");
  check(p.robot.tip_frames.size() >= 1, file.string(), ": field 'robot.tip_frames': give at least one tip frame (the "
        "end-effectors whose paths are reported and that the Cartesian initial line moves)");

  // The file's settings; the control weight and the stop rule stay the command line's.
  const mp::PlannerSpec& ps = p.planner;
  st.keyframes = ps.keyframes;
  st.rollouts = ps.rollouts;
  st.reuse = ps.reuse_best;
  st.max_iterations = ps.max_iterations;
  if (!(st.time_limit_s > 0)) st.time_limit_s = ps.time_limit_s;  // --time-limit overrides the file
  st.noise = ps.noise_stddev;
  st.decay = ps.noise_decay;
  st.h = ps.h;
  st.cartesian_initial = ps.initial == mp::InitialTrajectory::kCartesianLine;
  st.check_delta = ps.check_delta;
  st.validation_delta = ps.validation_delta;
  st.initial_duration_s = ps.duration_initial_s;
  st.costs = p.costs;
  for (std::size_t i = 0; i < p.costs.orientation.size(); ++i) {
    const auto& c = p.costs.orientation[i];
    const auto it = std::find(p.robot.tip_frames.begin(), p.robot.tip_frames.end(), c.frame);
    check(it != p.robot.tip_frames.end(), file.string(), ": field 'planner.costs.orientation[", i, "].frame': '",
          c.frame, "' is not one of robot.tip_frames");
    check(c.tolerance_rad > 0 && c.tolerance_rad < M_PI, file.string(), ": field 'planner.costs.orientation[", i,
          "].tolerance_rad': the orientation cost needs a tolerance in (0, pi), got ", c.tolerance_rad);
    st.orientation.push_back({static_cast<int>(it - p.robot.tip_frames.begin()), c.axis_tip, c.axis_world,
                              c.tolerance_rad});
  }
  const int threads = threads_override > 0 ? threads_override : ps.threads;

  const auto t_world = std::chrono::steady_clock::now();
  ex::ShelfWorld world(model, p.scene, p.robot.tip_frames);
  const double world_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_world).count();
  const auto& fs = world.environment().stats();
  const double field_s = (fs.rasterize_ms + fs.edt_ms) / 1000.0;
  const mc::PrimitiveUnion<double> exact_env = mc::scene_primitive_union(world.scene());
  const VectorXd start = solve_endpoint(p, p.start, "start", model), goal = solve_endpoint(p, p.goal, "goal", model);
  const ProblemCheck pc = choose_check(world, exact_env, start, goal, file.filename().string());
  std::cout << "centauro_shelf --problem " << file.string() << ": model '" << model.name() << "' (" << model.nq()
            << " planning joints), scene '" << p.scene.name << "', environment field " << fmt(field_s * 1000, 0)
            << " ms; planners' check: rule " << pc.rule << " (" << pc.settings.label() << "); "
            << mp::to_string(p.costs.obstacle) << " obstacle cost, seed " << ps.seed << ", " << threads
            << " thread(s). Simulated model only.\n";
  const mp::PlanResult r =
      pc.settings.exact_field
          ? plan_stomp(world, model, exact_env, pc, p.costs.obstacle, start, goal, ps.seed, threads, st)
          : plan_stomp(world, model, world.environment().sdf(), pc, p.costs.obstacle, start, goal, ps.seed, threads, st);
  json out = {{"problem", file.string()},
              {"success", r.success},
              {"failure", r.failure},
              {"check_rule", pc.rule},
              {"check", pc.settings.label()},
              {"iterations", r.stomp.iterations},
              {"duration_optimized_s", r.duration},
              {"runtime_s", r.timings.total_s() + (pc.settings.exact_field ? 0.0 : field_s)},
              {"runtime_without_field_s", r.timings.total_s()},
              {"field_build_s", field_s},
              {"world_setup_s", world_s},
              {"timings_s",
               {{"initialization", r.timings.initialization_s},
                {"optimization", r.timings.optimization_s},
                {"validation", r.timings.validation_s}}},
              {"cost_history", r.stomp.cost_history}};
  // One row per column of Q: its label (the keyframe index or the time), then the joints.
  auto write_columns = [&](const std::string& name, const std::string& label, const MatrixXd& Q, auto row_label) {
    std::ofstream csv(opt.out / name);
    csv << label;
    for (const auto& j : p.robot.joints) csv << "," << j;
    csv << "\n";
    for (Index k = 0; k < Q.cols(); ++k) {
      csv << row_label(k);
      for (Index j = 0; j < Q.rows(); ++j) csv << "," << Q(j, k);
      csv << "\n";
    }
  };
  write_columns("path.csv", "keyframe", r.path, [](Index k) { return k; });
  if (r.success) {
    const ex::PathLengths lengths = ex::path_lengths(world.robot(), r.path, 20);
    out["joint_path_rad"] = lengths.joint;
    out["tip_path_m"] = world.robot().num_frames() > 1 ? json::array({lengths.left, lengths.right})
                                                        : json::array({lengths.left});
    out["trajectory_duration_s"] = r.trajectory.duration();
    write_columns("trajectory.csv", "t", r.trajectory.q(), [&](Index k) { return r.trajectory.times()(k); });
  }
  std::ofstream(opt.out / "summary.json") << out.dump(2) << "\n";
  std::cout << (r.success ? "planned" : "FAILED") << " in " << fmt(r.timings.total_s(), 3) << " s ("
            << r.stomp.iterations << " iterations"
            << (r.success ? "; validated exactly, trajectory " + fmt(r.trajectory.duration(), 2) + " s" : "; " + r.failure)
            << "). Wrote " << (opt.out / "summary.json").string() << ", path.csv" << (r.success ? ", trajectory.csv" : "")
            << "\n";
  return r.success ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto opt = ex::parse_options(
        argc, argv, "centauro_shelf",
        "Thesis tables 4.1 and 4.2: the Centauro shelf experiment (six problems, Easy and Hard), "
        "motiongen's STOMP (Ours, Ours-OV) beside OMPL's RRTConnect and KPIECE1, every result validated "
        "exactly. Simulated model only.",
        {{"attempts", "STOMP attempts per problem (0: mode default: 100 full, 3 quick, 1 smoke)", "0"},
         {"ompl-attempts", "OMPL attempts per problem (0: mode default: 20 full, 1 quick, 1 smoke)", "0"},
         {"time-limit", "seconds per attempt (0: mode default: 60 full, 10 quick, 2 smoke; with --problem: the file's)", "0"},
         {"methods", "comma-separated subset of Ours,Ours-OV,RRTConnect,KPIECE", "Ours,Ours-OV,RRTConnect,KPIECE"},
         {"two-threads", "also time every STOMP attempt on 2 threads (same result, by determinism): 1 or 0", "1"},
         {"initial", "STOMP's initial trajectory: joint (straight line in joint space) or cartesian (tool points on lines, IK)", "joint"},
         {"stop", "STOMP's stop: first-feasible (the first trajectory feasible under every cost) or converged", "first-feasible"},
         {"noise", "STOMP's noise standard deviation (rad; on the first shelf configurations 0.5 solved none of the problems in 10 s, 0.2 four of twelve)", "0.2"},
         {"check-delta", "largest sphere travel between the planner's uncertified checks (m)", "0.02"},
         {"keyframes", "STOMP's interior keyframes N (the thesis: 10)", "10"},
         {"rollouts", "STOMP's noisy rollouts per iteration K", "10"},
         {"noise-decay", "STOMP's noise decay per iteration, in (0, 1] (1: none; 0.99 left the noise too small to leave a cell in time)", "1"},
         {"problems", "number of the six problems to run (0: all)", "0"},
         {"problem", "plan this one problem file instead (problem_format.md; e.g. examples/planning/problems/shelf_easy_bottom_top.json)", ""},
         {"threads", "with --problem: threads for the rollouts (0: the file's planner.threads)", "0"},
         {"configurations", "the start and goal configurations (empty: examples/planning/shelf_configurations.json)", ""},
         {"only", "comma-separated problems to run instead (e.g. bottom-top,top-bottom; empty: --problems)", ""}});
    const std::filesystem::path models = MOTIONGEN_MODELS_DIR;
    const std::filesystem::path scenes = models / ".." / "scenes";
    const std::filesystem::path here = std::filesystem::path(MOTIONGEN_EXAMPLES_DIR) / "planning";

    Settings st;
    const int attempts = std::stoi(opt.extra.at("attempts")) > 0 ? std::stoi(opt.extra.at("attempts")) : opt.pick(100, 3, 1);
    const int ompl_attempts =
        std::stoi(opt.extra.at("ompl-attempts")) > 0 ? std::stoi(opt.extra.at("ompl-attempts")) : opt.pick(20, 1, 1);
    st.time_limit_s = std::stod(opt.extra.at("time-limit")) > 0 ? std::stod(opt.extra.at("time-limit"))
                                                                 : opt.pick(60.0, 10.0, 2.0);
    st.ompl_time_limit_s = st.time_limit_s;
    const bool two_threads = opt.extra.at("two-threads") == "1";
    st.cartesian_initial = opt.extra.at("initial") == "cartesian";
    check(st.cartesian_initial || opt.extra.at("initial") == "joint", "--initial: joint or cartesian, got '",
          opt.extra.at("initial"), "'");
    st.stop_at_first_feasible = opt.extra.at("stop") == "first-feasible";
    check(st.stop_at_first_feasible || opt.extra.at("stop") == "converged", "--stop: first-feasible or converged, got '",
          opt.extra.at("stop"), "'");
    st.noise = std::stod(opt.extra.at("noise"));
    st.check_delta = std::stod(opt.extra.at("check-delta"));
    st.keyframes = std::stoi(opt.extra.at("keyframes"));
    st.rollouts = std::stoi(opt.extra.at("rollouts"));
    st.decay = std::stod(opt.extra.at("noise-decay"));
    check(st.decay > 0 && st.decay <= 1, "--noise-decay must be in (0, 1], got ", st.decay);
    check(st.keyframes >= 1, "--keyframes must be at least 1, got ", st.keyframes);
    check(st.rollouts >= 2, "--rollouts must be at least 2, got ", st.rollouts);
    const int n_problems = std::stoi(opt.extra.at("problems"));
    if (!opt.extra.at("problem").empty()) {
      st.time_limit_s = std::stod(opt.extra.at("time-limit"));  // 0: the file's
      return plan_problem_file(opt, opt.extra.at("problem"), st, std::stoi(opt.extra.at("threads")));
    }

    std::vector<Method> methods;
    {
      std::stringstream ss(opt.extra.at("methods"));
      std::string m;
      while (std::getline(ss, m, ',')) {
        if (m == "Ours") methods.push_back({"Ours", true, mp::ObstacleSeverity::kPenetrationSum, ""});
        else if (m == "Ours-OV") methods.push_back({"Ours-OV", true, mp::ObstacleSeverity::kOverlapVolume, ""});
        else if (m == "RRTConnect") methods.push_back({"RRTConnect", false, {}, "RRTConnect"});
        else if (m == "KPIECE") methods.push_back({"KPIECE", false, {}, "KPIECE1"});
        else fail("--methods: unknown method '", m, "' (Ours, Ours-OV, RRTConnect, KPIECE)");
      }
    }

    const auto spec = ex::example_robots(models)[1];  // Centauro, torso_yaw locked
    const auto model = ex::load_robot(spec);
    const Configurations configs = load_configurations(
        opt.extra.at("configurations").empty() ? here / "shelf_configurations.json"
                                               : std::filesystem::path(opt.extra.at("configurations")),
        model);
    const std::vector<std::pair<std::string, std::string>> all_problems = {
        {"neutral", "bottom"}, {"neutral", "top"}, {"bottom", "neutral"},
        {"bottom", "top"},     {"top", "neutral"}, {"top", "bottom"}};
    const std::size_t np = n_problems > 0 ? std::min<std::size_t>(static_cast<std::size_t>(n_problems), 6)
                                          : (opt.mode == ex::RunMode::kSmoke ? 1 : 6);
    std::vector<std::pair<std::string, std::string>> problems(all_problems.begin(),
                                                              all_problems.begin() + static_cast<std::ptrdiff_t>(np));
    if (!opt.extra.at("only").empty()) {
      problems.clear();
      std::stringstream ss(opt.extra.at("only"));
      std::string name;
      while (std::getline(ss, name, ',')) {
        const auto it = std::find_if(all_problems.begin(), all_problems.end(),
                                     [&](const auto& p) { return p.first + "-" + p.second == name; });
        check(it != all_problems.end(), "--only: unknown problem '", name,
              "' (neutral-bottom, neutral-top, bottom-neutral, bottom-top, top-neutral, top-bottom)");
        problems.push_back(*it);
      }
    }
    const std::vector<std::string> tasks =
        opt.mode == ex::RunMode::kSmoke ? std::vector<std::string>{"Easy"} : std::vector<std::string>{"Easy", "Hard"};

    std::cout << "centauro_shelf (" << to_string(opt.mode) << "): simulated Centauro model, " << problems.size()
              << " problems x " << tasks.size() << " tasks; STOMP " << attempts << " attempts/problem, OMPL "
              << ompl_attempts << "; " << st.time_limit_s << " s per attempt\n";

    std::vector<Attempt> all;
    json field_json = json::object();
    std::ofstream paths_csv(opt.out / "eef_paths.csv");
    paths_csv << "task,problem,method,arm,index,x,y,z\n";
    std::ofstream history_csv(opt.out / "cost_history.csv");
    history_csv << "task,problem,method,iteration,cost,phase,feasible\n";
    std::ofstream boxes_csv(opt.out / "scene_boxes.csv");
    boxes_csv << "task,name,cx,cy,cz,sx,sy,sz\n";  // the shelf's boxes (axis-aligned), for the figures
    std::array<int, 3> rule_count{0, 0, 0};

    for (const auto& task : tasks) {
      const std::string key = task == "Easy" ? "easy" : "hard";
      const auto t_field = std::chrono::steady_clock::now();
      ex::ShelfWorld world(model, scenes / (std::string("shelf_") + key + ".json"));
      const double world_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_field).count();
      const auto& fs = world.environment().stats();
      const double field_s = (fs.rasterize_ms + fs.edt_ms) / 1000.0;
      const mc::PrimitiveUnion<double> exact_env = mc::scene_primitive_union(world.scene());
      for (const auto& o : world.scene().objects)
        if (o.shape == mc::SceneShape::kBox)
          boxes_csv << task << "," << o.name << "," << o.X_W_O.p.x() << "," << o.X_W_O.p.y() << "," << o.X_W_O.p.z() << ","
                    << o.size.x() << "," << o.size.y() << "," << o.size.z() << "\n";
      field_json[task] = {{"field_build_s", field_s}, {"rasterize_ms", fs.rasterize_ms}, {"edt_ms", fs.edt_ms},
                          {"voxels", fs.voxels}, {"world_setup_s", world_s}};
      std::cout << "\n" << task << ": environment field " << fmt(field_s * 1000, 0) << " ms ("
                << fmt(fs.rasterize_ms, 0) << " rasterization + " << fmt(fs.edt_ms, 0) << " EDT, " << fs.voxels
                << " voxels)\n";

      for (const auto& [from, to] : problems) {
        const std::string pname = from + "-" + to;
        const VectorXd& start = configs.by_task.at(key).at(from);
        const VectorXd& goal = configs.by_task.at(key).at(to);
        const ProblemCheck pc = choose_check(world, exact_env, start, goal, task + " " + pname);
        ++rule_count[static_cast<std::size_t>(pc.rule - 1)];
        const bool use_exact = pc.settings.exact_field;
        const std::string field_name = pc.settings.label();
        FieldCheck voxel_check(world.robot(), planning_parts(world, world.environment().sdf(), pc.settings, *pc.pairs),
                               pc.settings.padding);
        FieldCheck exact_check(world.robot(), planning_parts(world, exact_env, pc.settings, *pc.pairs),
                               pc.settings.padding);
        if (pc.rule > 1) std::cout << "  " << task << " " << pname << ": rule " << pc.rule << " (" << field_name << ")\n";
        for (const auto& m : methods) {
          const int n_att = m.stomp ? attempts : ompl_attempts;
          for (int a = 0; a < n_att; ++a) {
            Attempt at;
            at.task = task;
            at.problem = pname;
            at.method = m.name;
            at.field = field_name;
            at.attempt = a;
            const std::uint64_t seed = opt.seed * 1000003ull + static_cast<std::uint64_t>(a);
            MatrixXd path;
            if (m.stomp) {
              auto run = [&](int threads) {
                return use_exact ? plan_stomp(world, model, exact_env, pc, m.severity, start, goal, seed, threads, st)
                                 : plan_stomp(world, model, world.environment().sdf(), pc, m.severity, start, goal,
                                              seed, threads, st);
              };
              const mp::PlanResult r = run(1);
              at.success = r.success;
              at.failure = r.failure;
              at.runtime_without_field_s = r.timings.total_s();
              at.iterations = r.stomp.iterations;
              at.duration = r.duration;
              path = r.path;
              if (two_threads) at.runtime_2threads_s = run(2).timings.total_s();
              if (a == 0)
                for (std::size_t i = 0; i < r.stomp.cost_history.size(); ++i)
                  history_csv << task << "," << pname << "," << m.name << "," << i + 1 << "," << r.stomp.cost_history[i]
                              << "," << r.stomp.phase_history[i] << "," << int(r.stomp.feasible_history[i]) << "\n";
            } else {
              ex::OmplSettings os;
              os.planner = m.ompl_planner;
              if (m.ompl_planner == "KPIECE1") os.range = 1.8;
              os.time_limit_s = st.ompl_time_limit_s;
              os.seed = seed;
              const auto t0 = std::chrono::steady_clock::now();
              auto valid = [&](const VectorXd& q) { return use_exact ? exact_check.free(q) : voxel_check.free(q); };
              const ex::OmplResult r = ex::ompl_plan(model.lower_limits(), model.upper_limits(), start, goal, valid, os);
              at.success = r.success;
              at.failure = r.reason;
              path = r.path;
              if (r.success) {
                const auto limits = mp::JointLimitVectors::of(model);
                const JointTrajectory traj = time_parameterize(path, limits.velocity, limits.acceleration);
                auto checker = world.exact_checker();
                mp::ValidationOptions vo;
                vo.delta = st.validation_delta;
                const auto v = mp::validate_plan(checker, world.robot(), path, traj, limits.lower, limits.upper,
                                                 limits.velocity, limits.acceleration, vo);
                if (!v.valid) {
                  at.success = false;
                  at.failure = "exact validation failed: " + v.reason;
                }
              }
              at.runtime_without_field_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            }
            at.runtime_s = at.runtime_without_field_s + (use_exact ? 0.0 : field_s);
            if (at.success) {
              MatrixXd L, R;
              const ex::PathLengths lengths =
                  ex::path_lengths(world.robot(), path, 20, a == 0 ? &L : nullptr, a == 0 ? &R : nullptr);
              at.joint_path = lengths.joint;
              at.eef_left = lengths.left * 100;
              at.eef_right = lengths.right * 100;
              if (a == 0)
                for (const auto& [arm, P] : {std::pair<const char*, const MatrixXd*>{"left", &L}, {"right", &R}})
                  for (Index k = 0; k < P->cols(); ++k)
                    paths_csv << task << "," << pname << "," << m.name << "," << arm << "," << k << "," << (*P)(0, k)
                              << "," << (*P)(1, k) << "," << (*P)(2, k) << "\n";
            }
            std::cout << "  " << std::left << std::setw(5) << task << std::setw(16) << pname << std::setw(11) << m.name
                      << " #" << std::setw(3) << a << (at.success ? " ok  " : " FAIL") << std::right << std::setw(9)
                      << fmt(at.runtime_without_field_s, 3) << " s"
                      << (at.success ? "  joint " + fmt(at.joint_path, 1) + " rad" : "  " + at.failure)
                      << "\n";
            all.push_back(at);
          }
        }
      }
    }

    // ---- tables and summary -------------------------------------------------------------------
    const bool any_stomp = std::any_of(methods.begin(), methods.end(), [](const Method& m) { return m.stomp; });
    const bool any_ompl = std::any_of(methods.begin(), methods.end(), [](const Method& m) { return !m.stomp; });
    std::ostringstream md;
    md << "# Centauro shelf experiment (thesis tables 4.1 and 4.2), simulated model\n\n"
       << "Mode " << to_string(opt.mode) << ", seed " << opt.seed << "; "
       << (any_stomp ? std::to_string(attempts) : std::string("no")) << " STOMP attempts per problem, "
       << (any_ompl ? std::to_string(ompl_attempts) : std::string("no")) << " OMPL; " << st.time_limit_s
       << " s per attempt; 1 thread (2-thread mean beside). Runtimes in s, "
       << "over successful attempts, including the environment field build as the thesis does (without it in its own "
       << "column). Thesis figures (i7-6700HQ) in parentheses; TrajOpt not run here (not packaged for Debian).\n\n"
       << "| Task | Method | Success | Mean | SD | Min | Max | Mean w/o field | Mean 2 threads | Joint [rad] | Left [cm] | "
          "Right [cm] | Combined [cm] |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    json summary;
    for (const auto& task : tasks) {
      for (const std::string mname : {"RRTConnect", "KPIECE", "TrajOpt", "Ours", "Ours-OV"}) {
        const auto& p = kThesis.at(task).at(mname);
        auto th = [&](double v, int prec = 2) { return " (" + fmt(v, prec) + ")"; };
        if (mname == "TrajOpt") {
          md << "| " << task << " | TrajOpt (not run) | (" << fmt(p.success) << ") | (" << fmt(p.mean) << ") | (" << fmt(p.sd)
             << ") | (" << fmt(p.min) << ") | (" << fmt(p.max) << ") | | | (" << fmt(p.joint, 1) << ") | (" << fmt(p.left, 0)
             << ") | (" << fmt(p.right, 0) << ") | (" << fmt(p.combined, 0) << ") |\n";
          continue;
        }
        if (std::none_of(methods.begin(), methods.end(), [&](const Method& m) { return m.name == mname; })) continue;
        const Stats s = stats_of(all, mname, task);
        const bool stomp = mname == "Ours" || mname == "Ours-OV";
        md << "| " << task << " | " << mname << " | " << fmt(s.attempts ? double(s.successes) / s.attempts : 0) << th(p.success)
           << " | " << fmt(s.mean) << th(p.mean) << " | " << fmt(s.sd) << th(p.sd) << " | " << fmt(s.min) << th(p.min) << " | "
           << fmt(s.max) << th(p.max) << " | " << fmt(s.mean_without_field) << " | "
           << (stomp && two_threads ? fmt(s.mean_2threads) : std::string("")) << " | " << fmt(s.joint, 1) << th(p.joint, 1)
           << " | " << fmt(s.left, 0) << th(p.left, 0) << " | " << fmt(s.right, 0) << th(p.right, 0) << " | "
           << fmt(s.left + s.right, 0) << th(p.combined, 0) << " |\n";
        summary[mname][task] = {{"success_rate", s.attempts ? double(s.successes) / s.attempts : 0.0},
                                {"runtime_mean_s", s.mean},
                                {"runtime_sd_s", s.sd},
                                {"runtime_min_s", s.min},
                                {"runtime_max_s", s.max},
                                {"runtime_mean_without_field_s", s.mean_without_field},
                                {"runtime_mean_2threads_s", stomp && two_threads ? json(s.mean_2threads) : json(nullptr)},
                                {"joint_path_rad", s.joint},
                                {"eef_path_left_cm", s.left},
                                {"eef_path_right_cm", s.right},
                                {"attempts", s.attempts}};
      }
    }
    md << "\nThe planners' check per problem (near-contact starts and goals, see centauro_shelf.cpp): "
       << rule_count[0] << " on the 1 cm voxel field with the scene's padding and margins, " << rule_count[1]
       << " on the exact analytic field (the voxel field rejected a start or goal the exact check accepts), "
       << rule_count[2] << " on the exact field with padding and margins lowered to what the endpoints allow; of "
       << problems.size() * tasks.size() << ".\n";
    std::cout << "\n" << md.str();
    std::ofstream(opt.out / "tables.md") << md.str();

    std::ofstream csv(opt.out / "attempts.csv");
    csv << "task,problem,method,attempt,field,success,runtime_s,runtime_without_field_s,runtime_2threads_s,joint_path_rad,"
           "eef_left_cm,eef_right_cm,iterations,duration_s,failure\n";
    for (const auto& a : all)
      csv << a.task << "," << a.problem << "," << a.method << "," << a.attempt << ",\"" << a.field << "\"," << a.success << ","
          << a.runtime_s << "," << a.runtime_without_field_s << "," << a.runtime_2threads_s << "," << a.joint_path << ","
          << a.eef_left << "," << a.eef_right << "," << a.iterations << "," << a.duration << ",\"" << a.failure << "\"\n";
    summary["mode"] = to_string(opt.mode);
    summary["seed"] = opt.seed;
    summary["field"] = field_json;
    summary["problems_by_check_rule"] = {{"voxel_nominal", rule_count[0]}, {"exact_field", rule_count[1]},
                                         {"exact_field_relaxed", rule_count[2]}};
    summary["simulated"] = "simulated Centauro model; no robot involved";
    std::ofstream(opt.out / "summary.json") << std::setw(2) << summary << "\n";
    paths_csv.close();
    history_csv.close();
    boxes_csv.close();
    const bool figures = ex::run_plot_script("planning/plot_centauro_shelf.py", opt.out);
    std::cout << "\nWrote " << (opt.out / "tables.md").string() << ", summary.json, attempts.csv, eef_paths.csv, "
              << "cost_history.csv, scene_boxes.csv";
    for (const char* png : {"eef_paths.png", "cost_history.png"})
      if (figures && std::filesystem::exists(opt.out / png)) std::cout << ", " << png;
    std::cout << (figures ? "" : " (no figures: see the message above)") << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "centauro_shelf: " << e.what() << "\n";
    return 1;
  }
}
