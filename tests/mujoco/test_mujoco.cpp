// The MuJoCo bridge: load errors and name lookups, stepping under a control period (a free fall
// against ½gt²), PD control, contacts and sensors, divergence and engine errors becoming a flag or
// an Error (never NaN, never an exit), no allocation in a step, and InvertedPendulum-v4.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "alloc_counter.hpp"
#include "error_message.hpp"
#include "motiongen/sim/mujoco/inverted_pendulum.hpp"

namespace motiongen::sim::mujoco {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::shared_ptr<const Model> shared(Model model) { return std::make_shared<const Model>(std::move(model)); }

// A file in the temporary directory, removed at scope exit.
struct TempFile {
  fs::path path;
  TempFile(const std::string& name, std::string_view contents)
      : path(fs::temp_directory_path() / ("motiongen_mujoco_" + std::to_string(::getpid()) + "_" + name)) {
    std::ofstream(path) << contents;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path, ec);
  }
};

std::string replaced(std::string_view text, std::string_view from, std::string_view to) {
  std::string s(text);
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// A ball in free fall (Euler, 1 ms), with a sensor on its position.
constexpr std::string_view kFreeFall = R"(<mujoco model="free_fall">
  <option timestep="0.001" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="ball" pos="0 0 10">
      <freejoint name="free"/>
      <geom type="sphere" size="0.1" mass="1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <sensor><framepos name="ball_pos" objtype="body" objname="ball"/></sensor>
</mujoco>)";

// A 2 kg box resting on a plane, and a hinge arm without gravity with a motor and a position servo.
constexpr std::string_view kContactAndPd = R"(<mujoco model="contact_and_pd">
  <compiler autolimits="true"/>
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="box" pos="0 0 0.11">
      <freejoint/>
      <geom name="box" type="box" size="0.1 0.1 0.1" mass="2"/>
    </body>
    <body name="arm" pos="1 1 1">
      <joint name="elbow" type="hinge" axis="0 0 1" damping="0.1"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="0.5" contype="0" conaffinity="0"/>
    </body>
    <body name="arm2" pos="-1 -1 1">
      <joint name="wrist" type="hinge" axis="0 0 1" damping="0.5"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="0.5" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="elbow_motor" joint="elbow" gear="2" ctrlrange="-5 5"/>
    <position name="wrist_servo" joint="wrist" kp="20" ctrlrange="-1 1"/>
  </actuator>
  <sensor><jointpos name="elbow_angle" joint="elbow"/><jointpos name="wrist_angle" joint="wrist"/></sensor>
</mujoco>)";

// ---- Loading and lookups --------------------------------------------------------------------

TEST(MujocoModel, MissingFileNamesIt) {
  const std::string msg = test::error_message([] { (void)Model::load_file("/no/such/dir/robot.xml"); });
  EXPECT_THAT(msg, HasSubstr("/no/such/dir/robot.xml"));
  EXPECT_THAT(msg, HasSubstr("does not exist"));
}

TEST(MujocoModel, MalformedFileGivesMujocosMessage) {
  const TempFile file("malformed.xml", "<mujoco><worldbody><body><geom size='0.1'/></body></worldbody");
  const std::string msg = test::error_message([&] { (void)Model::load_file(file.path.string()); });
  EXPECT_THAT(msg, HasSubstr(file.path.string()));
  EXPECT_THAT(msg, HasSubstr("XML parse error"));
}

TEST(MujocoModel, MalformedStringAndCompilerErrors) {
  std::string msg = test::error_message([] { (void)Model::load_xml("<mujoco><worldbody>", "broken.xml"); });
  EXPECT_THAT(msg, HasSubstr("generated MJCF 'broken.xml'"));
  EXPECT_THAT(msg, HasSubstr("XML parse error"));
  // MuJoCo 2.2.2 refuses a range without `limited` unless autolimits is on (rl-notes.md sec. 5.2).
  const std::string no_autolimits =
      replaced(kInvertedPendulumMjcf, R"(<compiler angle="radian" autolimits="true")", R"(<compiler angle="radian")");
  msg = test::error_message([&] { (void)Model::load_xml(no_autolimits, "no_autolimits.xml"); });
  EXPECT_THAT(msg, HasSubstr("no_autolimits.xml"));
  EXPECT_THAT(msg, HasSubstr("autolimits"));
  msg = test::error_message([] { (void)Model::load_xml("", "empty.xml"); });
  EXPECT_THAT(msg, HasSubstr("empty"));
}

TEST(MujocoModel, VirtualFileNamesAreChecked) {
  std::string msg = test::error_message([] { (void)Model::load_xml(kFreeFall, "dir/free_fall.xml"); });
  EXPECT_THAT(msg, HasSubstr("contains a directory"));
  const Asset twice[] = {{"free_fall.xml", "x"}};
  msg = test::error_message([&] { (void)Model::load_xml(kFreeFall, "free_fall.xml", twice); });
  EXPECT_THAT(msg, HasSubstr("two files named 'free_fall.xml'"));
}

TEST(MujocoModel, LoadsFromFileAndStringAlike) {
  const TempFile file("pendulum.xml", kInvertedPendulumMjcf);
  const Model a = Model::load_file(file.path.string());
  const Model b = Model::load_xml(kInvertedPendulumMjcf, "pendulum.xml");
  EXPECT_EQ(a.nq(), 2);
  EXPECT_EQ(b.nv(), 2);
  EXPECT_EQ(a.nu(), 1);
  EXPECT_DOUBLE_EQ(a.timestep(), 0.02);
  EXPECT_THAT(a.source(), HasSubstr(file.path.string()));
  EXPECT_EQ(a.load_warning(), "");
  for (int i = 0; i < a.nbody(); ++i) EXPECT_EQ(a.get()->body_mass[i], b.get()->body_mass[i]);
}

TEST(MujocoModel, NameLookups) {
  const Model model = Model::load_xml(kInvertedPendulumMjcf, "pendulum.xml");
  EXPECT_EQ(model.joint_id("slider"), 0);
  EXPECT_EQ(model.joint_id("hinge"), 1);
  EXPECT_EQ(model.actuator_id("slide"), 0);
  EXPECT_EQ(model.body_id("pole"), 2);
  EXPECT_EQ(model.geom_id("cpole"), 2);
  const std::string msg = test::error_message([&] { (void)model.joint_id("elbow"); });
  EXPECT_THAT(msg, HasSubstr("no joint named 'elbow'"));
  EXPECT_THAT(msg, HasSubstr("slider, hinge"));
  EXPECT_THAT(test::error_message([&] { (void)model.sensor_id("force"); }), HasSubstr("no sensor named 'force'"));
}

TEST(MujocoModel, MoveOnlyOwnership) {
  Model a = Model::load_xml(kFreeFall, "free_fall.xml");
  const mjModel* raw = a.get();
  Model b = std::move(a);
  EXPECT_EQ(b.get(), raw);
  EXPECT_EQ(a.get(), nullptr);  // NOLINT(bugprone-use-after-move): the moved-from state is specified
  EXPECT_THAT(test::error_message([&] { (void)a.nq(); }), HasSubstr("moved-from"));
  const Model c = b.copy();
  EXPECT_NE(c.get(), b.get());
  EXPECT_EQ(c.nq(), 7);
  Data d1(b);
  Data d2 = std::move(d1);
  EXPECT_EQ(d1.get(), nullptr);  // NOLINT(bugprone-use-after-move)
  EXPECT_NE(d2.get(), nullptr);
}

// ---- Stepping ----------------------------------------------------------------------------

TEST(MujocoSimulation, FreeFallMatchesHalfGTSquared) {
  Simulation sim(shared(Model::load_xml(kFreeFall, "free_fall.xml")), 0.01);
  EXPECT_EQ(sim.frame_skip(), 10);
  for (int k = 0; k < 100; ++k) {
    const StepStatus& s = sim.step();
    ASSERT_FALSE(s.diverged);
    EXPECT_EQ(s.physics_steps, 10);
  }
  const double t = sim.time(), g = 9.81, h = 0.001;
  EXPECT_NEAR(t, 1.0, 1e-12);
  const double z = sim.qpos()[2];
  // Semi-implicit Euler: v_n = -g h n, z_n = z_0 - g h² n (n + 1) / 2, i.e. ½gt² + ½g h t.
  const int n = 1000;
  EXPECT_NEAR(z, 10.0 - g * h * h * n * (n + 1) / 2.0, 1e-9);
  EXPECT_NEAR(z, 10.0 - 0.5 * g * t * t, 0.5 * g * h * t + 1e-9);
  EXPECT_NEAR(sim.qvel()[2], -g * t, 1e-9);
  // mj_step evaluates sensors before it integrates: after a step they describe the state one
  // physics step earlier, until forward() recomputes them.
  Eigen::Vector3d p;
  sim.read_sensor(sim.model().sensor_id("ball_pos"), p);
  EXPECT_NEAR(p[2], 10.0 - g * h * h * (n - 1) * n / 2.0, 1e-9);
  sim.forward();
  sim.read_sensor(sim.model().sensor_id("ball_pos"), p);
  EXPECT_NEAR(p[2], z, 1e-12);
  Eigen::VectorXd all(3);
  sim.read_sensors(all);
  EXPECT_EQ(all, p);
  Eigen::VectorXd wrong(2);
  EXPECT_THAT(test::error_message([&] { sim.read_sensor(0, wrong); }), HasSubstr("ball_pos"));
}

TEST(MujocoSimulation, ControlPeriodMustBeAWholeMultiple) {
  auto model = shared(Model::load_xml(kFreeFall, "free_fall.xml"));
  const std::string msg = test::error_message([&] { Simulation sim(model, 0.0015); });
  EXPECT_THAT(msg, HasSubstr("not a whole multiple"));
  EXPECT_THAT(test::error_message([&] { Simulation sim(model, -0.01); }), HasSubstr("control_dt"));
  EXPECT_EQ(Simulation(model).frame_skip(), 1);
  EXPECT_EQ(Simulation(model, 0.003).frame_skip(), 3);
}

TEST(MujocoSimulation, ContactsAndNormalForces) {
  Simulation sim(shared(Model::load_xml(kContactAndPd, "contact_and_pd.xml")), 0.01);
  for (int k = 0; k < 100; ++k) ASSERT_FALSE(sim.step().diverged);
  ASSERT_GE(sim.contact_count(), 1);
  ContactBuffer contacts(16);
  const int n = sim.read_contacts(contacts);
  EXPECT_EQ(n, sim.contact_count());
  EXPECT_EQ(contacts.total, n);
  const int floor = sim.model().geom_id("floor"), box = sim.model().geom_id("box");
  double total_force = 0.0;
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(contacts.geom1[i], floor);
    EXPECT_EQ(contacts.geom2[i], box);
    EXPECT_LT(std::abs(contacts.distance[i]), 1e-2);
    EXPECT_NEAR(contacts.normal(2, i), 1.0, 1e-9);  // the floor's normal points up
    total_force += contacts.normal_force[i];
  }
  EXPECT_NEAR(total_force, 2.0 * 9.81, 0.01 * 2.0 * 9.81);  // the box's weight, within 1 %
  ContactBuffer small(1);
  EXPECT_EQ(sim.read_contacts(small), 1);
  EXPECT_EQ(small.total, n);  // a buffer too small is visible, not silent
}

TEST(MujocoSimulation, PdMotorAndPositionServoReachTheirTargets) {
  Simulation sim(shared(Model::load_xml(kContactAndPd, "contact_and_pd.xml")), 0.01);
  const Model& model = sim.model();
  EXPECT_EQ(sim.add_pd(model.actuator_id("elbow_motor"), 4.0, 0.8), 0);
  EXPECT_EQ(sim.add_servo(model.actuator_id("wrist_servo")), 1);
  EXPECT_THAT(test::error_message([&] { sim.add_servo(model.actuator_id("elbow_motor")); }),
              HasSubstr("not a position servo"));
  EXPECT_THAT(test::error_message([&] { sim.add_pd(model.actuator_id("wrist_servo"), 1.0, 0.1); }),
              HasSubstr("not a motor"));
  EXPECT_THAT(test::error_message([&] { sim.add_servo(model.actuator_id("wrist_servo")); }),
              HasSubstr("already has a PD entry"));
  sim.set_pd_targets(Eigen::Vector2d(0.5, -0.3), Eigen::Vector2d::Zero());
  for (int k = 0; k < 300; ++k) ASSERT_FALSE(sim.step().diverged);
  Eigen::Vector2d q;
  sim.read_sensor(model.sensor_id("elbow_angle"), q.head<1>());
  sim.read_sensor(model.sensor_id("wrist_angle"), q.tail<1>());
  EXPECT_NEAR(q[0], 0.5, 1e-3);
  EXPECT_NEAR(q[1], -0.3, 1e-3);
  // A target far away saturates the motor's ctrlrange: counted, never silent.
  sim.set_pd_targets(Eigen::Vector2d(50.0, 0.0), Eigen::Vector2d::Zero());
  sim.step();
  EXPECT_GT(sim.pd_saturations(), 0);
  EXPECT_THAT(test::error_message([&] { sim.set_pd_targets(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()); }),
              HasSubstr("q_target"));
}

TEST(MujocoSimulation, SetCtrlRefusesOutOfRangeAndNaN) {
  Simulation sim(shared(Model::load_xml(kContactAndPd, "contact_and_pd.xml")));
  EXPECT_THAT(test::error_message([&] { sim.set_ctrl(Eigen::Vector2d(6.0, 0.0)); }),
              HasSubstr("'elbow_motor') is outside its ctrlrange [-5, 5]"));
  EXPECT_THAT(test::error_message([&] { sim.set_ctrl(Eigen::Vector2d(0.0, std::nan(""))); }),
              HasSubstr("ctrl[1] is not finite"));
  sim.set_ctrl(Eigen::Vector2d(1.0, 0.5));
  EXPECT_EQ(sim.d()->ctrl[0], 1.0);
}

TEST(MujocoSimulation, NoAllocationInAStep) {
  Simulation sim(shared(Model::load_xml(kContactAndPd, "contact_and_pd.xml")), 0.01);
  sim.add_pd(sim.model().actuator_id("elbow_motor"), 4.0, 0.8);
  sim.add_servo(sim.model().actuator_id("wrist_servo"));
  ContactBuffer contacts(8);
  Eigen::VectorXd sensors(2);
  const Eigen::Vector2d target(0.2, 0.1), zero = Eigen::Vector2d::Zero();
  const Eigen::Vector2d ctrl(0.0, 0.0);
  sim.step();
  test::AllocationCounter guard;
  for (int k = 0; k < 20; ++k) {
    sim.set_pd_targets(target, zero);
    sim.set_ctrl(ctrl);
    sim.step();
    sim.read_contacts(contacts);
    sim.read_sensors(sensors);
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_GT(contacts.count, 0);
  // The counter sees MuJoCo's own allocations (libmujoco's malloc calls reach the C allocator it
  // counts at), so the zero above covers the engine too.
  test::AllocationCounter seen(test::AllocationCounter::kCountOnly);
  const Data extra(sim.model());
  EXPECT_GT(seen.count(), 0u);
}

// ---- Divergence and engine errors ---------------------------------------------------------

// A 1 µg body under a 1e12 gear motor: qacc overflows MuJoCo's 1e10 bound in the first step.
constexpr std::string_view kBlowUp = R"(<mujoco model="blow_up">
  <option timestep="0.01"/>
  <worldbody>
    <body name="speck"><joint name="s" type="slide" axis="1 0 0"/><geom size="0.01" mass="1e-9"/></body>
  </worldbody>
  <actuator><motor name="push" joint="s" gear="1e12"/></actuator>
</mujoco>)";

TEST(MujocoDivergence, BlowUpIsAFlagNotANaNState) {
  std::error_code ec;
  fs::remove("MUJOCO_LOG.TXT", ec);
  Simulation sim(shared(Model::load_xml(kBlowUp, "blow_up.xml")), 0.05);
  sim.set_ctrl(Eigen::VectorXd::Ones(1));
  const StepStatus status = sim.step();
  EXPECT_TRUE(status.diverged);
  EXPECT_EQ(status.warning, mjWARN_BADQACC);
  EXPECT_LT(status.physics_steps, sim.frame_skip());  // the period ended at the divergence
  EXPECT_THAT(status.reason(), HasSubstr("qacc"));
  EXPECT_TRUE(sim.needs_reset());
  EXPECT_TRUE(sim.qpos().allFinite());  // MuJoCo reset the state itself: only the flag tells
  EXPECT_THAT(test::error_message([&] { sim.step(); }), HasSubstr("call reset() first"));
  EXPECT_THAT(last_warning(), HasSubstr("QACC"));
  EXPECT_FALSE(fs::exists("MUJOCO_LOG.TXT"));  // warnings are recorded, not written to the cwd
  sim.reset();
  sim.set_ctrl(Eigen::VectorXd::Zero(1));
  EXPECT_FALSE(sim.step().diverged);
}

TEST(MujocoDivergence, InvertedPendulumWithHugeGearTerminatesWithFiniteObservation) {
  const std::string xml = replaced(kInvertedPendulumMjcf, R"(gear="100")", R"(gear="1e12")");
  InvertedPendulum env(shared(Model::load_xml(xml, "pendulum_1e12.xml")));
  Rng rng(3);
  Eigen::Vector4d obs;
  env.reset(rng, obs);
  rl::StepResult result(4);
  env.step(Eigen::VectorXd::Constant(1, 3.0), result);
  EXPECT_TRUE(result.terminated);
  EXPECT_FALSE(result.truncated);
  EXPECT_TRUE(env.diverged());
  EXPECT_EQ(env.last_status().warning, mjWARN_BADQACC);
  EXPECT_TRUE(result.observation.allFinite());
  EXPECT_EQ(Eigen::VectorXd(result.observation), Eigen::VectorXd(obs));  // the last finite state
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Zero(1), result); }), HasSubstr("diverged"));
  env.reset(rng, obs);  // a reset starts a clean episode
  EXPECT_FALSE(env.diverged());
}

// An engine error inside mj_step (its stack overflows once the boxes touch the floor) becomes a
// motiongen::Error; the process goes on (MuJoCo's default handler would exit).
TEST(MujocoDivergence, EngineErrorInAStepIsAnError) {
  std::string xml = R"(<mujoco><size nstack="400"/><worldbody><geom type="plane" size="5 5 0.1"/>)";
  for (int b = 0; b < 4; ++b)
    xml += "<body pos='" + std::to_string(0.3 * b) + " 0 0.5'><freejoint/><geom type='box' size='0.1 0.1 0.1'/></body>";
  xml += "</worldbody></mujoco>";
  Simulation sim(shared(Model::load_xml(xml, "small_stack.xml")), 0.01);
  std::string msg;
  for (int k = 0; k < 100 && msg.empty(); ++k) {
    try {
      sim.step();
    } catch (const Error& e) {
      msg = e.what();
    }
  }
  EXPECT_THAT(msg, HasSubstr("Stack overflow"));
  EXPECT_THAT(msg, HasSubstr("small_stack.xml"));
  EXPECT_TRUE(sim.needs_reset());
  EXPECT_THAT(test::error_message([&] { sim.step(); }), HasSubstr("reset"));
  sim.reset();
  EXPECT_FALSE(sim.step().diverged);  // the boxes are back in the air: stepping works again
}

// ---- InvertedPendulum-v4 ------------------------------------------------------------------

// A hand-tuned state feedback that keeps the pole up (gains found by trying, not published).
double stabilizer(const Eigen::Vector4d& o) {
  return std::clamp(1.0 * o[0] + 10.0 * o[1] + 1.0 * o[2] + 1.0 * o[3], -3.0, 3.0);
}

TEST(InvertedPendulum, Definition) {
  InvertedPendulum env;
  EXPECT_EQ(env.observation_size(), 4);
  EXPECT_EQ(env.action_size(), 1);
  EXPECT_EQ(env.action_low()[0], -3.0);
  EXPECT_EQ(env.action_high()[0], 3.0);
  EXPECT_DOUBLE_EQ(env.simulation().timestep(), 0.02);
  EXPECT_EQ(env.simulation().frame_skip(), 2);
  EXPECT_DOUBLE_EQ(env.simulation().control_dt(), 0.04);
  // Masses from the capsules at density 1000: cart π r²(2h) + 4/3 π r³ with r = h = 0.1.
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(env.simulation().m()->body_mass[1], 1000.0 * (pi * 0.01 * 0.2 + 4.0 / 3.0 * pi * 1e-3), 1e-9);
  Rng rng(7);
  Eigen::Vector4d obs;
  env.reset(rng, obs);
  EXPECT_LE(obs.cwiseAbs().maxCoeff(), 0.01);  // U(±0.01) reset noise
  EXPECT_GT(obs.cwiseAbs().minCoeff(), 0.0);
}

TEST(InvertedPendulum, ZeroActionFallsAndTerminates) {
  InvertedPendulum env;
  Rng rng(1);
  Eigen::Vector4d obs;
  env.reset(rng, obs);
  rl::StepResult result(4);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  double total = 0.0;
  int steps = 0;
  do {
    env.step(zero, result);
    total += result.reward;
    ++steps;
  } while (!result.done());
  EXPECT_TRUE(result.terminated);
  EXPECT_FALSE(result.truncated);
  EXPECT_FALSE(env.diverged());
  EXPECT_GT(std::abs(result.observation[1]), 0.2);
  EXPECT_TRUE(result.observation.allFinite());
  EXPECT_LT(steps, 100);
  EXPECT_EQ(total, steps);  // 1 per step
  EXPECT_THAT(test::error_message([&] { env.step(zero, result); }), HasSubstr("call reset() first"));
}

TEST(InvertedPendulum, StabilizedPoleIsTruncatedAt1000Steps) {
  InvertedPendulum env;
  Rng rng(5);
  Eigen::Vector4d obs;
  env.reset(rng, obs);
  rl::StepResult result(4);
  Eigen::VectorXd action(1);
  int steps = 0;
  do {
    action[0] = stabilizer(obs);
    env.step(action, result);
    obs = result.observation;
    ++steps;
  } while (!result.done());
  EXPECT_EQ(steps, 1000);
  EXPECT_TRUE(result.truncated);
  EXPECT_FALSE(result.terminated);
  EXPECT_LT(std::abs(obs[1]), 0.2);
}

TEST(InvertedPendulum, SameSeedSameEpisodeBitForBit) {
  // A few episodes with an action that depends on the state (so the trace depends on every step).
  auto run = [](std::uint64_t seed, std::shared_ptr<const Model> model) {
    InvertedPendulum env(std::move(model));
    Rng rng(seed);
    Eigen::Vector4d obs;
    rl::StepResult result(4);
    Eigen::VectorXd action(1);
    std::vector<double> trace;
    for (int episode = 0; episode < 3; ++episode) {
      env.reset(rng, obs);
      trace.insert(trace.end(), obs.data(), obs.data() + 4);
      for (int k = 0;; ++k) {
        action[0] = std::clamp(0.5 * std::sin(0.3 * k) + 0.5 * stabilizer(obs), -3.0, 3.0);
        env.step(action, result);
        obs = result.observation;
        trace.insert(trace.end(), obs.data(), obs.data() + 4);
        if (result.done()) break;
      }
    }
    return trace;
  };
  const auto model = InvertedPendulum::make_model();
  const auto a = run(11, model), b = run(11, InvertedPendulum::make_model()), c = run(12, model);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(a, c);
}

TEST(InvertedPendulum, RefusesBadActions) {
  InvertedPendulum env;
  rl::StepResult result(4);
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Zero(1), result); }), HasSubstr("reset"));
  Rng rng(2);
  Eigen::Vector4d obs;
  env.reset(rng, obs);
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Constant(1, 3.5), result); }),
              HasSubstr("action[0] = 3.5 is outside its bounds [-3, 3]"));
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Constant(1, std::nan("")), result); }),
              HasSubstr("action[0] is not finite"));
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Zero(2), result); }), HasSubstr("2 entries"));
  rl::StepResult unsized;
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Zero(1), unsized); }),
              HasSubstr("StepResult::observation"));
  env.step(Eigen::VectorXd::Constant(1, 3.0), result);  // the bounds themselves are valid
  EXPECT_TRUE(result.observation.allFinite());
}

TEST(InvertedPendulum, NoAllocationInStepOrReset) {
  InvertedPendulum env;
  Rng rng(4);
  Eigen::Vector4d obs;
  rl::StepResult result(4);
  Eigen::VectorXd action(1);
  env.reset(rng, obs);
  test::AllocationCounter guard;
  for (int k = 0; k < 300; ++k) {
    action[0] = stabilizer(obs) * 0.5;
    env.step(action, result);
    obs = result.observation;
    if (result.done()) env.reset(rng, obs);
  }
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace motiongen::sim::mujoco
