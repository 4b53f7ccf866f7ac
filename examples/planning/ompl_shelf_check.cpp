// ompl_shelf_check: the OMPL baseline (RRTConnect, KPIECE1; ompl_baseline.hpp) on the shelf
// experiment's problems (thesis ch. 4.5.2) with the configurations of shelf_configurations.json,
// each path validated exactly as the thesis validates: the unpadded spheres against the exact
// scene (FCL), the static body's primitives and each other, densely enough that no sphere moves
// more than 1 cm between checks (validate_trajectory), and the joint limits.
//
// OMPL's state validity is the planners' field check (ShelfWorld): the collision report with the
// scene's 1 cm padding and 1 cm static-body margin, and the environment margin (5 cm) and the
// self-collision padding lowered only as far as the problem's start and goal need, less 1 cm of
// environment room and 5 mm of self-pair room around them: the deep-in-cell configurations
// cannot keep 5 cm from the cell walls (shelf_configurations.json), a planner cannot leave a
// start it calls invalid, and one that meets the margin by a millimetre leaves the trees no room.
// The margin and padding used are printed per problem.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "ompl_baseline.hpp"
#include "shelf_world.hpp"

namespace {

using namespace motiongen;
using Eigen::VectorXd;
using json = nlohmann::json;

VectorXd from_json(const json& a, Index n, const std::string& what) {
  check(a.is_array() && static_cast<Index>(a.size()) == n, "ompl_shelf_check: ", what, " must be an array of ", n,
        " numbers");
  VectorXd q(n);
  for (Index i = 0; i < n; ++i) q(i) = a[static_cast<std::size_t>(i)].get<double>();
  return q;
}

double floor_to(double v, double step) { return std::floor(v / step) * step; }

}  // namespace

int main(int argc, char** argv) {
  const auto opt = examples::parse_options(
      argc, argv, "ompl_shelf_check",
      "Plans the shelf experiment's Neutral->Bottom and Neutral->Top problems (thesis ch. 4.5.2)\n"
      "with OMPL's RRTConnect and KPIECE1 (the thesis's tuned parameters) on the 14-DoF Centauro\n"
      "model, the field check as OMPL's validity, and validates each path exactly (FCL, static\n"
      "body, self, joint limits; 1 cm sphere travel between checks). Simulated model only.",
      {{"configurations", "configurations file",
        std::string(MOTIONGEN_EXAMPLES_DIR) + "/planning/shelf_configurations.json"},
       {"time-limit", "seconds per OMPL attempt (0: mode default; the thesis: 60)", "0"},
       {"attempts", "attempts per problem and planner (0: mode default)", "0"},
       {"environment-margin", "OMPL's environment margin in m (auto: the scene's, lowered as the file comment says)",
        "auto"}});
  try {
    std::ifstream in(opt.extra.at("configurations"));
    check(in.good(), "ompl_shelf_check: cannot read '", opt.extra.at("configurations"), "'");
    const json cfg = json::parse(in);
    check(cfg.value("format_version", 0) == 1, "ompl_shelf_check: '", opt.extra.at("configurations"),
          "': format_version must be 1");
    const auto model = examples::centauro_planning_model();
    const Index n = model.nq();
    for (Index i = 0; i < n; ++i)
      check(cfg["joints"][static_cast<std::size_t>(i)].get<std::string>() == model.joint_name(static_cast<int>(i)),
            "ompl_shelf_check: joint ", i, " of the configurations file is '", cfg["joints"][static_cast<std::size_t>(i)],
            "', the model's '", model.joint_name(static_cast<int>(i)), "'");

    double time_limit = std::stod(opt.extra.at("time-limit"));
    if (time_limit <= 0) time_limit = opt.pick(60.0, 20.0, 5.0);
    int attempts = std::stoi(opt.extra.at("attempts"));
    if (attempts <= 0) attempts = opt.pick(5, 2, 1);
    const double kDelta = 0.01;  // sphere travel between exact checks (m)
    const double kEnvRoom = 0.01, kSelfRoom = 0.005;  // room around start and goal (m), see below
    // (ompl_plan silences OMPL itself)

    struct Problem {
      std::string shelf, goal;
    };
    std::vector<Problem> problems;
    if (opt.mode == examples::RunMode::kSmoke)
      problems = {{"easy", "bottom"}};
    else
      problems = {{"easy", "bottom"}, {"easy", "top"}, {"hard", "bottom"}, {"hard", "top"}};

    std::ofstream csv(opt.out / "attempts.csv");
    csv << "shelf,problem,planner,attempt,seed,success,plan_time_s,simplify_time_s,waypoints,validated,"
           "joint_length_rad,left_tool_m,right_tool_m,env_margin_used,self_padding_used,reason\n";
    json runs = json::array();
    std::cout << std::fixed << std::setprecision(3)
              << "shelf problem          planner     seed  success  plan [s]  simplify [s]  validated  joint [rad]  "
                 "tools L/R [m]\n";
    std::map<std::string, std::unique_ptr<examples::ShelfWorld>> worlds;
    std::uint64_t attempt_seed = opt.seed * 1000;
    bool determinism_ok = true, determinism_checked = false;
    for (const Problem& pr : problems) {
      auto& world = worlds[pr.shelf];
      if (!world) world = std::make_unique<examples::ShelfWorld>(model, examples::shelf_scene_file("shelf_" + pr.shelf));
      const VectorXd start = from_json(cfg[pr.shelf]["neutral"], n, pr.shelf + ".neutral");
      const VectorXd goal = from_json(cfg[pr.shelf][pr.goal], n, pr.shelf + "." + pr.goal);
      // The margins the start and goal allow (file comment) with room to move around them: an
      // endpoint that meets its margin by 0.5 mm sits in a pocket OMPL's trees cannot grow out of
      // (measured: no solution in 30 s with either planner). Floored to 0.5 mm.
      const auto cs = world->clearances(start), cg = world->clearances(goal);
      double env_margin = std::min(world->scene().environment_margin,
                                         floor_to(std::min(cs.env, cg.env) - kEnvRoom, 0.0005));
      const double self_pad = std::min(world->scene().padding,
                                       floor_to(world->scene().padding + (std::min(cs.self, cg.self) - kSelfRoom) / 2, 0.0005));
      if (opt.extra.at("environment-margin") != "auto")
        env_margin = std::min(env_margin, std::stod(opt.extra.at("environment-margin")));
      world->set_relaxed(std::max(env_margin, 0.0), std::max(self_pad, 0.0));
      long checks = 0, valid_checks = 0;
      const auto valid = [&](const VectorXd& q) {
        const bool ok = world->relaxed_free(q);
        ++checks;
        valid_checks += ok;
        return ok;
      };
      std::cout << "  " << pr.shelf << " neutral->" << pr.goal << ": environment margin " << env_margin
                << " m, self padding " << self_pad << " m (scene: " << world->scene().environment_margin << ", "
                << world->scene().padding << ")\n";
      const std::string name = "neutral->" + pr.goal;
      for (const std::string planner : {"RRTConnect", "KPIECE1"}) {
        examples::OmplSettings s = planner == "RRTConnect" ? examples::OmplSettings{} : examples::OmplSettings::kpiece();
        s.time_limit_s = time_limit;
        for (int a = 0; a < attempts; ++a) {
          s.seed = ++attempt_seed;
          checks = valid_checks = 0;
          const examples::OmplResult r = examples::ompl_plan(model.lower_limits(), model.upper_limits(), start, goal,
                                                             valid, s);
          bool validated = false;
          std::string why = r.reason;
          examples::PathLengths L;
          if (r.success) {
            bool in_limits = true;
            for (Index k = 0; k < r.path.cols(); ++k)
              in_limits = in_limits && (r.path.col(k).array() >= model.lower_limits().array()).all() &&
                          (r.path.col(k).array() <= model.upper_limits().array()).all();
            auto checker = world->exact_checker();
            const collision::TrajectoryCheck tc = collision::validate_trajectory(checker, world->robot(), r.path, kDelta);
            validated = in_limits && tc.valid;
            if (!in_limits) why = "a waypoint outside the joint limits";
            if (!tc.valid)
              why = "exact collision at segment " + std::to_string(tc.segment) + ", t " + std::to_string(tc.t) +
                    ": sphere " + std::to_string(tc.sphere) + " with " + tc.object;
            L = examples::path_lengths(world->robot(), r.path, 50);
            // Determinism: the first successful attempt again with its seed must give the same path.
            if (!determinism_checked) {
              determinism_checked = true;
              const examples::OmplResult again = examples::ompl_plan(model.lower_limits(), model.upper_limits(), start,
                                                                     goal, valid, s);
              determinism_ok = again.success && again.path.rows() == r.path.rows() &&
                               again.path.cols() == r.path.cols() && again.path == r.path;
            }
          }
          std::cout << std::setw(5) << pr.shelf << " " << std::setw(16) << name << " " << std::setw(10) << planner << " "
                    << std::setw(5) << s.seed << "  " << std::setw(7) << r.success << "  " << std::setw(8)
                    << r.plan_time_s << "  " << std::setw(12) << r.simplify_time_s << "  " << std::setw(9) << validated
                    << "  " << std::setw(11) << L.joint << "  " << L.left << "/" << L.right
                    << "  checks " << checks << " (" << std::setprecision(1) << 100.0 * valid_checks / std::max(checks, 1L)
                    << " % valid)" << std::setprecision(3) << (why.empty() ? "" : "  (" + why + ")") << "\n";
          csv << pr.shelf << "," << name << "," << planner << "," << a << "," << s.seed << "," << r.success << ","
              << r.plan_time_s << "," << r.simplify_time_s << "," << r.path.cols() << "," << validated << "," << L.joint
              << "," << L.left << "," << L.right << "," << env_margin << "," << self_pad << ",\"" << why << "\"\n";
          runs.push_back({{"shelf", pr.shelf}, {"problem", name}, {"planner", planner}, {"seed", s.seed},
                          {"success", r.success}, {"plan_time_s", r.plan_time_s},
                          {"simplify_time_s", r.simplify_time_s}, {"validated", validated},
                          {"joint_length_rad", L.joint}, {"left_tool_m", L.left}, {"right_tool_m", L.right},
                          {"validity_checks", checks}, {"environment_margin_used", env_margin}, {"self_padding_used", self_pad}, {"reason", why}});
        }
      }
    }
    std::cout << "same seed, same path (first successful attempt planned twice): "
              << (determinism_checked ? (determinism_ok ? "yes" : "NO") : "not checked (no success)") << "\n";
    json summary = {{"runs", runs},
                    {"time_limit_s", time_limit},
                    {"attempts", attempts},
                    {"validation_delta_m", kDelta},
                    {"determinism", {{"checked", determinism_checked}, {"same_path", determinism_ok}}},
                    {"mode", examples::to_string(opt.mode)},
                    {"seed", opt.seed},
                    {"note", "simulated Centauro model; OMPL 1.5 for comparison only"}};
    std::ofstream(opt.out / "summary.json") << summary.dump(2) << "\n";
    std::cout << "wrote " << (opt.out / "summary.json").string() << ", attempts.csv\n";
    return determinism_ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "ompl_shelf_check: " << e.what() << "\n";
    return 1;
  }
}
