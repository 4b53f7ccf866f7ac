// Hopper: Gymnasium's Hopper-v4 on MuJoCo 2.2.2, as a motiongen::rl::Environment (issue 15: a
// MuJoCo locomotion task nobody here designed, with contacts, to validate the bridge and PPO
// against published returns). A one-legged planar robot (torso, thigh, leg, foot; three hinges
// driven by motors) earns its forward velocity plus 1 per step, less a small control cost, while
// it stays upright and high enough, for at most 1000 steps.
//
// Every number below is Gymnasium's (Farama-Foundation/Gymnasium), read from:
//   [xml]  gymnasium/envs/mujoco/assets/hopper.xml (commit 5d7a2395): a model saved by MuJoCo
//          (local body frames, every default written out); it agrees in every physical number
//          with the hand-written original it was made from, [gym] below
//   [gym]  openai/gym gym/envs/mujoco/assets/hopper.xml (commit 1b09a7eb): the same model in
//          global coordinates and degrees, and the only one to state the timestep
//   [v4]   gymnasium/envs/mujoco/hopper_v4.py (commit 13abcc90)
//   [base] gymnasium/envs/mujoco/mujoco_env.py (commit 003319d7): the action space is the
//          actuators' ctrlrange; reset is mj_resetData then reset_model; dt = timestep ·
//          frame_skip; a step sets ctrl and calls mj_step frame_skip times; state_vector() =
//          concat(qpos, qvel)
//   [reg]  gymnasium/envs/__init__.py (commit 00d0f217): register(id="Hopper-v4",
//          max_episode_steps=1000, reward_threshold=3800.0); gymnasium/wrappers/time_limit.py
//          (commit 0cad4fa6): truncated = True once elapsed steps >= max_episode_steps
// The MJCF text is written here from those facts, not copied: radians with autolimits (MuJoCo
// 2.2.2 needs `autolimits` or explicit `limited`; -150 and 45 degrees converted exactly, where
// [xml] rounds them to -2.61799 and 0.785398), capsules given by fromto in each body's frame,
// every body frame at its joint (the same capsules, hence the same masses and inertias, as [xml]
// and [gym]); rendering-only elements (light, camera, textures, materials) left out.
//
// Where this differs from Gymnasium, on purpose: an action outside [-1, 1] or non-finite is an
// Error (rl/environment.hpp) where Gymnasium lets MuJoCo clamp it (the control cost would then
// use the unclamped action); a diverged simulation ends the episode as terminated with
// diverged() set, the last finite observation and no forward reward (MuJoCo itself would
// silently reset the state, environment.hpp); <size> caps MuJoCo's memory (see the MJCF); the
// mj_rnePostConstraint that [base] calls after each step is left out (it fills cacc/cfrc_*,
// which Hopper-v4 never reads). Noise comes from motiongen::Rng, so the same seed gives
// bit-identical episodes here but not Gymnasium's numbers.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string_view>

#include "motiongen/core/error.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/rl/environment.hpp"
#include "motiongen/sim/mujoco/environment.hpp"
#include "motiongen/sim/mujoco/model.hpp"

namespace motiongen::sim::mujoco {

/// The Hopper-v4 model (facts from [xml] and [gym]; comments name them).
inline constexpr std::string_view kHopperMjcf = R"mjcf(<mujoco model="hopper_v4">
  <!-- [gym]: inertia from the geoms (default density 1000 kg/m^3); radians and autolimits are
       this file's choice (MuJoCo 2.2.2 rejects a range without limited or autolimits). -->
  <compiler angle="radian" autolimits="true" inertiafromgeom="true"/>
  <!-- [gym]: 0.002 s step, RK4 ([xml]: RK4, timestep left at MuJoCo's default, 0.002 s; [v4]'s
       render_fps 125 = 1 / (4 x 0.002 s), which [base] asserts). Gravity: MuJoCo's default. -->
  <option timestep="0.002" integrator="RK4"/>
  <!-- Not Gymnasium's: memory sizes only. MuJoCo 2.2.2's defaults (njmax 500, nconmax 100) give a
       10 MB stack that mj_resetData clears at every reset. Here at most 8 floor contacts (two per
       capsule) of condim 3 (4 pyramid rows each), a few capsule-capsule contacts of condim 1 and
       3 joint limits can be active: tens of rows and contacts. Measured peaks (random, zero and
       bang-bang actions, the hopper crumpled on the floor): 5 contacts, 22 rows, 388 stack
       entries; tests/mujoco requires 4x headroom on each. The physics is unchanged; an overflow
       would be reported (environment.hpp) and is tested not to happen. -->
  <size njmax="150" nconmax="50" nstack="30000"/>
  <default>
    <!-- [xml], [gym]: hinge joints have damping 1 and armature 1 (the root joints override both
         to 0 below). -->
    <joint armature="1" damping="1"/>
    <!-- [xml], [gym]: every geom (the floor included) collides (contype = conaffinity = 1),
         condim 1, margin 1 mm, solimp (0.8, 0.8, 0.01) ([xml] writes MuJoCo's defaults 0.5 2 for
         the last two), solref (0.02, 1). -->
    <geom contype="1" conaffinity="1" condim="1" margin="0.001" solimp="0.8 0.8 0.01 0.5 2" solref="0.02 1"/>
  </default>
  <worldbody>
    <!-- [xml], [gym]: the ground, a plane of size 20 x 20 (0.125 spacing) at z = 0, condim 3,
         MuJoCo's default friction (1, 0.005, 0.0001). -->
    <geom name="floor" type="plane" pos="0 0 0" size="20 20 0.125" condim="3" rgba="0.8 0.9 0.8 1"/>
    <!-- [xml], [gym]: the torso's frame at (0, 0, 1.25). -->
    <body name="torso" pos="0 0 1.25">
      <!-- [xml], [gym]: planar root: slides along x and z (rootz with ref 1.25, so qpos[1] is the
           torso's height), hinge about y at the torso's centre; unlimited, no damping, no
           armature. -->
      <joint name="rootx" type="slide" axis="1 0 0" pos="0 0 0" armature="0" damping="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" pos="0 0 0" ref="1.25" armature="0" damping="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" pos="0 0 0" armature="0" damping="0"/>
      <!-- [gym]: capsule of radius 0.05 from z = 1.45 to 1.05 ([xml]: half-length 0.2 at the
           torso's frame), friction 0.9 (0.005, 0.0001: MuJoCo's defaults, as [xml] writes). -->
      <geom name="torso_geom" type="capsule" fromto="0 0 0.2  0 0 -0.2" size="0.05" friction="0.9 0.005 0.0001"/>
      <!-- [gym]: the thigh hinges at z = 1.05 about -y, range [-150, 0] degrees. -->
      <body name="thigh" pos="0 0 -0.2">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" pos="0 0 0" range="-2.6179938779914944 0"/>
        <!-- [gym]: capsule of radius 0.05 from z = 1.05 to 0.6, friction 0.9. -->
        <geom name="thigh_geom" type="capsule" fromto="0 0 0  0 0 -0.45" size="0.05" friction="0.9 0.005 0.0001"/>
        <!-- [gym]: the leg hinges at z = 0.6 about -y, range [-150, 0] degrees. -->
        <body name="leg" pos="0 0 -0.45">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" pos="0 0 0" range="-2.6179938779914944 0"/>
          <!-- [gym]: capsule of radius 0.04 from z = 0.6 to 0.1, friction 0.9. -->
          <geom name="leg_geom" type="capsule" fromto="0 0 0  0 0 -0.5" size="0.04" friction="0.9 0.005 0.0001"/>
          <!-- [gym]: the foot hinges at (0, 0, 0.1) about -y, range [-45, 45] degrees. -->
          <body name="foot" pos="0 0 -0.5">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" pos="0 0 0" range="-0.7853981633974483 0.7853981633974483"/>
            <!-- [gym]: capsule of radius 0.06 along x from x = -0.13 to 0.26 at z = 0.1, friction 2. -->
            <geom name="foot_geom" type="capsule" fromto="-0.13 0 0  0.26 0 0" size="0.06" friction="2 0.005 0.0001"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <!-- [xml], [gym]: a motor on each hinge, gear 200, ctrlrange [-1, 1] (so at most 200 N m). -->
    <motor name="thigh" joint="thigh_joint" gear="200" ctrlrange="-1 1"/>
    <motor name="leg" joint="leg_joint" gear="200" ctrlrange="-1 1"/>
    <motor name="foot" joint="foot_joint" gear="200" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
)mjcf";

class Hopper {
 public:
  static constexpr int kFrameSkip = 4;                 // [v4]: MujocoEnv.__init__(self, "hopper.xml", 4, ...): 0.008 s
  static constexpr int kMaxEpisodeSteps = 1000;        // [reg]: max_episode_steps=1000 (TimeLimit: truncation)
  static constexpr double kRewardThreshold = 3800.0;   // [reg]: reward_threshold=3800.0
  static constexpr double kForwardRewardWeight = 1.0;  // [v4]: forward_reward_weight=1.0 (× x-velocity)
  static constexpr double kHealthyReward = 1.0;        // [v4]: healthy_reward=1.0
  static constexpr double kCtrlCostWeight = 1e-3;      // [v4]: ctrl_cost_weight=1e-3 (× Σ action²)
  static constexpr double kHealthyStateBound = 100.0;  // [v4]: healthy_state_range=(-100.0, 100.0)
  static constexpr double kHealthyZMin = 0.7;          // [v4]: healthy_z_range=(0.7, float("inf"))
  static constexpr double kHealthyAngle = 0.2;         // [v4]: healthy_angle_range=(-0.2, 0.2)
  static constexpr double kResetNoise = 5e-3;          // [v4]: reset_noise_scale=5e-3
  static constexpr double kVelocityClip = 10.0;        // [v4]: np.clip(qvel, -10, 10) in the observation

  /// The model compiled from kHopperMjcf, to share among environments (one const model, one
  /// mjData per environment).
  [[nodiscard]] static std::shared_ptr<const Model> make_model() {
    return std::make_shared<const Model>(Model::load_xml(kHopperMjcf, "hopper_v4.xml"));
  }

  /// An environment on its own copy of the model.
  Hopper() : Hopper(make_model()) {}

  /// An environment on a shared model: Gymnasium's, or a variant with the same structure (slide
  /// x, slide z, hinge y at the root, then three hinges, each driven by one ctrl-limited
  /// actuator), e.g. with other masses, friction or gear.
  explicit Hopper(std::shared_ptr<const Model> model)
      : sim_(checked(model), kFrameSkip * checked(model)->timestep()), low_(3), high_(3) {
    const mjModel* m = sim_.m();
    for (int i = 0; i < 3; ++i) {
      low_[i] = m->actuator_ctrlrange[2 * i];
      high_[i] = m->actuator_ctrlrange[2 * i + 1];
    }
  }

  // [v4]: exclude_current_positions_from_observation=True: qpos[1:] (5) and qvel (6), shape (11,).
  [[nodiscard]] Index observation_size() const { return 11; }
  [[nodiscard]] Index action_size() const { return 3; }
  [[nodiscard]] const Eigen::VectorXd& action_low() const { return low_; }    // [base]: actuator_ctrlrange
  [[nodiscard]] const Eigen::VectorXd& action_high() const { return high_; }

  /// [base] mj_resetData, then [v4] qpos += U(-5e-3, 5e-3) per entry (nq = 6) and qvel +=
  /// U(-5e-3, 5e-3) per entry (nv = 6), qpos first, drawn from rng; writes the first observation.
  void reset(Rng& rng, rl::EnvVectorOut obs) {
    check_size(obs.size(), observation_size(), "Hopper::reset: obs");
    sim_.reset();
    Vector6 qpos, qvel;
    for (int i = 0; i < 6; ++i) qpos[i] = sim_.qpos()[i] + rng.uniform(-kResetNoise, kResetNoise);
    for (int i = 0; i < 6; ++i) qvel[i] = sim_.qvel()[i] + rng.uniform(-kResetNoise, kResetNoise);
    sim_.set_state(qpos, qvel);
    write_observation(last_observation_);
    obs = last_observation_;
    x_velocity_ = 0.0;
    steps_ = 0;
    started_ = true;
    done_ = false;
    diverged_ = false;
  }

  /// One control period (four physics steps) with the motor torques action · 200 N m. Throws on
  /// a wrong size, a non-finite or out-of-bounds action, or a step after the episode ended.
  void step(const rl::EnvVector& action, rl::StepResult& result) {
    check(started_, "Hopper::step: call reset() first");
    check(!done_, "Hopper::step: the episode ended (", diverged_ ? "diverged" : "done", " after ", steps_,
          " steps); call reset() first");
    rl::check_action("Hopper", action, low_, high_);
    rl::check_step_result("Hopper", result, observation_size());
    mjData* d = sim_.d();
    for (int i = 0; i < 3; ++i) d->ctrl[i] = action[i];  // validated against the model's ctrlrange just above
    const double x_before = d->qpos[0];
    const StepStatus& status = sim_.step();
    ++steps_;
    // [v4]: ctrl_cost = ctrl_cost_weight · Σ action²; healthy_reward = float(is_healthy or
    // terminate_when_unhealthy) · 1.0, so 1 on every step, the terminal one included
    // (terminate_when_unhealthy=True).
    const double ctrl_cost = kCtrlCostWeight * action.squaredNorm();
    if (status.diverged) {
      diverged_ = true;
      x_velocity_ = 0.0;  // the state is not a continuation of the episode: no forward reward
      result.reward = kHealthyReward - ctrl_cost;
      result.observation = last_observation_;  // the last finite state, never NaN
      result.terminated = true;
    } else {
      // [v4]: x_velocity = (x_after − x_before) / dt, dt = timestep · frame_skip ([base]).
      x_velocity_ = (d->qpos[0] - x_before) / sim_.control_dt();
      result.reward = kForwardRewardWeight * x_velocity_ + kHealthyReward - ctrl_cost;
      write_observation(last_observation_);
      result.observation = last_observation_;
      // [v4]: terminated = not is_healthy (terminate_when_unhealthy=True).
      result.terminated = !healthy();
    }
    // [reg]: TimeLimit sets truncated once 1000 steps have elapsed, whatever `terminated` says.
    result.truncated = steps_ >= kMaxEpisodeSteps;
    done_ = result.terminated || result.truncated;
  }

  /// [v4] is_healthy on the current state: z, angle = qpos[1], qpos[2]; every entry of
  /// state_vector()[2:] (qpos[2:] and the unclipped qvel) strictly inside (-100, 100); 0.7 < z <
  /// inf; -0.2 < angle < 0.2. A NaN fails every comparison, so it is unhealthy.
  [[nodiscard]] bool healthy() const {
    const mjData* d = sim_.d();
    for (int i = 2; i < 6; ++i)
      if (!(d->qpos[i] > -kHealthyStateBound && d->qpos[i] < kHealthyStateBound)) return false;
    for (int i = 0; i < 6; ++i)
      if (!(d->qvel[i] > -kHealthyStateBound && d->qvel[i] < kHealthyStateBound)) return false;
    const double z = d->qpos[1], angle = d->qpos[2];
    return z > kHealthyZMin && z < std::numeric_limits<double>::infinity() && angle > -kHealthyAngle &&
           angle < kHealthyAngle;
  }

  /// The x-velocity of the last step (its forward reward before the weight), m/s.
  [[nodiscard]] double x_velocity() const { return x_velocity_; }
  /// True if the last episode ended because the simulation diverged (environment.hpp).
  [[nodiscard]] bool diverged() const { return diverged_; }
  [[nodiscard]] int steps() const { return steps_; }
  [[nodiscard]] const StepStatus& last_status() const { return sim_.last_status(); }
  [[nodiscard]] const Simulation& simulation() const { return sim_; }

 private:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Vector11 = Eigen::Matrix<double, 11, 1>;

  static std::shared_ptr<const Model> checked(const std::shared_ptr<const Model>& model) {
    check(model != nullptr && model->get() != nullptr, "Hopper: no model");
    const mjModel* m = model->get();
    check(m->nq == 6 && m->nv == 6 && m->nu == 3 && m->njnt == 6, "Hopper: ", model->source(),
          " needs 6 one-dof joints (nq = nv = 6) and 3 actuators; it has nq = ", m->nq, ", nv = ", m->nv,
          ", nu = ", m->nu);
    check(m->jnt_type[0] == mjJNT_SLIDE && m->jnt_type[1] == mjJNT_SLIDE && m->jnt_type[2] == mjJNT_HINGE &&
              m->jnt_type[3] == mjJNT_HINGE && m->jnt_type[4] == mjJNT_HINGE && m->jnt_type[5] == mjJNT_HINGE,
          "Hopper: ", model->source(), " needs slide x, slide z, hinge y (the root), then three hinges");
    for (int i = 0; i < 3; ++i)
      check(m->actuator_ctrllimited[i] != 0 && m->actuator_ctrlrange[2 * i] < m->actuator_ctrlrange[2 * i + 1],
            "Hopper: ", model->source(), ": actuator ", i, " needs a ctrlrange (the action bounds)");
    return model;
  }

  // [v4] _get_obs: qpos[1:] then clip(qvel, -10, 10) (positions are not clipped).
  void write_observation(Vector11& obs) const {
    const mjData* d = sim_.d();
    for (int i = 0; i < 5; ++i) obs[i] = d->qpos[i + 1];
    for (int i = 0; i < 6; ++i) obs[5 + i] = std::clamp(d->qvel[i], -kVelocityClip, kVelocityClip);
  }

  Simulation sim_;
  Eigen::VectorXd low_, high_;
  Vector11 last_observation_ = Vector11::Zero();
  double x_velocity_ = 0.0;
  int steps_ = 0;
  bool started_ = false;
  bool done_ = false;
  bool diverged_ = false;
};

static_assert(rl::Environment<Hopper>);

}  // namespace motiongen::sim::mujoco
