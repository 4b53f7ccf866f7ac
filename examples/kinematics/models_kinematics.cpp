// models_kinematics: loads every example robot model and reports its joints and limits, the
// accuracy of forward kinematics (against an independent published table) and of Jacobians
// (against finite differences), and how long FK and Jacobians take.
//
// Everything runs on the models written in examples/models/ — no robot hardware is involved.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/plot.hpp"
#include "common/robots.hpp"
#include "common/timing.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/dynamics.hpp"
#include "motiongen/kinematics/forward_kinematics.hpp"
#include "motiongen/kinematics/ik.hpp"
#include "motiongen/kinematics/jacobian.hpp"

using namespace motiongen;
using namespace motiongen::kinematics;
using nlohmann::json;

namespace {

// Accuracy gates: the example fails (and so does its ctest) if a model drifts past them.
constexpr double kMaxReferenceError = 1e-9;  // m and rad: FK against the published table
constexpr double kMaxJacobianError = 1e-6;   // finite differences with h = 1e-6

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

Eigen::VectorXd random_configuration(const Model<double>& model, Rng& rng) {
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    const auto& l = model.limits(i);
    q(i) = (std::isfinite(l.lower) && std::isfinite(l.upper)) ? rng.uniform(l.lower, l.upper) : rng.uniform(-M_PI, M_PI);
  }
  return q;
}

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

struct ArmResult {
  std::string arm;
  int dof = 0;
  double reference_position_error = -1, reference_rotation_error = -1;  // -1: no reference
  double jacobian_error = 0;
  double jacobian_ns = 0, fk_jacobian_ns = 0;
  double mean_manipulability = 0;
  // Dynamics of the arm as its own model (base -> tip path).
  double rnea_ns = 0, aba_ns = 0, crba_ns = 0;
  double aba_rnea_error = 0;   // max |ABA(RNEA(q, v, a)) - a|, rad/s²
  double crba_rnea_error = 0;  // max |M - [RNEA(q, 0, e_j) - RNEA(q, 0, 0)]_j|, relative to max |M|
};

// Times and checks RNEA, ABA and CRBA on one arm.
void measure_dynamics(const Model<double>& arm_model, Rng& rng, int samples, int batch, int repeats, ArmResult& ar) {
  Data<double> d(arm_model);
  const int n = arm_model.nq();
  std::vector<Eigen::VectorXd> Q, V, A, T;
  for (int k = 0; k < 256; ++k) {
    Q.push_back(random_configuration(arm_model, rng));
    V.push_back(Eigen::VectorXd::NullaryExpr(n, [&] { return rng.uniform(-1, 1); }));
    A.push_back(Eigen::VectorXd::NullaryExpr(n, [&] { return rng.uniform(-2, 2); }));
    T.emplace_back(n);
    rnea(arm_model, d, Q.back(), V.back(), A.back(), T.back());
  }
  Eigen::VectorXd tau(n), qdd(n), g(n), col(n);
  Eigen::MatrixXd M(n, n);
  for (int k = 0; k < samples; ++k) {
    const std::size_t i = static_cast<std::size_t>(k) & 255;
    forward_dynamics(arm_model, d, Q[i], V[i], T[i], qdd);
    ar.aba_rnea_error = std::max(ar.aba_rnea_error, (qdd - A[i]).lpNorm<Eigen::Infinity>());
    if (k < 50) {
      crba(arm_model, d, Q[i], M);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
      rnea(arm_model, d, Q[i], zero, zero, g);
      for (int j = 0; j < n; ++j) {
        rnea(arm_model, d, Q[i], zero, Eigen::VectorXd::Unit(n, j), col);
        ar.crba_rnea_error = std::max(ar.crba_rnea_error, (M.col(j) - (col - g)).lpNorm<Eigen::Infinity>() / M.lpNorm<Eigen::Infinity>());
      }
    }
  }
  ar.rnea_ns = examples::median_ns_per_call(
      [&](int k) {
        const std::size_t i = static_cast<std::size_t>(k) & 255;
        rnea(arm_model, d, Q[i], V[i], A[i], tau);
      },
      batch, repeats);
  ar.aba_ns = examples::median_ns_per_call(
      [&](int k) {
        const std::size_t i = static_cast<std::size_t>(k) & 255;
        forward_dynamics(arm_model, d, Q[i], V[i], T[i], qdd);
      },
      batch, repeats);
  ar.crba_ns = examples::median_ns_per_call([&](int k) { crba(arm_model, d, Q[static_cast<std::size_t>(k) & 255], M); },
                                            batch, repeats);
}

struct IkRow {
  std::string arm;
  int targets = 0, solved = 0;
  double mean_ms = 0, median_ms = 0, mean_iterations = 0;
};

struct RobotResult {
  std::string name;
  int dof = 0, links = 0, frames = 0, spheres = 0;
  double fk_ns = 0;
  std::vector<ArmResult> arms;
  IkRow ik;  // the first arm, TRAC-IK protocol
};

// TRAC-IK protocol on one arm: targets = FK of uniform in-limit configurations, seed midway between
// the limits, 1e-5 per component, a 5 ms budget, solve_ik's default method (Levenberg-Marquardt;
// the paper's SDLS is IkMethod::kSdls, compared in benchmarks/kinematics/bench_kinematics_ik_protocol) with
// seeded restarts; success re-checked by FK and the limits.
IkRow measure_ik(const Model<double>& model, const Chain& chain, const std::string& arm, int n, std::uint64_t seed) {
  Data<double> data(model), check(model);
  const Eigen::VectorXd mid = model.neutral_configuration();
  IkOptions<double> opt;
  opt.restarts = 1000000;
  opt.max_iterations = 1000000;
  opt.time_budget_s = 0.005;
  opt.seed = seed;
  IkResult<double> res(model);
  IkWorkspace<double> ws(model);
  Rng rng(seed + 1000);
  std::vector<double> times;
  IkRow row;
  row.arm = arm;
  row.targets = n;
  double iterations = 0;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd q = mid;
    for (int i : chain.q_indices) q(i) = rng.uniform(model.limits(i).lower, model.limits(i).upper);
    forward_kinematics(model, check, q, chain);
    const Pose<double> X = check.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
    const auto t0 = std::chrono::steady_clock::now();
    solve_ik(model, data, chain, IkTarget<double>::from_pose(X), mid, opt, ws, res);
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    iterations += res.iterations;
    forward_kinematics(model, check, res.q, chain);
    const Pose<double>& Y = check.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
    bool ok = pose_error(X.p, X.R, Y.p, Y.R).cwiseAbs().maxCoeff() < 1e-5;
    for (int i : chain.q_indices) ok = ok && res.q(i) >= model.limits(i).lower && res.q(i) <= model.limits(i).upper;
    row.solved += ok;
  }
  double sum = 0;
  for (double t : times) sum += t;
  row.mean_ms = sum / n;
  row.mean_iterations = iterations / n;
  std::nth_element(times.begin(), times.begin() + n / 2, times.end());
  row.median_ms = times[static_cast<std::size_t>(n / 2)];
  return row;
}

void print_joint_table(const Model<double>& m, std::ostream& csv) {
  std::cout << "| joint | type | lower (rad) | upper (rad) | velocity (rad/s) | effort (N·m) | acceleration (rad/s²) |\n"
            << "|---|---|---|---|---|---|---|\n";
  csv << "joint,type,lower,upper,velocity,effort,acceleration\n";
  for (int i = 0; i < m.nq(); ++i) {
    const auto& l = m.limits(i);
    std::cout << "| " << m.joint_name(i) << " | " << to_string(m.joint_type(i)) << " | " << fmt(l.lower, 5) << " | "
              << fmt(l.upper, 5) << " | " << fmt(l.velocity) << " | " << fmt(l.effort) << " | " << fmt(l.acceleration)
              << " |\n";
    csv << m.joint_name(i) << "," << to_string(m.joint_type(i)) << "," << l.lower << "," << l.upper << "," << l.velocity
        << "," << l.effort << "," << l.acceleration << "\n";
  }
  std::cout << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  const auto opt = examples::parse_options(
      argc, argv, "models_kinematics",
      "Loads each example robot model (URDF written from published facts) and prints its joints and limits,\n"
      "FK accuracy against an independent published table, Jacobian accuracy against finite differences,\n"
      "and FK / Jacobian timing (median over batches). Simulated models only: no hardware is involved.");
  try {
    const int n_accuracy = opt.pick(20000, 2000, 200);
    const int timing_repeats = opt.pick(201, 101, 21);
    const int timing_batch = 2000;
    const int n_ik = opt.pick(10000, 1000, 200);
    std::cout << "# models_kinematics (" << examples::to_string(opt.mode) << ", seed " << opt.seed << ")\n\n"
              << "Robot models written from published facts (examples/models/*/README.md); simulated, no hardware.\n\n";

    std::vector<RobotResult> results;
    // Tip positions of the first 3000 accuracy samples per arm, for plot_models_kinematics.py.
    std::ofstream points_csv(opt.out / "workspace_points.csv");
    points_csv << "robot,arm,x,y,z\n";
    bool gates_ok = true;
    for (const auto& spec : examples::example_robots(MOTIONGEN_MODELS_DIR)) {
      const Model<double> model = examples::load_robot(spec);
      Data<double> data(model);
      RobotResult rr;
      rr.name = spec.name;
      rr.dof = model.nq();
      rr.links = model.num_links();
      rr.frames = model.num_frames();
      for (const auto& c : model.collision_elements()) rr.spheres += c.type == ShapeType::kSphere;
      std::cout << "## " << spec.name << ": " << rr.dof << " joints, " << rr.links << " links, " << rr.frames
                << " frames, " << rr.spheres << " collision spheres, " << fmt(model.total_mass(), 5) << " kg\n\n";
      std::ofstream joints_csv(opt.out / ("joints_" + spec.name + ".csv"));
      print_joint_table(model, joints_csv);

      Rng rng(opt.seed);
      std::vector<Eigen::VectorXd> pool;
      for (int k = 0; k < 256; ++k) pool.push_back(random_configuration(model, rng));
      rr.fk_ns = examples::median_ns_per_call(
          [&](int k) { forward_kinematics(model, data, pool[static_cast<std::size_t>(k) & 255]); }, timing_batch,
          timing_repeats);

      for (const auto& arm : spec.arms) {
        ArmResult ar;
        ar.arm = arm.name;
        const Chain chain = make_chain(model, arm.base, arm.tip);
        ar.dof = chain.size();
        const int tip = chain.tip_frame, mount = model.frame_index(arm.mount);
        Eigen::MatrixXd J(6, chain.size());
        Data<double> d2(model);
        double max_p = 0, max_R = 0, max_J = 0, sum_m = 0;
        for (int k = 0; k < n_accuracy; ++k) {
          const Eigen::VectorXd q = random_configuration(model, rng);
          forward_kinematics(model, data, q);
          const Pose<double> X = data.X_W_frame[static_cast<std::size_t>(tip)];
          if (arm.reference) {
            const Pose<double> X_ref = data.X_W_frame[static_cast<std::size_t>(mount)] * arm.reference(chain.extract<double>(q));
            max_p = std::max(max_p, (X.p - X_ref.p).norm());
            max_R = std::max(max_R, rotation_vector(X.R * X_ref.R.transpose()).norm());
          }
          chain_jacobian(model, data, chain, J);
          const double w = manipulability(J);
          sum_m += w;
          if (k < 3000)
            points_csv << spec.name << "," << arm.name << "," << X.p.x() << "," << X.p.y() << "," << X.p.z() << "\n";
          if (k < n_accuracy / 10 + 1) {  // finite differences cost 2·dof FK calls each
            const double h = 1e-6;
            for (int c = 0; c < chain.size(); ++c) {
              Eigen::VectorXd qp = q, qm = q;
              qp(chain.q_indices[c]) += h;
              qm(chain.q_indices[c]) -= h;
              forward_kinematics(model, d2, qp);
              const Pose<double> Xp = d2.X_W_frame[static_cast<std::size_t>(tip)];
              forward_kinematics(model, d2, qm);
              const Pose<double> Xm = d2.X_W_frame[static_cast<std::size_t>(tip)];
              Eigen::Matrix<double, 6, 1> col;
              col << (Xp.p - Xm.p) / (2 * h), rotation_vector(Xp.R * Xm.R.transpose()) / (2 * h);
              max_J = std::max(max_J, (col - J.col(c)).lpNorm<Eigen::Infinity>());
            }
          }
        }
        if (arm.reference) {
          ar.reference_position_error = max_p;
          ar.reference_rotation_error = max_R;
          gates_ok = gates_ok && max_p < kMaxReferenceError && max_R < kMaxReferenceError;
        }
        ar.jacobian_error = max_J;
        gates_ok = gates_ok && max_J < kMaxJacobianError;
        ar.mean_manipulability = sum_m / n_accuracy;

        ar.jacobian_ns = examples::median_ns_per_call([&](int) { chain_jacobian(model, data, chain, J); }, timing_batch,
                                                      timing_repeats);
        ar.fk_jacobian_ns = examples::median_ns_per_call(
            [&](int k) {
              forward_kinematics(model, data, pool[static_cast<std::size_t>(k) & 255]);
              chain_jacobian(model, data, chain, J);
            },
            timing_batch, timing_repeats);
        measure_dynamics(chain_model(model, arm.base, model.frame(chain.tip_frame).name), rng, n_accuracy, timing_batch,
                         timing_repeats, ar);
        gates_ok = gates_ok && ar.aba_rnea_error < 1e-8 && ar.crba_rnea_error < 1e-12;
        rr.arms.push_back(ar);
        if (rr.arms.size() == 1) rr.ik = measure_ik(model, chain, arm.name, n_ik, opt.seed);
      }
      results.push_back(rr);
    }

    // ---- tables --------------------------------------------------------------------------
    std::cout << "## Accuracy (" << n_accuracy << " random in-limit configurations; Jacobian on " << n_accuracy / 10 + 1
              << ")\n\n| robot | arm | dof | FK vs published DH: max position error (m) | max rotation error (rad) | "
                 "Jacobian vs finite differences: max error | mean manipulability |\n|---|---|---|---|---|---|---|\n";
    std::ofstream acc_csv(opt.out / "accuracy.csv"), time_csv(opt.out / "timing.csv");
    acc_csv << "robot,arm,dof,fk_reference_max_position_error_m,fk_reference_max_rotation_error_rad,jacobian_fd_max_error,"
               "mean_manipulability\n";
    for (const auto& r : results)
      for (const auto& a : r.arms) {
        const bool has_ref = a.reference_position_error >= 0;
        std::cout << "| " << r.name << " | " << a.arm << " | " << a.dof << " | "
                  << (has_ref ? fmt(a.reference_position_error) : "no published table") << " | "
                  << (has_ref ? fmt(a.reference_rotation_error) : "–") << " | " << fmt(a.jacobian_error) << " | "
                  << fmt(a.mean_manipulability) << " |\n";
        acc_csv << r.name << "," << a.arm << "," << a.dof << "," << a.reference_position_error << ","
                << a.reference_rotation_error << "," << a.jacobian_error << "," << a.mean_manipulability << "\n";
      }
    std::cout << "\n## Timing (median of " << timing_repeats << " batches of " << timing_batch
              << " calls; this machine, shared and noisy)\n\n"
              << "| robot | arm | FK, all links and frames (µs) | chain Jacobian after FK (µs) | FK + chain Jacobian (µs) |\n"
              << "|---|---|---|---|---|\n";
    time_csv << "robot,arm,fk_all_links_us,chain_jacobian_us,fk_plus_chain_jacobian_us\n";
    for (const auto& r : results)
      for (const auto& a : r.arms) {
        std::cout << "| " << r.name << " | " << a.arm << " | " << fmt(r.fk_ns / 1000) << " | " << fmt(a.jacobian_ns / 1000)
                  << " | " << fmt(a.fk_jacobian_ns / 1000) << " |\n";
        time_csv << r.name << "," << a.arm << "," << r.fk_ns / 1000 << "," << a.jacobian_ns / 1000 << ","
                 << a.fk_jacobian_ns / 1000 << "\n";
      }
    std::cout << "\n## Dynamics of each arm as its own model (median µs per call; checks over " << n_accuracy
              << " configurations)\n\n| robot | arm | RNEA (µs) | ABA (µs) | CRBA (µs) | max \\|ABA(RNEA(q,v,a)) − a\\| (rad/s²) | "
                 "CRBA vs RNEA columns (relative) |\n|---|---|---|---|---|---|---|\n";
    std::ofstream dyn_csv(opt.out / "dynamics.csv");
    dyn_csv << "robot,arm,rnea_us,aba_us,crba_us,aba_rnea_max_error,crba_rnea_relative_error\n";
    for (const auto& r : results)
      for (const auto& a : r.arms) {
        std::cout << "| " << r.name << " | " << a.arm << " | " << fmt(a.rnea_ns / 1000) << " | " << fmt(a.aba_ns / 1000)
                  << " | " << fmt(a.crba_ns / 1000) << " | " << fmt(a.aba_rnea_error) << " | " << fmt(a.crba_rnea_error)
                  << " |\n";
        dyn_csv << r.name << "," << a.arm << "," << a.rnea_ns / 1000 << "," << a.aba_ns / 1000 << "," << a.crba_ns / 1000
                << "," << a.aba_rnea_error << "," << a.crba_rnea_error << "\n";
      }
    std::cout << "\n## Inverse kinematics, TRAC-IK protocol (" << n_ik
              << " random reachable poses, 1e-5 per component, 5 ms budget, seed midway between the limits; "
              << to_string(IkOptions<double>{}.method)
              << " (solve_ik's default) with seeded restarts)\n\n| robot | arm | solve rate | mean time (ms) | median time (ms) | mean iterations |\n"
                 "|---|---|---|---|---|---|\n";
    std::ofstream ik_csv(opt.out / "ik.csv");
    ik_csv << "robot,arm,targets,solved,solve_rate,mean_time_ms,median_time_ms,mean_iterations\n";
    for (const auto& r : results) {
      const double rate = double(r.ik.solved) / r.ik.targets;
      std::cout << "| " << r.name << " | " << r.ik.arm << " | " << fmt(100 * rate, 4) << " % | " << fmt(r.ik.mean_ms)
                << " | " << fmt(r.ik.median_ms) << " | " << fmt(r.ik.mean_iterations) << " |\n";
      ik_csv << r.name << "," << r.ik.arm << "," << r.ik.targets << "," << r.ik.solved << "," << rate << ","
             << r.ik.mean_ms << "," << r.ik.median_ms << "," << r.ik.mean_iterations << "\n";
    }
    std::cout << "\nPublished on this protocol (TRAC-IK README v1.5.1, other model files): Baxter TRAC-IK 99.83 % in "
                 "0.37 ms (KDL 61.43 %), UR5 99.17 % in 0.37 ms (KDL 16.52 %). benchmarks/kinematics/bench_kinematics_ik_protocol "
                 "runs KDL's solvers on the same targets.\n";
    std::cout << "\nRNEA agreement with KDL's ChainIdSolver_RNE (an independent implementation) is checked in "
                 "tests/kinematics (RneaVsKdl) and reported by benchmarks/kinematics/bench_kinematics (counter max_abs_diff_Nm); "
                 "examples do not link KDL.\n";
    std::cout << "\nFor scale (not measured here): KDL takes about 0.8–1.8 µs (FK) and 2.2–4.4 µs (Jacobian) on these "
                 "arms on this kind of machine; Pinocchio reports 0.86 µs and 1.0 µs on a 6-DoF UR5 (Apple M2). "
                 "benchmarks/kinematics/bench_kinematics runs KDL beside motiongen in one process.\n";

    // ---- summary.json --------------------------------------------------------------------
    json summary;
    for (const auto& r : results) {
      json jr{{"dof", r.dof}, {"links", r.links}, {"frames", r.frames}, {"collision_spheres", r.spheres},
              {"fk_time_us", r.fk_ns / 1000},
              {"solve_rate", double(r.ik.solved) / r.ik.targets},
              {"mean_time_ms", r.ik.mean_ms},
              {"median_time_ms", r.ik.median_ms},
              {"ik_targets", r.ik.targets},
              {"ik_arm", r.ik.arm}};
      for (const auto& a : r.arms) {
        json ja{{"dof", a.dof},
                {"jacobian_fd_max_error", a.jacobian_error},
                {"chain_jacobian_time_us", a.jacobian_ns / 1000},
                {"fk_plus_jacobian_time_us", a.fk_jacobian_ns / 1000},
                {"mean_manipulability", a.mean_manipulability},
                {"rnea_time_us", a.rnea_ns / 1000},
                {"aba_time_us", a.aba_ns / 1000},
                {"crba_time_us", a.crba_ns / 1000},
                {"aba_rnea_max_error", a.aba_rnea_error},
                {"crba_rnea_relative_error", a.crba_rnea_error}};
        if (a.reference_position_error >= 0) {
          ja["fk_reference_max_position_error_m"] = a.reference_position_error;
          ja["fk_reference_max_rotation_error_rad"] = a.reference_rotation_error;
        }
        jr["arms"][a.arm] = ja;
      }
      summary[r.name] = jr;
    }
    summary["run"] = {{"mode", examples::to_string(opt.mode)}, {"seed", opt.seed}, {"accuracy_samples", n_accuracy},
                      {"hardware", "none: simulated models only"}};
    {
      std::ofstream f(opt.out / "summary.json");
      f << summary.dump(2) << "\n";
    }
    points_csv.close();

    // Self-check: summary.json parses back with a finite figure for every model and arm.
    std::ifstream back(opt.out / "summary.json");
    const json parsed = json::parse(back);
    bool well_formed = true;
    for (const auto& r : results) {
      well_formed = well_formed && parsed.contains(r.name) && parsed[r.name]["fk_time_us"].is_number() &&
                    parsed[r.name]["solve_rate"].is_number() && parsed[r.name]["mean_time_ms"].is_number();
      for (const auto& a : r.arms) well_formed = well_formed && parsed[r.name]["arms"][a.arm]["jacobian_fd_max_error"].is_number();
    }
    std::cout << "\nWrote " << (opt.out / "summary.json").string() << ", accuracy.csv, timing.csv, dynamics.csv, ik.csv, joints_*.csv, "
              << "workspace_points.csv\n";
    const bool figures_ok = examples::run_plot_script("kinematics/plot_models_kinematics.py", opt.out);
    if (!well_formed) {
      std::cerr << "models_kinematics: summary.json is not well formed\n";
      return 1;
    }
    if (!gates_ok) {
      std::cerr << "models_kinematics: an accuracy gate failed (FK vs reference < " << kMaxReferenceError
                << ", Jacobian vs finite differences < " << kMaxJacobianError
                << ", ABA(RNEA) < 1e-8, CRBA vs RNEA < 1e-12)\n";
      return 1;
    }
    return figures_ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "models_kinematics: " << e.what() << "\n";
    return 1;
  }
}
