// InvertedPendulum: Gymnasium's InvertedPendulum-v4 on MuJoCo 2.2.2, as a motiongen::rl::Environment
// (issue 15: a MuJoCo task nobody here designed, to validate the bridge and PPO against published
// returns). A cart on a rail pushes an unactuated pole; the episode earns 1 per step while the
// pole stays within 0.2 rad of upright, for at most 1000 steps.
//
// Every number below is Gymnasium's (Farama-Foundation/Gymnasium), read from:
//   [xml]  gymnasium/envs/mujoco/assets/inverted_pendulum.xml (commit fc2d8ca6)
//   [v4]   gymnasium/envs/mujoco/inverted_pendulum_v4.py (commit 13abcc90)
//   [base] gymnasium/envs/mujoco/mujoco_env.py (commit 003319d7): the action space is the
//          actuators' ctrlrange; a step sets ctrl and calls mj_step frame_skip times
//   [reg]  gymnasium/envs/__init__.py (commit 00d0f217): register(id="InvertedPendulum-v4",
//          max_episode_steps=1000, reward_threshold=950.0); gymnasium/wrappers/time_limit.py
//          (commit 0cad4fa6): truncated = True once elapsed steps >= max_episode_steps
// The MJCF text is written here from those facts, not copied: ranges in radians with
// autolimits (MuJoCo 2.2.2 needs `autolimits` or explicit `limited`), capsules given by fromto
// instead of a rotated frame (the same capsule, hence the same mass and inertia).
//
// Where this differs from Gymnasium, on purpose: an action outside [-3, 3] or non-finite is an
// Error (rl/environment.hpp) where Gymnasium lets MuJoCo clamp it; a diverged simulation (which
// Gymnasium's model cannot reach with in-range actions; a modified model can) ends the episode
// as terminated with diverged() set and the last finite observation, never NaN (MuJoCo itself
// would silently reset the state, environment.hpp). Noise comes from motiongen::Rng, so the
// same seed gives bit-identical episodes here but not Gymnasium's numbers.
#pragma once

#include <cmath>
#include <memory>
#include <string_view>

#include "motiongen/core/error.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/rl/environment.hpp"
#include "motiongen/sim/mujoco/environment.hpp"
#include "motiongen/sim/mujoco/model.hpp"

namespace motiongen::sim::mujoco {

/// The InvertedPendulum-v4 model (facts from [xml]; comments name them).
inline constexpr std::string_view kInvertedPendulumMjcf = R"mjcf(<mujoco model="inverted_pendulum_v4">
  <!-- [xml]: inertia from the geoms (default density 1000 kg/m^3); radians and autolimits are
       this file's choice (MuJoCo 2.2.2 rejects a range without limited or autolimits). -->
  <compiler angle="radian" autolimits="true" inertiafromgeom="true"/>
  <!-- [xml]: 0.02 s step, RK4, gravity -9.81 m/s^2 along z. -->
  <option timestep="0.02" integrator="RK4" gravity="0 0 -9.81"/>
  <!-- Not Gymnasium's: memory sizes only. MuJoCo 2.2.2's defaults (njmax 500, nconmax 100) give a
       10 MB stack that mj_resetData clears at every reset (21 % of PPO's time on this task, measured);
       this model has no contacts (contype 0) and at most 2 constraint rows (the two joint limits).
       The physics is unchanged; an overflow would be reported (environment.hpp). -->
  <size njmax="8" nconmax="4" nstack="2000"/>
  <default>
    <!-- [xml]: joint damping 1, no armature; geoms never collide (contype 0). -->
    <joint damping="1" armature="0"/>
    <geom contype="0" friction="1 0.1 0.1"/>
  </default>
  <worldbody>
    <!-- [xml]: the rail, a capsule of radius 0.02 and half-length 1 along x (massless: world). -->
    <geom name="rail" type="capsule" fromto="-1 0 0  1 0 0" size="0.02" rgba="0.3 0.3 0.7 1"/>
    <body name="cart" pos="0 0 0">
      <!-- [xml]: the cart slides along x within [-1, 1] m. -->
      <joint name="slider" type="slide" axis="1 0 0" pos="0 0 0" range="-1 1"/>
      <!-- [xml]: capsule of radius 0.1, half-length 0.1 along x. -->
      <geom name="cart" type="capsule" fromto="-0.1 0 0  0.1 0 0" size="0.1" rgba="0.7 0.7 0 1"/>
      <body name="pole" pos="0 0 0">
        <!-- [xml]: the pole hinges about y within [-90, 90] degrees. -->
        <joint name="hinge" type="hinge" axis="0 1 0" pos="0 0 0" range="-1.5707963267948966 1.5707963267948966"/>
        <!-- [xml]: capsule of radius 0.049 from the hinge to (0.001, 0, 0.6): the 1 mm lean
             makes upright an unstable, not a balanced, rest. -->
        <geom name="cpole" type="capsule" fromto="0 0 0  0.001 0 0.6" size="0.049" rgba="0 0.7 0.7 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <!-- [xml]: a motor on the slider, gear 100, ctrlrange [-3, 3] (so at most 300 N). -->
    <motor name="slide" joint="slider" gear="100" ctrlrange="-3 3"/>
  </actuator>
</mujoco>
)mjcf";

class InvertedPendulum {
 public:
  static constexpr int kFrameSkip = 2;              // [v4]: MujocoEnv.__init__(..., 2, ...): 0.04 s per step
  static constexpr int kMaxEpisodeSteps = 1000;     // [reg]: max_episode_steps=1000 (TimeLimit: truncation)
  static constexpr double kRewardThreshold = 950.0; // [reg]: reward_threshold=950.0
  static constexpr double kAngleLimit = 0.2;        // [v4]: terminated when |qpos[1]| > 0.2 (rad)
  static constexpr double kResetNoise = 0.01;       // [v4]: qpos, qvel += U(-0.01, 0.01)
  static constexpr double kReward = 1.0;            // [v4]: reward = 1.0 every step

  /// The model compiled from kInvertedPendulumMjcf, to share among environments (one const
  /// model, one mjData per environment).
  [[nodiscard]] static std::shared_ptr<const Model> make_model() {
    return std::make_shared<const Model>(Model::load_xml(kInvertedPendulumMjcf, "inverted_pendulum_v4.xml"));
  }

  /// An environment on its own copy of the model.
  InvertedPendulum() : InvertedPendulum(make_model()) {}

  /// An environment on a shared model: Gymnasium's, or a variant with the same structure (a
  /// slide and a hinge joint, one ctrl-limited actuator), e.g. with other masses or gear.
  explicit InvertedPendulum(std::shared_ptr<const Model> model)
      : sim_(checked(model), kFrameSkip * checked(model)->timestep()), low_(1), high_(1) {
    const mjModel* m = sim_.m();
    low_[0] = m->actuator_ctrlrange[0];
    high_[0] = m->actuator_ctrlrange[1];
  }

  [[nodiscard]] Index observation_size() const { return 4; }  // [v4]: concat(qpos, qvel), shape (4,)
  [[nodiscard]] Index action_size() const { return 1; }
  [[nodiscard]] const Eigen::VectorXd& action_low() const { return low_; }    // [base]: actuator_ctrlrange
  [[nodiscard]] const Eigen::VectorXd& action_high() const { return high_; }

  /// [base] mj_resetData, then [v4] qpos and qvel += U(-0.01, 0.01) per entry (qpos first),
  /// drawn from rng; writes the first observation.
  void reset(Rng& rng, rl::EnvVectorOut obs) {
    check_size(obs.size(), observation_size(), "InvertedPendulum::reset: obs");
    sim_.reset();
    Eigen::Vector2d qpos, qvel;
    for (int i = 0; i < 2; ++i) qpos[i] = sim_.qpos()[i] + rng.uniform(-kResetNoise, kResetNoise);
    for (int i = 0; i < 2; ++i) qvel[i] = sim_.qvel()[i] + rng.uniform(-kResetNoise, kResetNoise);
    sim_.set_state(qpos, qvel);
    write_observation(last_observation_);
    obs = last_observation_;
    steps_ = 0;
    started_ = true;
    done_ = false;
    diverged_ = false;
  }

  /// One control period (two physics steps) with the cart force action[0] · 100 N. Throws on a
  /// wrong size, a non-finite or out-of-bounds action, or a step after the episode ended.
  void step(const rl::EnvVector& action, rl::StepResult& result) {
    check(started_, "InvertedPendulum::step: call reset() first");
    check(!done_, "InvertedPendulum::step: the episode ended (", diverged_ ? "diverged" : "done", " after ", steps_,
          " steps); call reset() first");
    rl::check_action("InvertedPendulum", action, low_, high_);
    rl::check_step_result("InvertedPendulum", result, observation_size());
    sim_.d()->ctrl[0] = action[0];  // validated against the model's ctrlrange just above
    const StepStatus& status = sim_.step();
    ++steps_;
    result.reward = kReward;
    if (status.diverged) {
      diverged_ = true;
      result.observation = last_observation_;  // the last finite state, never NaN
      result.terminated = true;
    } else {
      write_observation(last_observation_);
      result.observation = last_observation_;
      // [v4]: terminated = not np.isfinite(ob).all() or abs(ob[1]) > 0.2
      result.terminated = !last_observation_.allFinite() || std::abs(last_observation_[1]) > kAngleLimit;
    }
    // [reg]: TimeLimit sets truncated once 1000 steps have elapsed, whatever `terminated` says.
    result.truncated = steps_ >= kMaxEpisodeSteps;
    done_ = result.terminated || result.truncated;
  }

  /// True if the last episode ended because the simulation diverged (environment.hpp).
  [[nodiscard]] bool diverged() const { return diverged_; }
  [[nodiscard]] int steps() const { return steps_; }
  [[nodiscard]] const StepStatus& last_status() const { return sim_.last_status(); }
  [[nodiscard]] const Simulation& simulation() const { return sim_; }

 private:
  static std::shared_ptr<const Model> checked(const std::shared_ptr<const Model>& model) {
    check(model != nullptr && model->get() != nullptr, "InvertedPendulum: no model");
    const mjModel* m = model->get();
    check(m->nq == 2 && m->nv == 2 && m->nu == 1 && m->njnt == 2, "InvertedPendulum: ", model->source(),
          " needs 2 joints (nq = nv = 2) and one actuator; it has nq = ", m->nq, ", nv = ", m->nv, ", nu = ", m->nu);
    check(m->jnt_type[0] == mjJNT_SLIDE && m->jnt_type[1] == mjJNT_HINGE, "InvertedPendulum: ", model->source(),
          " needs a slide joint (the cart) then a hinge joint (the pole)");
    check(m->actuator_ctrllimited[0] != 0 && m->actuator_ctrlrange[0] < m->actuator_ctrlrange[1],
          "InvertedPendulum: ", model->source(), ": the actuator needs a ctrlrange (the action bounds)");
    return model;
  }

  void write_observation(Eigen::Vector4d& obs) const {
    const mjData* d = sim_.d();
    obs << d->qpos[0], d->qpos[1], d->qvel[0], d->qvel[1];
  }

  Simulation sim_;
  Eigen::VectorXd low_, high_;
  Eigen::Vector4d last_observation_ = Eigen::Vector4d::Zero();
  int steps_ = 0;
  bool started_ = false;
  bool done_ = false;
  bool diverged_ = false;
};

static_assert(rl::Environment<InvertedPendulum>);

}  // namespace motiongen::sim::mujoco
