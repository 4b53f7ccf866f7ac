// Hopper-v4 on the MuJoCo bridge (sim/mujoco/hopper.hpp): the definition (sizes, bounds, timing,
// masses), the reset noise and its determinism, one step's reward against Gymnasium's formula
// recomputed from the state before and after, the observation, termination when unhealthy,
// refused actions, MuJoCo's memory caps never overflowing, and no allocation in a step.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "error_message.hpp"
#include "motiongen/sim/mujoco/hopper.hpp"

namespace motiongen::sim::mujoco {
namespace {

using ::testing::HasSubstr;

static_assert(rl::Environment<Hopper>);

// qpos and qvel of the environment's simulation (the observation drops qpos[0] and clips qvel).
Eigen::VectorXd qpos_of(const Hopper& env) { return env.simulation().qpos(); }
Eigen::VectorXd qvel_of(const Hopper& env) { return env.simulation().qvel(); }

// A capsule's volume: a cylinder of half-length h and the two half-spheres of radius r.
double capsule_volume(double r, double h) {
  const double pi = 3.14159265358979323846;
  return pi * r * r * 2.0 * h + 4.0 / 3.0 * pi * r * r * r;
}

TEST(Hopper, Definition) {
  Hopper env;
  EXPECT_EQ(env.observation_size(), 11);
  EXPECT_EQ(env.action_size(), 3);
  EXPECT_EQ(env.action_low(), Eigen::VectorXd::Constant(3, -1.0));
  EXPECT_EQ(env.action_high(), Eigen::VectorXd::Constant(3, 1.0));
  EXPECT_DOUBLE_EQ(env.simulation().timestep(), 0.002);
  EXPECT_EQ(env.simulation().frame_skip(), 4);
  EXPECT_DOUBLE_EQ(env.simulation().control_dt(), 0.008);
  const Model& model = env.simulation().model();
  const mjModel* m = model.get();
  EXPECT_EQ(model.load_warning(), "");
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  // Masses from the capsules at density 1000 (torso, thigh, leg, foot).
  EXPECT_NEAR(m->body_mass[model.body_id("torso")], 1000.0 * capsule_volume(0.05, 0.2), 1e-9);
  EXPECT_NEAR(m->body_mass[model.body_id("thigh")], 1000.0 * capsule_volume(0.05, 0.225), 1e-9);
  EXPECT_NEAR(m->body_mass[model.body_id("leg")], 1000.0 * capsule_volume(0.04, 0.25), 1e-9);
  EXPECT_NEAR(m->body_mass[model.body_id("foot")], 1000.0 * capsule_volume(0.06, 0.195), 1e-9);
  // The hinges' damping and armature 1 and ranges; the root joints have neither and no limit.
  for (const char* name : {"thigh_joint", "leg_joint", "foot_joint"}) {
    const int j = model.joint_id(name);
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[j]], 1.0) << name;
    EXPECT_EQ(m->dof_armature[m->jnt_dofadr[j]], 1.0) << name;
    EXPECT_EQ(m->jnt_limited[j], 1) << name;
  }
  EXPECT_NEAR(m->jnt_range[2 * model.joint_id("thigh_joint")], -150.0 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_NEAR(m->jnt_range[2 * model.joint_id("foot_joint") + 1], 45.0 * 3.14159265358979323846 / 180.0, 1e-15);
  for (const char* name : {"rootx", "rootz", "rooty"}) {
    const int j = model.joint_id(name);
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[j]], 0.0) << name;
    EXPECT_EQ(m->dof_armature[m->jnt_dofadr[j]], 0.0) << name;
    EXPECT_EQ(m->jnt_limited[j], 0) << name;
  }
  EXPECT_EQ(m->qpos0[1], 1.25);  // rootz ref: qpos[1] is the torso's height
  for (int a = 0; a < 3; ++a) EXPECT_EQ(m->actuator_gear[6 * a], 200.0);
  EXPECT_EQ(m->geom_friction[3 * model.geom_id("foot_geom")], 2.0);
  EXPECT_EQ(m->geom_condim[model.geom_id("floor")], 3);
  EXPECT_EQ(m->geom_condim[model.geom_id("leg_geom")], 1);
}

TEST(Hopper, ResetNoiseIsWithinItsScaleAndDeterministic) {
  Hopper env;
  Eigen::VectorXd obs(11), again(11), other(11);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    env.reset(rng, obs);
    const Eigen::VectorXd q = qpos_of(env), v = qvel_of(env);
    Eigen::VectorXd init = Eigen::VectorXd::Zero(6);
    init[1] = 1.25;
    EXPECT_LE((q - init).cwiseAbs().maxCoeff(), 5e-3);  // U(±5e-3) on every qpos entry
    EXPECT_LE(v.cwiseAbs().maxCoeff(), 5e-3);           // and every qvel entry
    EXPECT_GT((q - init).cwiseAbs().minCoeff(), 0.0);
    EXPECT_EQ(obs.head(5), q.tail(5));  // qpos[1:], then qvel
    EXPECT_EQ(obs.tail(6), v);
    Rng same(seed);
    env.reset(same, again);
    EXPECT_EQ(std::memcmp(obs.data(), again.data(), 11 * sizeof(double)), 0);
    Rng next(seed + 100);
    env.reset(next, other);
    EXPECT_NE(obs, other);
  }
}

TEST(Hopper, OneStepRewardIsGymnasiumsFormula) {
  Hopper env;
  Rng rng(9);
  Eigen::VectorXd obs(11);
  env.reset(rng, obs);
  rl::StepResult result(11);
  const Eigen::Vector3d action(0.3, -0.5, 0.8);
  for (int k = 0; k < 5; ++k) {
    const double x_before = qpos_of(env)[0];
    env.step(action, result);
    const Eigen::VectorXd q = qpos_of(env), v = qvel_of(env);
    const double x_velocity = (q[0] - x_before) / (4 * 0.002);
    const double expected = 1.0 * x_velocity + 1.0 - 1e-3 * (0.09 + 0.25 + 0.64);
    EXPECT_NEAR(result.reward, expected, 1e-12) << "step " << k;
    EXPECT_NEAR(env.x_velocity(), x_velocity, 1e-12);
    EXPECT_NE(x_velocity, 0.0);
    EXPECT_EQ(result.observation.head(5), q.tail(5));
    for (int i = 0; i < 6; ++i) EXPECT_EQ(result.observation[5 + i], std::clamp(v[i], -10.0, 10.0));
    EXPECT_FALSE(result.terminated);
    EXPECT_FALSE(result.truncated);
  }
}

TEST(Hopper, ZeroActionFallsAndTerminates) {
  Hopper env;
  Rng rng(1);
  Eigen::VectorXd obs(11);
  env.reset(rng, obs);
  rl::StepResult result(11);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(3);
  int steps = 0, overflows = 0;
  double total = 0.0, forward = 0.0;
  for (;;) {
    env.step(zero, result);
    total += result.reward;
    forward += env.x_velocity();
    overflows += env.last_status().contact_overflows;
    ++steps;
    if (result.done()) break;
    EXPECT_TRUE(env.healthy());
  }
  EXPECT_TRUE(result.terminated);
  EXPECT_FALSE(result.truncated);
  EXPECT_FALSE(env.diverged());
  EXPECT_FALSE(env.healthy());
  EXPECT_LT(steps, 1000);
  EXPECT_EQ(overflows, 0);
  // Unhealthy: the height at or below 0.7 m or the pitch outside (-0.2, 0.2) (the state bound of
  // 100 is not what ends a zero-action fall).
  const double z = result.observation[0], angle = result.observation[1];
  EXPECT_TRUE(z <= 0.7 || std::abs(angle) >= 0.2) << "z " << z << ", angle " << angle;
  EXPECT_TRUE(result.observation.allFinite());
  EXPECT_NEAR(total, forward + steps, 1e-9);  // zero action: no control cost, 1 per step alive
  EXPECT_THAT(test::error_message([&] { env.step(zero, result); }), HasSubstr("call reset() first"));
}

TEST(Hopper, SameSeedSameEpisodeBitForBit) {
  auto run = [](std::uint64_t seed, std::shared_ptr<const Model> model) {
    Hopper env(std::move(model));
    Rng rng(seed);
    Eigen::VectorXd obs(11), action(3);
    rl::StepResult result(11);
    std::vector<double> trace;
    for (int episode = 0; episode < 2; ++episode) {
      env.reset(rng, obs);
      trace.insert(trace.end(), obs.data(), obs.data() + 11);
      for (int k = 0;; ++k) {
        for (int i = 0; i < 3; ++i) action[i] = std::clamp(0.5 * std::sin(0.2 * k + i) - 0.3 * obs[2 + i], -1.0, 1.0);
        env.step(action, result);
        obs = result.observation;
        trace.insert(trace.end(), obs.data(), obs.data() + 11);
        trace.push_back(result.reward);
        if (result.done()) break;
      }
    }
    return trace;
  };
  const auto model = Hopper::make_model();
  const auto a = run(11, model), b = run(11, Hopper::make_model()), c = run(12, model);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_NE(a, c);
}

TEST(Hopper, RefusesBadActions) {
  Hopper env;
  rl::StepResult result(11);
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Zero(3), result); }), HasSubstr("reset"));
  Rng rng(2);
  Eigen::VectorXd obs(11);
  env.reset(rng, obs);
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::Vector3d(0.0, 1.5, 0.0), result); }),
              HasSubstr("action[1] = 1.5 is outside its bounds [-1, 1]"));
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::Vector3d(0.0, 0.0, -1.01), result); }),
              HasSubstr("action[2] = -1.01 is outside its bounds [-1, 1]"));
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::Vector3d(std::nan(""), 0.0, 0.0), result); }),
              HasSubstr("action[0] is not finite"));
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Zero(2), result); }), HasSubstr("2 entries"));
  rl::StepResult unsized;
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Zero(3), unsized); }),
              HasSubstr("StepResult::observation"));
  EXPECT_EQ(env.steps(), 0);                                  // nothing above stepped
  env.step(Eigen::Vector3d(1.0, -1.0, 1.0), result);  // the bounds themselves are valid
  EXPECT_TRUE(result.observation.allFinite());
  EXPECT_EQ(env.steps(), 1);
}

TEST(Hopper, MemoryCapsAreNeverReached) {
  // Random bang-bang and uniform actions over whole episodes, then a hopper left crumpled on the
  // floor under random torques (no episode end: the Simulation itself), where contacts peak.
  Hopper env;
  Rng rng(21);
  Eigen::VectorXd obs(11), action(3);
  rl::StepResult result(11);
  const mjModel* m = env.simulation().m();
  int max_con = 0, max_efc = 0, max_stack = 0, overflows = 0;
  for (int episode = 0; episode < 20; ++episode) {
    env.reset(rng, obs);
    do {
      for (int i = 0; i < 3; ++i)
        action[i] = episode % 2 == 0 ? rng.uniform(-1.0, 1.0) : (rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0);
      env.step(action, result);
      const mjData* d = env.simulation().d();
      max_con = std::max(max_con, d->maxuse_con);
      max_efc = std::max(max_efc, d->maxuse_efc);
      max_stack = std::max(max_stack, d->maxuse_stack);
      overflows += env.last_status().contact_overflows;
    } while (!result.done());
    EXPECT_FALSE(env.diverged());
  }
  Simulation sim(Hopper::make_model(), 0.008);
  for (int k = 0; k < 1500; ++k) {
    // ctrl written directly (in range by construction; set_ctrl's checks are tested elsewhere).
    for (int i = 0; i < 3; ++i) sim.d()->ctrl[i] = rng.uniform(-1.0, 1.0);
    const StepStatus& status = sim.step();
    ASSERT_FALSE(status.diverged);
    overflows += status.contact_overflows;
    max_con = std::max(max_con, sim.d()->maxuse_con);
    max_efc = std::max(max_efc, sim.d()->maxuse_efc);
    max_stack = std::max(max_stack, sim.d()->maxuse_stack);
  }
  EXPECT_LT(sim.qpos()[1], 0.7);  // it did fall
  EXPECT_EQ(overflows, 0);
  EXPECT_EQ(sim.d()->warning[mjWARN_CONTACTFULL].number + sim.d()->warning[mjWARN_CNSTRFULL].number, 0);
  EXPECT_GT(max_con, 0);
  EXPECT_LE(4 * max_con, m->nconmax);  // at least 4x headroom on each cap
  EXPECT_LE(4 * max_efc, m->njmax);
  EXPECT_LE(4 * max_stack, m->nstack);
}

TEST(Hopper, NoAllocationInStepOrReset) {
  Hopper env;
  Rng rng(4);
  Eigen::VectorXd obs(11), action(3);
  rl::StepResult result(11);
  env.reset(rng, obs);
  test::AllocationCounter guard;
  int episodes = 0;
  for (int k = 0; k < 400; ++k) {
    for (int i = 0; i < 3; ++i) action[i] = std::clamp(std::sin(0.1 * k + i) - 0.5 * obs[2 + i], -1.0, 1.0);
    env.step(action, result);
    obs = result.observation;
    if (result.done()) {
      env.reset(rng, obs);
      ++episodes;
    }
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_GT(episodes, 0);  // a reset was inside the guard too
}

}  // namespace
}  // namespace motiongen::sim::mujoco
