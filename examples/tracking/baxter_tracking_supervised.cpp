// Thesis ch. 2 (tables 2.1-2.3): supervised reference correction on a SIMULATED flexible-joint
// Baxter arm (sim/baxter.hpp; the thesis used the real robot). Records functional trajectories
// on the plant, trains FIN on them, inverts the data and trains the correction models (FIN_f-DWH,
// FIN_u-DWH, DWH, MLP, RNN), then runs unseen trajectories with each model as an outer loop over
// the inverse-dynamics baseline controller, with and without payloads, and prints the thesis's
// tables beside the measured ones.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/plot.hpp"
#include "motiongen/collision/self_collision.hpp"
#include "motiongen/collision/sphere_robot.hpp"
#include "motiongen/kinematics/limits_file.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "motiongen/nn/models.hpp"
#include "motiongen/nn/serialize.hpp"
#include "motiongen/sim/baxter.hpp"
#include "motiongen/tracking/learning.hpp"

using namespace motiongen;
using Json = nlohmann::ordered_json;

namespace {

// The thesis's numbers (tables 2.1, 2.2, 2.3): joint position error (1e-2 rad), joint velocity
// error (1e-2 rad/s), end-effector error (cm), extra time (s); payload rows position and velocity.
struct ThesisRow {
  double pos, vel, eef, extra;
};
const std::map<std::string, ThesisRow> kThesis = {
    {"Baseline", {6.90, 32.55, 2.98, 0.75}}, {"MLP", {4.68, 24.32, 1.40, 0.28}},
    {"RNN", {4.20, 22.71, 1.15, 0.12}},      {"DWH", {4.02, 21.84, 1.11, 0.09}},
    {"FIN_u-DWH", {3.83, 21.68, 1.08, 0.09}}, {"FIN_f-DWH", {3.64, 21.26, 1.01, 0.06}}};
const std::map<std::string, std::map<double, std::pair<double, double>>> kThesisPayload = {
    {"Baseline", {{0.25, {7.37, 34.14}}, {0.5, {8.01, 34.69}}, {1.1, {10.83, 37.80}}}},
    {"MLP", {{0.25, {5.06, 25.94}}, {0.5, {5.60, 26.47}}, {1.1, {8.53, 29.16}}}},
    {"RNN", {{0.25, {4.51, 23.71}}, {0.5, {5.11, 24.66}}, {1.1, {7.78, 27.32}}}},
    {"DWH", {{0.25, {4.34, 23.16}}, {0.5, {4.75, 23.83}}, {1.1, {7.45, 26.01}}}},
    {"FIN_u-DWH", {{0.25, {4.12, 22.53}}, {0.5, {4.54, 23.21}}, {1.1, {7.23, 25.53}}}},
    {"FIN_f-DWH", {{0.25, {3.92, 21.77}}, {0.5, {4.21, 22.66}}, {1.1, {7.13, 25.60}}}}};
const std::vector<std::string> kMethods = {"Baseline", "MLP", "RNN", "DWH", "FIN_u-DWH", "FIN_f-DWH"};

struct Stat {
  std::vector<double> v;
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / static_cast<double>(v.size());
  }
  // Half-width of the 95 % confidence interval of the mean (normal approximation).
  double ci95() const {
    if (v.size() < 2) return 0;
    const double m = mean();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return 1.96 * std::sqrt(s / static_cast<double>(v.size() - 1)) / std::sqrt(static_cast<double>(v.size()));
  }
};
struct MethodResult {
  Stat pos, vel, eef, extra;
};

// One trained correction model behind a uniform call.
struct Corrector {
  std::string name;
  std::function<tracking::Command(const JointTrajectory&)> command;
  tracking::TrainReport report;
};

bool terminal() { return isatty(fileno(stdout)) != 0; }

}  // namespace

int main(int argc, char** argv) {
  const auto opt = examples::parse_options(
      argc, argv, "baxter_tracking_supervised",
      "Thesis tables 2.1-2.3: supervised reference correction (FIN-DWH and baselines) on a SIMULATED flexible-joint "
      "Baxter arm (sim/baxter.hpp), against the inverse-dynamics controller baseline.",
      {{"minutes", "minutes of recorded training trajectories (0: mode default: 45 full, 10 quick, 1 smoke)", "0"},
       {"test", "unseen test trajectories at 1.0 rad/s (0: mode default: 100 full, 20 quick, 3 smoke)", "0"},
       {"payload-test", "test trajectories per payload (0: mode default: 20 full, 5 quick, 1 smoke)", "0"},
       {"epochs", "epoch limit of the sequence models RNN, DWH, FIN-DWH (0: mode default: 40 full, 60 quick, 3 smoke); "
                  "static models stop by early stopping alone (patience 15)", "0"},
       {"lti-lr", "Adam learning rate of the LTI models DWH, FIN_u-DWH, FIN_f-DWH (the thesis: 1e-4, for up to 2 h)",
        "1e-3"},
       {"dataset", "load the training dataset from this file instead of recording it", ""},
       {"initial-state", "initial state of the DWH branches' LTI blocks: steady (steady state of the first input, "
                         "the default) or rest (from zero in standardized units)", "steady"},
       {"threads", "training threads: every batch is cut into 2 fixed shards whose gradients are summed in order, so "
                   "the result does not depend on this", "2"}});
  try {
    const double minutes = std::stod(opt.extra.at("minutes")) > 0 ? std::stod(opt.extra.at("minutes")) : opt.pick(45.0, 10.0, 1.0);
    const int n_test = std::stoi(opt.extra.at("test")) > 0 ? std::stoi(opt.extra.at("test")) : opt.pick(100, 20, 3);
    const int n_payload =
        std::stoi(opt.extra.at("payload-test")) > 0 ? std::stoi(opt.extra.at("payload-test")) : opt.pick(20, 5, 1);
    const int seq_epochs = std::stoi(opt.extra.at("epochs")) > 0 ? std::stoi(opt.extra.at("epochs")) : opt.pick(40, 60, 3);
    const double lti_lr = std::stod(opt.extra.at("lti-lr"));
    check(lti_lr > 0, "--lti-lr must be positive");
    const std::string initial_name = opt.extra.at("initial-state");
    check(initial_name == "steady" || initial_name == "rest", "--initial-state must be 'steady' or 'rest', got '",
          initial_name, "'");
    const int threads = std::stoi(opt.extra.at("threads"));
    check(threads >= 1, "--threads must be at least 1, got ", threads);

    const std::string models = MOTIONGEN_MODELS_DIR;
    const auto arm = kinematics::chain_model(
        kinematics::with_acceleration_limits(kinematics::load_urdf_file(models + "/baxter/baxter.urdf"),
                                             models + "/baxter/baxter.limits"),
        "base", "left_gripper");
    const auto params = sim::baxter_flexible_joint_params();
    std::printf("Simulated flexible-joint Baxter left arm (sim/baxter.hpp; the thesis used the real robot), %s "
                "controller, references at %.0f Hz, physics at %.0f Hz.\n",
                sim::to_string(params.controller), 1.0 / params.dt_s, 1.0 / params.step_s);

    // Self-collision of the sampled trajectories: the Baxter spheres (arm against arm links two or
    // more joints apart, and against the torso).
    collision::SphereRobot<double> spheres(arm);
    auto acm = collision::AllowedCollisionMatrix::adjacent_and_rigid(arm);
    acm.allow_overlapping_at(spheres, arm.neutral_configuration(), 0.0);
    collision::SelfCollisionPairs<double> self(spheres, acm, 0.0);
    collision::SelfCollisionResult<double> self_result;
    self.reserve(self_result);
    auto sphere_data = spheres.make_data();
    Matrix3X<double> centers(3, spheres.num_spheres());
    auto collision_free = [&](const Eigen::VectorXd& q) {
      sphere_centers(spheres, sphere_data, q, centers);  // found by ADL (sphere_robot.hpp)
      self.evaluate(centers, 0.0, self_result);
      return self_result.colliding_pairs == 0;
    };

    sim::FlexibleJointArm plant(arm, params);
    tracking::FunctionalTrajectoryGenerator generator(arm, {});
    Rng rng(opt.seed);
    nn::Stopwatch clock;

    // ---- dataset ------------------------------------------------------------------------------
    tracking::TrackingDataset ds;
    if (!opt.extra.at("dataset").empty()) {
      ds = tracking::load_dataset(opt.extra.at("dataset"));
      check(ds.dof == 7, "--dataset: '", opt.extra.at("dataset"), "' holds a ", ds.dof, "-joint arm, not Baxter's 7");
      std::printf("dataset: %zu records, %.1f min, loaded from %s\n", ds.records.size(), ds.duration_s() / 60,
                  opt.extra.at("dataset").c_str());
    } else {
      Rng data_rng = rng.split(1);
      ds = tracking::record_dataset(plant, generator, data_rng, minutes * 60.0, {0.6, 0.8, 1.0}, collision_free,
                                    [&](double done) {
                                      if (terminal())
                                        std::printf("\r  recording %.1f / %.1f min", done / 60, minutes), std::fflush(stdout);
                                    });
      if (terminal()) std::printf("\n");
      tracking::save_dataset(opt.out / "dataset.mgtrack", ds);
      const auto& r = generator.rejections();
      std::printf("dataset: %zu records, %.1f min recorded in %.1f s (saved as dataset.mgtrack); rejected candidates: "
                  "%ld too close, %ld IK failed, %ld joint limits, %ld self-collision\n",
                  ds.records.size(), ds.duration_s() / 60, clock.seconds(), r.too_close, r.ik_failed, r.joint_limits,
                  r.configuration);
    }
    Rng split_rng = rng.split(2);
    const auto split = nn::train_validation_split(static_cast<Index>(ds.records.size()), 0.15, split_rng);
    const auto fwd_tr = tracking::forward_data(ds, split.train), fwd_va = tracking::forward_data(ds, split.validation);
    const auto inv_tr = tracking::inverted_data(ds, split.train), inv_va = tracking::inverted_data(ds, split.validation);
    const auto sx = tracking::row_statistics(fwd_tr.x), sy = tracking::row_statistics(fwd_tr.y);

    // ---- training ------------------------------------------------------------------------------
    std::ofstream losses(opt.out / "losses.csv");
    losses << "model,epoch,train,validation\n";
    // The epoch limit gives the time left (an upper bound: early stopping can end sooner).
    auto progress_for = [&](const std::string& name, int max_epochs) {
      return [&, name, max_epochs](int epoch, double tr, double va, double s) {
        losses << name << ',' << epoch << ',' << tr << ',' << va << '\n';
        if (terminal())
          std::printf("\r  %-10s %s", name.c_str(), nn::progress_line(epoch, max_epochs, tr, va, s).c_str()),
              std::fflush(stdout);
      };
    };
    auto options = [&](double lr, Index batch, bool sequences, std::uint64_t stream) {
      tracking::TrainOptions o;
      o.learning_rate = lr;
      o.batch = batch;
      o.sequences = sequences;
      o.max_epochs = sequences ? seq_epochs : opt.pick(2000, 2000, 5);
      o.seed = rng.split(10 + stream).next_u64();
      o.threads = threads;
      return o;
    };
    auto report_line = [&](const std::string& name, const tracking::TrainReport& r) {
      if (terminal()) std::printf("\n");
      std::printf("  %-10s %4d epochs (best %d), validation %.4f, %.1f s%s\n", name.c_str(), r.epochs, r.best_epoch,
                  r.best_validation, r.seconds, r.stopped_early ? ", stopped early" : ", epoch limit");
    };
    Rng init_rng = rng.split(3);
    std::printf("training (Adam, learning rate / batch: MLP 2e-4 / 24, RNN 1.5e-4 / 48, FIN 1e-4 / 32, LTI models "
                "%.0e / 32; sequence models at most %d epochs, every model early-stopped with patience 15):\n",
                lti_lr, seq_epochs);

    nn::Network fin(tracking::standardized(nn::make_fin<double>()));
    fin.init(init_rng);
    tracking::set_statistics(fin, sx, sy);
    const auto fin_report = tracking::train(fin, fwd_tr, fwd_va, sy.scale, options(1e-4, 32, false, 0),
                                           progress_for("FIN", options(1e-4, 32, false, 0).max_epochs));
    report_line("FIN", fin_report);

    std::vector<Corrector> correctors;
    // Trains one correction model on the inverted data and registers its command function.
    auto add = [&]<class L>(const std::string& name, nn::Network<L>& net, bool sequence, double lr, Index batch,
                            std::uint64_t stream) {
      const auto o = options(lr, batch, sequence, stream);
      Corrector c{name, {}, tracking::train(net, inv_tr, inv_va, sy.scale, o, progress_for(name, o.max_epochs))};
      report_line(name, c.report);
      c.command = [&net, sequence](const JointTrajectory& R) {
        return tracking::corrected_command(net, sequence, R.q(), R.qd(), R.qdd());
      };
      correctors.push_back(std::move(c));
    };
    auto prepared = [&](auto core) {
      nn::Network net(tracking::standardized(std::move(core)));
      net.init(init_rng);
      tracking::set_statistics(net, sx, sy);
      return net;
    };
    auto mlp = prepared(nn::make_mlp<double>());
    add("MLP", mlp, false, 2e-4, 24, 1);
    auto rnn = prepared(nn::make_rnn<double>());
    add("RNN", rnn, true, 1.5e-4, 48, 2);
    // LTI blocks on absolute joint angles start by default from the steady state of their first
    // input (InitialState::kSteadyState); from rest they would ramp up from the standardized 0.
    const auto initial = initial_name == "rest" ? nn::InitialState::kRest : nn::InitialState::kSteadyState;
    auto dwh = prepared(nn::make_dwh<double>(42, 7, initial));
    add("DWH", dwh, true, lti_lr, 32, 3);
    auto fin_u = prepared(nn::make_fin_dwh<double>(42, 7, /*freeze_fin=*/false, initial));
    add("FIN_u-DWH", fin_u, true, lti_lr, 32, 4);
    auto fin_f = prepared(nn::make_fin_dwh<double>(42, 7, /*freeze_fin=*/true, initial));
    // The trained FIN goes into the first 5,294 parameters of the FIN-DWH core, frozen.
    fin_f.params().segment(fin_f.layer().offset<1>(), fin.layer().layer<1>().param_size()) =
        fin.params().segment(fin.layer().offset<1>(), fin.layer().layer<1>().param_size());
    add("FIN_f-DWH", fin_f, true, lti_lr, 32, 5);
    nn::save_params((opt.out / "fin_f_dwh.mgnn").string(), fin_f.layer(), fin_f.params());
    nn::save_params((opt.out / "fin.mgnn").string(), fin.layer(), fin.params());

    // ---- evaluation ----------------------------------------------------------------------------
    std::map<std::string, std::map<double, MethodResult>> results;
    std::map<std::string, Stat> inference_ms;
    PlantObservation obs(7);
    tracking::Execution ex;
    kinematics::Data<double> data(arm);
    const int tip = arm.frame_index("left_gripper");
    std::ofstream per_traj(opt.out / "trajectories.csv");
    per_traj << "payload_kg,trajectory,method,joint_pos_err,joint_vel_err,eef_err_cm,extra_time_s\n";
    std::ofstream example(opt.out / "example_trajectory.csv");
    example << "method,t,q_ref_s0,q_obs_s0,qd_ref_s0,qd_obs_s0,x_ref,y_ref,z_ref,x_obs,y_obs,z_obs\n";
    for (double payload : {0.0, 0.25, 0.5, 1.1}) {
      sim::FlexibleJointArm loaded(arm, params,
                                   payload > 0 ? sim::Payload{payload, "left_gripper", Eigen::Vector3d(0, 0, 0.05)} : sim::Payload{});
      Rng test_rng = rng.split(100);  // the same unseen trajectories for every payload (its first ones)
      Rng plant_rng = rng.split(200 + static_cast<std::uint64_t>(payload * 100));
      const int n = payload > 0 ? n_payload : n_test;
      const nn::Stopwatch eval_clock;
      for (int k = 0; k < n; ++k) {
        const auto tr = generator.sample(test_rng, 1.0, collision_free);
        const auto& R = tr.reference;
        for (const auto& method : kMethods) {
          tracking::Command c{R.q(), R.qd()};
          if (method != "Baseline") {
            const auto& corr = *std::find_if(correctors.begin(), correctors.end(), [&](const Corrector& x) { return x.name == method; });
            const auto t0 = std::chrono::steady_clock::now();
            c = corr.command(R);
            if (payload == 0)
              inference_ms[method].v.push_back(
                  std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
          }
          tracking::execute(loaded, plant_rng, R.q(), c.q, c.qd, {}, ex, obs);
          const auto e = tracking::joint_errors(R.q(), R.qd(), ex.q, ex.qd);
          const double eef = 100 * tracking::eef_error(arm, data, tip, R.q(), ex.q);
          auto& res = results[method][payload];
          res.pos.v.push_back(100 * e.joint_pos);
          res.vel.v.push_back(100 * e.joint_vel);
          res.eef.v.push_back(eef);
          res.extra.v.push_back(ex.extra_time_s);
          per_traj << payload << ',' << k << ',' << method << ',' << e.joint_pos << ',' << e.joint_vel << ',' << eef << ','
                   << ex.extra_time_s << '\n';
          if (payload == 0 && k == 0 && (method == "Baseline" || method == "FIN_f-DWH"))
            for (Index t = 0; t < R.q().cols(); ++t) {
              kinematics::forward_kinematics(arm, data, R.q().col(t));
              const Eigen::Vector3d pr = kinematics::frame_pose(arm, data, tip).p;
              kinematics::forward_kinematics(arm, data, ex.q.col(t));
              const Eigen::Vector3d po = kinematics::frame_pose(arm, data, tip).p;
              example << method << ',' << R.times()(t) << ',' << R.q()(0, t) << ',' << ex.q(0, t) << ',' << R.qd()(0, t)
                      << ',' << ex.qd(0, t) << ',' << pr.x() << ',' << pr.y() << ',' << pr.z() << ',' << po.x() << ','
                      << po.y() << ',' << po.z() << '\n';
            }
        }
        if (terminal()) {
          const double spent = eval_clock.seconds();
          std::printf("\r  evaluating payload %.2f kg: %d / %d, %.0f s, about %.0f s left", payload, k + 1, n, spent,
                      spent / (k + 1) * (n - k - 1));
          std::fflush(stdout);
        }
      }
      if (terminal()) std::printf("\n");
    }

    // ---- a square (thesis fig. 2.8c/d): a shape unlike the pick-and-place training data ---------
    // A 30 cm square in the horizontal plane, the tool pointing down, the corners as waypoints (the
    // arm stops at each; the edges are joint-space lines, so slightly curved in space), 1.0 rad/s,
    // no payload; every method executes it from the same plant noise stream.
    struct SquareResult {
      double pos = 0, eef = 0, eef_max = 0;
    };
    std::map<std::string, SquareResult> square;
    std::ofstream square_csv(opt.out / "square_trajectory.csv");
    square_csv << "method,t,x_ref,y_ref,z_ref,x_obs,y_obs,z_obs\n";
    try {
      const Eigen::Vector3d c(0.6, 0.45, 0.0);
      const double h = 0.15;
      const std::vector<Eigen::Vector3d> corners = {c + Eigen::Vector3d(-h, -h, 0), c + Eigen::Vector3d(h, -h, 0),
                                                    c + Eigen::Vector3d(h, h, 0), c + Eigen::Vector3d(-h, h, 0),
                                                    c + Eigen::Vector3d(-h, -h, 0)};
      const auto tr = generator.through(corners, 1.0, collision_free);
      const auto& R = tr.reference;
      for (const auto& method : kMethods) {
        tracking::Command cmd{R.q(), R.qd()};
        if (method != "Baseline")
          cmd = std::find_if(correctors.begin(), correctors.end(), [&](const Corrector& x) { return x.name == method; })
                    ->command(R);
        Rng square_rng = rng.split(300);
        tracking::execute(plant, square_rng, R.q(), cmd.q, cmd.qd, {}, ex, obs);
        auto& r = square[method];
        r.pos = 100 * tracking::joint_errors(R.q(), R.qd(), ex.q, ex.qd).joint_pos;
        r.eef = 100 * tracking::eef_error(arm, data, tip, R.q(), ex.q);
        for (Index t = 0; t < R.q().cols(); ++t) {
          kinematics::forward_kinematics(arm, data, R.q().col(t));
          const Eigen::Vector3d pr = kinematics::frame_pose(arm, data, tip).p;
          kinematics::forward_kinematics(arm, data, ex.q.col(t));
          const Eigen::Vector3d po = kinematics::frame_pose(arm, data, tip).p;
          r.eef_max = std::max(r.eef_max, 100 * (po - pr).norm());
          square_csv << method << ',' << R.times()(t) << ',' << pr.x() << ',' << pr.y() << ',' << pr.z() << ',' << po.x()
                     << ',' << po.y() << ',' << po.z() << '\n';
        }
      }
    } catch (const Error& e) {
      std::printf("\nsquare trajectory (fig. 2.8c/d) skipped: %s\n", e.what());
    }
    square_csv.close();

    // ---- tables --------------------------------------------------------------------------------
    const auto& base = results["Baseline"][0.0];
    auto improvement = [](double m, double b) { return 100.0 * (1.0 - m / b); };
    std::printf("\nTables 2.1 and 2.2, %d unseen trajectories at 1.0 rad/s (simulated arm; thesis: real Baxter). "
                "Mean ± 95 %% CI (improvement over the baseline); thesis in brackets.\n",
                n_test);
    std::printf("%-10s %-28s %-28s %-26s %-24s\n", "method", "joint pos [1e-2 rad]", "joint vel [1e-2 rad/s]", "EEF [cm]",
                "extra time [s]");
    for (const auto& m : kMethods) {
      const auto& r = results[m][0.0];
      const auto& t = kThesis.at(m);
      char a[64], b[64], c[64], d[64];
      std::snprintf(a, sizeof a, "%.2f±%.2f (%3.0f%%) [%.2f]", r.pos.mean(), r.pos.ci95(), improvement(r.pos.mean(), base.pos.mean()), t.pos);
      std::snprintf(b, sizeof b, "%.2f±%.2f (%3.0f%%) [%.2f]", r.vel.mean(), r.vel.ci95(), improvement(r.vel.mean(), base.vel.mean()), t.vel);
      std::snprintf(c, sizeof c, "%.2f±%.2f (%3.0f%%) [%.2f]", r.eef.mean(), r.eef.ci95(), improvement(r.eef.mean(), base.eef.mean()), t.eef);
      std::snprintf(d, sizeof d, "%.2f±%.2f (%3.0f%%) [%.2f]", r.extra.mean(), r.extra.ci95(), improvement(r.extra.mean(), base.extra.mean()), t.extra);
      std::printf("%-10s %-28s %-28s %-26s %-24s\n", m.c_str(), a, b, c, d);
    }
    std::printf("\nTable 2.3, %d trajectories per payload: joint position [1e-2 rad] and velocity [1e-2 rad/s]; thesis in "
                "brackets.\n",
                n_payload);
    for (double p : {0.25, 0.5, 1.1}) {
      const auto& bp = results["Baseline"][p];
      for (const auto& m : kMethods) {
        const auto& r = results[m][p];
        const auto& t = kThesisPayload.at(m).at(p);
        std::printf("%4.2f kg  %-10s %.2f±%.2f (%3.0f%%) [%.2f]   %.2f±%.2f (%3.0f%%) [%.2f]\n", p, m.c_str(), r.pos.mean(),
                    r.pos.ci95(), improvement(r.pos.mean(), bp.pos.mean()), t.first, r.vel.mean(), r.vel.ci95(),
                    improvement(r.vel.mean(), bp.vel.mean()), t.second);
      }
    }
    if (!square.empty()) {
      std::printf("\nA 30 cm square, the corners as waypoints, 1.0 rad/s (fig. 2.8c/d; not like the training data):\n");
      std::printf("%-10s %-22s %-18s %s\n", "method", "joint pos [1e-2 rad]", "EEF mean [cm]", "EEF max [cm]");
      for (const auto& m : kMethods)
        std::printf("%-10s %-22.2f %-18.2f %.2f\n", m.c_str(), square[m].pos, square[m].eef, square[m].eef_max);
    }
    std::printf("\nTraining time and inference per trajectory (thesis: FIN-DWH 0.085 s per 60-90-step trajectory):\n");
    std::printf("  FIN        %.1f s\n", fin_report.seconds);
    for (const auto& c : correctors) {
      const auto& inf = inference_ms[c.name];
      std::vector<double> sorted = inf.v;
      std::sort(sorted.begin(), sorted.end());
      std::printf("  %-10s %.1f s, inference median %.3f ms\n", c.name.c_str(), c.report.seconds,
                  sorted.empty() ? 0.0 : sorted[sorted.size() / 2]);
    }

    // ---- summary.json ---------------------------------------------------------------------------
    Json summary;
    summary["example"] = "baxter_tracking_supervised";
    summary["mode"] = examples::to_string(opt.mode);
    summary["seed"] = opt.seed;
    summary["plant"] = "simulated flexible-joint Baxter left arm (sim/baxter.hpp), not the real robot";
    summary["dataset"] = {{"records", ds.records.size()}, {"minutes", ds.duration_s() / 60}};
    summary["test_trajectories"] = n_test;
    summary["payload_trajectories"] = n_payload;
    summary["lti_initial_state"] = initial_name;
    Json methods = Json::object();
    for (const auto& m : kMethods) {
      Json per = Json::object();
      for (double p : {0.0, 0.25, 0.5, 1.1}) {
        const auto& r = results[m][p];
        char key[16];
        std::snprintf(key, sizeof key, "%g", p);
        per[key] = {{"joint_pos_err", r.pos.mean() / 100}, {"joint_pos_err_ci", r.pos.ci95() / 100},
                    {"joint_vel_err", r.vel.mean() / 100}, {"joint_vel_err_ci", r.vel.ci95() / 100},
                    {"eef_err_cm", r.eef.mean()},          {"eef_err_cm_ci", r.eef.ci95()},
                    {"extra_time_s", r.extra.mean()},      {"extra_time_s_ci", r.extra.ci95()}};
      }
      methods[m] = per;
    }
    summary["methods"] = methods;
    Json square_json = Json::object();
    for (const auto& [m, r] : square)
      square_json[m] = {{"joint_pos_err", r.pos / 100}, {"eef_err_cm", r.eef}, {"eef_err_max_cm", r.eef_max}};
    summary["square"] = square_json;
    Json training = Json::object();
    training["FIN"] = {{"seconds", fin_report.seconds}, {"epochs", fin_report.epochs}, {"best_validation", fin_report.best_validation}};
    for (const auto& c : correctors)
      training[c.name] = {{"seconds", c.report.seconds}, {"epochs", c.report.epochs}, {"best_validation", c.report.best_validation}};
    summary["training"] = training;
    std::ofstream(opt.out / "summary.json") << summary.dump(2) << '\n';
    losses.close();
    per_traj.close();
    example.close();
    const bool figures = examples::run_plot_script("tracking/plot_baxter_tracking_supervised.py", opt.out);
    std::printf("\nwrote %s (summary.json, trajectories.csv, losses.csv, example_trajectory.csv, square_trajectory.csv, dataset.mgtrack, "
                "fin.mgnn, fin_f_dwh.mgnn%s) in %.0f s\n",
                opt.out.string().c_str(), figures ? ", figures" : "", clock.seconds());
    return figures ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << "baxter_tracking_supervised: " << e.what() << '\n';
    return 1;
  }
}
