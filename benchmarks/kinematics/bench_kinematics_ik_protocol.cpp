// The TRAC-IK protocol (Beeson & Ames 2015; TRAC-IK README v1.5.1): random reachable poses (FK of
// configurations drawn uniformly within the limits), 1e-5 on each of x, y, z and the three
// rotation components, a 5 ms budget, the seed midway between the limits, time averaged over
// successes and failures. motiongen's Levenberg-Marquardt (the default), SDLS, DLS and
// pseudo-inverse (all with seeded restarts) beside KDL's ChainIkSolverPos_NR_JL and
// ChainIkSolverPos_LMA, on the same targets, same run. The last column is each row's mean time
// over KDL NR_JL's on the same arm (timings on a shared machine are noisy; the ratio less so).
//
// Success is judged here, not by each solver: FK of the returned configuration (motiongen's FK,
// cross-checked against KDL's in tests/kinematics) within 1e-5 on every component, and every joint
// within its limits (LMA ignores limits: its out-of-limit answers count as failures).
//
// usage: bench_kinematics_ik_protocol [--targets N] [--seed N] [--out DIR]   (default 10000)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <urdf_parser/urdf_parser.h>

#include "kdl_bridge.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/ik.hpp"
#include "motiongen/kinematics/urdf.hpp"

using namespace motiongen;
using namespace motiongen::kinematics;
using Clock = std::chrono::steady_clock;

namespace {

struct Arm {
  std::string name, urdf, base, tip;
  std::vector<std::pair<std::string, double>> locked;
};

struct Row {
  std::string arm, solver;
  int targets = 0, solved = 0;
  double mean_ms = 0, median_ms = 0;
  double mean_iterations = -1;  // motiongen only
};

constexpr double kTolerance = 1e-5;
constexpr double kBudgetS = 0.005;

bool in_limits(const Model<double>& m, const Chain& c, const Eigen::VectorXd& q) {
  for (int i : c.q_indices)
    if (!(q(i) >= m.limits(i).lower && q(i) <= m.limits(i).upper)) return false;
  return true;
}

bool reaches(const Model<double>& m, Data<double>& d, const Chain& c, const Pose<double>& target, const Eigen::VectorXd& q) {
  forward_kinematics(m, d, q, c);
  const Pose<double>& X = d.X_W_frame[static_cast<std::size_t>(c.tip_frame)];
  return pose_error(target.p, target.R, X.p, X.R).cwiseAbs().maxCoeff() < kTolerance && in_limits(m, c, q);
}

Row summarize(const std::string& arm, const std::string& solver, std::vector<double>& times_ms, int solved) {
  Row r;
  r.arm = arm;
  r.solver = solver;
  r.targets = static_cast<int>(times_ms.size());
  r.solved = solved;
  double sum = 0;
  for (double t : times_ms) sum += t;
  r.mean_ms = sum / times_ms.size();
  std::nth_element(times_ms.begin(), times_ms.begin() + times_ms.size() / 2, times_ms.end());
  r.median_ms = times_ms[times_ms.size() / 2];
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int n_targets = 10000;
  std::uint64_t seed = 1;
  std::filesystem::path out = "results/bench_kinematics_ik_protocol";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--targets" && i + 1 < argc) {
      n_targets = std::stoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::stoull(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::cout << "usage: bench_kinematics_ik_protocol [--targets N] [--seed N] [--out DIR]\n"
                   "The TRAC-IK protocol (see the file comment) for motiongen's Levenberg-Marquardt, SDLS, DLS,\n"
                   "pseudo-inverse and KDL's "
                   "NR_JL and LMA on the Baxter, UR5e and Centauro arms (simulated models).\n";
      return a == "--help" ? 0 : 2;
    }
  }
  if (n_targets < 1) {
    std::cerr << "bench_kinematics_ik_protocol: --targets must be positive\n";
    return 2;
  }
  std::filesystem::create_directories(out);
  const std::string models = MOTIONGEN_MODELS_DIR;
  const std::vector<Arm> arms{{"Baxter", models + "/baxter/baxter.urdf", "base", "left_hand", {}},
                              {"UR5e", models + "/ur5e_sih/ur5e_sih.urdf", "base_link", "tool0", {}},
                              {"Centauro", models + "/centauro/centauro.urdf", "torso_2", "arm1_7", {{"torso_yaw", 0.0}}}};
  std::vector<Row> rows;
  for (const Arm& arm : arms) {
    Model<double> model = load_urdf_file(arm.urdf);
    if (!arm.locked.empty()) model = ModelBuilder<double>(model).lock_joints(arm.locked).build();
    Data<double> data(model), check(model);
    const Chain chain = make_chain(model, arm.base, arm.tip);
    const Eigen::VectorXd mid = model.neutral_configuration();

    // Targets: FK of uniform in-limit configurations of the chain's joints.
    Rng rng(seed);
    std::vector<Pose<double>> targets;
    for (int k = 0; k < n_targets; ++k) {
      Eigen::VectorXd q = mid;
      for (int i : chain.q_indices) q(i) = rng.uniform(model.limits(i).lower, model.limits(i).upper);
      forward_kinematics(model, check, q, chain);
      targets.push_back(check.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
    }

    // motiongen: the four methods with the same budget and restart policy.
    for (IkMethod method : {IkMethod::kLevenbergMarquardt, IkMethod::kSdls, IkMethod::kDls, IkMethod::kPseudoInverse}) {
      IkOptions<double> opt;
      opt.method = method;
      opt.time_budget_s = kBudgetS;
      opt.max_iterations = 1000000;  // the time budget decides
      opt.restarts = 1000000;
      opt.seed = seed;
      opt.tolerance = kTolerance;
      IkResult<double> res(model);
      IkWorkspace<double> ws(model);
      std::vector<double> times;
      int solved = 0;
      double iterations = 0;
      for (const auto& X : targets) {
        const auto t0 = Clock::now();
        solve_ik(model, data, chain, IkTarget<double>::from_pose(X), mid, opt, ws, res);
        times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        solved += reaches(model, check, chain, X, res.q);
        iterations += res.iterations;
      }
      rows.push_back(summarize(arm.name, std::string("motiongen ") + to_string(method) + " (restarts)", times, solved));
      rows.back().mean_iterations = iterations / n_targets;
      std::cerr << arm.name << " " << rows.back().solver << " done\n";
    }

    // KDL on the same chain (built from the urdfdom model), same seed and targets.
    const auto urdf_model = urdf::parseURDFFile(arm.urdf);
    const KDL::Chain kchain = test::kdl_chain(*urdf_model, arm.base, arm.tip);
    const unsigned n = kchain.getNrOfJoints();
    KDL::JntArray qmin(n), qmax(n), kseed(n), kout(n);
    for (unsigned j = 0; j < n; ++j) {
      const int i = chain.q_indices[j];
      qmin(j) = model.limits(i).lower;
      qmax(j) = model.limits(i).upper;
      kseed(j) = mid(i);
    }
    KDL::ChainFkSolverPos_recursive kfk(kchain);
    KDL::ChainIkSolverVel_pinv kvel(kchain);
    KDL::ChainIkSolverPos_NR_JL nr_jl(kchain, qmin, qmax, kfk, kvel, 100, kTolerance);
    KDL::ChainIkSolverPos_LMA lma(kchain, 1e-10, 500);
    // KDL's chain starts at arm.base: express targets in that frame.
    forward_kinematics(model, check, mid, chain);
    const Pose<double> X_W_base = check.X_W_link[static_cast<std::size_t>(model.link_index(arm.base))];
    for (int which = 0; which < 2; ++which) {
      std::vector<double> times;
      int solved = 0;
      for (const auto& X : targets) {
        const Pose<double> X_b = X_W_base.inverse() * X;
        KDL::Frame F;
        for (int r = 0; r < 3; ++r) {
          F.p(r) = X_b.p(r);
          for (int c = 0; c < 3; ++c) F.M(r, c) = X_b.R(r, c);
        }
        const auto t0 = Clock::now();
        if (which == 0)
          nr_jl.CartToJnt(kseed, F, kout);
        else
          lma.CartToJnt(kseed, F, kout);
        times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        Eigen::VectorXd q = mid;
        for (unsigned j = 0; j < n; ++j) q(chain.q_indices[j]) = kout(j);
        solved += reaches(model, check, chain, X, q);
      }
      rows.push_back(summarize(arm.name, which == 0 ? "KDL ChainIkSolverPos_NR_JL" : "KDL ChainIkSolverPos_LMA (in-limit answers)",
                               times, solved));
      std::cerr << arm.name << " " << rows.back().solver << " done\n";
    }
  }

  std::ofstream csv(out / "ik_protocol.csv");
  csv << "arm,solver,targets,solved,solve_rate,mean_time_ms,median_time_ms,mean_iterations,mean_over_kdl_nr_jl\n";
  std::cout << "# TRAC-IK protocol: " << n_targets << " random reachable poses per arm, 1e-5 per component, "
            << kBudgetS * 1000 << " ms budget, seed midway between the limits (simulated models)\n\n"
            << "| arm | solver | solve rate | mean time (ms) | median time (ms) | mean iterations | mean / KDL NR_JL |\n"
               "|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    const double rate = double(r.solved) / r.targets;
    double kdl_mean = 0;
    for (const auto& k : rows)
      if (k.arm == r.arm && k.solver == "KDL ChainIkSolverPos_NR_JL") kdl_mean = k.mean_ms;
    const double ratio = r.mean_ms / kdl_mean;
    char its[32] = "-";
    if (r.mean_iterations >= 0) std::snprintf(its, sizeof its, "%.1f", r.mean_iterations);
    std::printf("| %s | %s | %.2f %% | %.4f | %.4f | %s | %.3f |\n", r.arm.c_str(), r.solver.c_str(), 100 * rate, r.mean_ms,
                r.median_ms, its, ratio);
    csv << r.arm << "," << r.solver << "," << r.targets << "," << r.solved << "," << rate << "," << r.mean_ms << ","
        << r.median_ms << "," << r.mean_iterations << "," << ratio << "\n";
  }
  std::cout << "\nPublished on this protocol (TRAC-IK README v1.5.1, other model files): Baxter TRAC-IK 99.83 % in "
               "0.37 ms, KDL 61.43 % in 2.15 ms; UR5 TRAC-IK 99.17 % in 0.37 ms, KDL 16.52 % in 4.21 ms.\n";
  return 0;
}
