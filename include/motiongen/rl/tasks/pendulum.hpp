// Pendulum-v1 as Gymnasium defines it (Farama-Foundation/Gymnasium,
// gymnasium/envs/classic_control/pendulum.py; facts in shared/reference/rl-notes.md sec. 1.1),
// written here from that definition: a validation task no one in this project designed.
//
//   state        θ (0 = upright), θ̇ ∈ [−8, 8] rad/s;  observation (cos θ, sin θ, θ̇)
//   action       torque u ∈ [−2, 2] N m
//   constants    dt = 0.05 s, g = 10, m = 1, l = 1
//   reward       −(angle_normalize(θ)² + 0.1 θ̇² + 0.001 u²), on the state before the step
//   dynamics     θ̇ ← clip(θ̇ + (3g/(2l) sin θ + 3u/(m l²)) dt, ±8), then θ ← θ + θ̇ dt
//   reset        θ ~ U[−π, π], θ̇ ~ U[−1, 1]
//   episode      never terminates; truncated after 200 steps (a learner bootstraps there)
// Gymnasium clips the torque to [−2, 2] inside step(); here an action outside the bounds is
// refused (rl/environment.hpp), and the clip of θ̇ is part of the task's dynamics.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motiongen/rl/environment.hpp"

namespace motiongen::rl {

class Pendulum {
 public:
  static constexpr double kDt = 0.05, kG = 10.0, kM = 1.0, kL = 1.0, kMaxSpeed = 8.0, kMaxTorque = 2.0;
  static constexpr int kMaxSteps = 200;

  Pendulum() : low_(Eigen::VectorXd::Constant(1, -kMaxTorque)), high_(Eigen::VectorXd::Constant(1, kMaxTorque)) {}

  [[nodiscard]] Index observation_size() const { return 3; }
  [[nodiscard]] Index action_size() const { return 1; }
  [[nodiscard]] const Eigen::VectorXd& action_low() const { return low_; }
  [[nodiscard]] const Eigen::VectorXd& action_high() const { return high_; }
  [[nodiscard]] double theta() const { return theta_; }
  [[nodiscard]] double theta_dot() const { return theta_dot_; }
  [[nodiscard]] int steps() const { return steps_; }

  void reset(Rng& rng, EnvVectorOut obs) {
    check_size(obs.size(), 3, "Pendulum::reset observation");
    theta_ = rng.uniform(-std::numbers::pi, std::numbers::pi);
    theta_dot_ = rng.uniform(-1.0, 1.0);
    steps_ = 0;
    live_ = true;
    observe(obs);
  }

  /// Sets the state directly (tests, evaluation from given starts).
  void set_state(double theta, double theta_dot, EnvVectorOut obs) {
    check(std::isfinite(theta) && std::isfinite(theta_dot) && std::abs(theta_dot) <= kMaxSpeed,
          "Pendulum::set_state: need finite theta and |theta_dot| <= 8, got ", theta, ", ", theta_dot);
    theta_ = theta;
    theta_dot_ = theta_dot;
    steps_ = 0;
    live_ = true;
    observe(obs);
  }

  void step(const EnvVector& action, StepResult& result) {
    check(live_, "Pendulum::step: the episode has ended (or never started): call reset()");
    check_action("Pendulum::step", action, low_, high_);
    check_step_result("Pendulum::step", result, 3);
    const double u = action[0];
    const double th = angle_normalize(theta_);
    result.reward = -(th * th + 0.1 * theta_dot_ * theta_dot_ + 0.001 * u * u);
    theta_dot_ = std::clamp(theta_dot_ + (3.0 * kG / (2.0 * kL) * std::sin(theta_) + 3.0 / (kM * kL * kL) * u) * kDt,
                            -kMaxSpeed, kMaxSpeed);
    theta_ += theta_dot_ * kDt;
    ++steps_;
    result.terminated = false;
    result.truncated = steps_ >= kMaxSteps;
    live_ = !result.truncated;
    observe(result.observation);
  }

  /// θ wrapped into [−π, π), as Gymnasium's angle_normalize.
  static double angle_normalize(double x) {
    const double two_pi = 2.0 * std::numbers::pi;
    return x - two_pi * std::floor((x + std::numbers::pi) / two_pi);
  }

 private:
  void observe(EnvVectorOut obs) const {
    obs[0] = std::cos(theta_);
    obs[1] = std::sin(theta_);
    obs[2] = theta_dot_;
  }

  Eigen::VectorXd low_, high_;
  double theta_ = 0.0, theta_dot_ = 0.0;
  int steps_ = 0;
  bool live_ = false;
};

static_assert(Environment<Pendulum>);

}  // namespace motiongen::rl
