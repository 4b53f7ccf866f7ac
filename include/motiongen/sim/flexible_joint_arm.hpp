// A simulated flexible-joint (series-elastic) arm with a vendor-like inner controller: the
// stand-in for the real Baxter of thesis ch. 2 and 3, behind the Plant concept (core/plant.hpp)
// that a real robot driver fills too.
//
// Physics (Spong 1987, "Modeling and control of elastic joint robots"), per joint i:
//   link:   M(q) q̈ + C(q, q̇) q̇ + g(q) + d_l q̇ = τ_s,      τ_s = K (θ − q) + D (θ̇ − q̇)
//   motor:  B θ̈ + τ_s + f_v θ̇ + f_c tanh(θ̇ / v_c) = τ_m
// q is the link-side angle (what the joint encoder reports), θ the motor angle reflected through
// the gearbox, K the spring stiffness, D the damping across it, B the reflected rotor inertia,
// f_v and f_c the motor's viscous and Coulomb friction (the sign function smoothed over
// v_c = FlexibleJointParams::coulomb_velocity so the integrator sees a continuous right-hand
// side), d_l the link model's own joint damping (URDF <dynamics>, applied by ABA). The rigid link
// dynamics are motiongen's ABA (kinematics/dynamics.hpp) with armature off; K and B are written
// into the plant's model (Model::joint_stiffness(), armature_diagonal()).
//
// Integration: classical RK4 at params.step_s (default 1 ms), the motor torque held constant over
// each step (the inner loop runs at the same rate). With the controller, friction and damping
// off, the total energy (link kinetic + rotor kinetic + gravity + spring) of the Baxter arm
// drifts by 5e-5 J over 2 s while several J move between gravity and the springs (tests/sim).
//
// Inner controller at params.step_s, a model of a vendor's joint controller:
//   kInverseDynamics:  τ_m = M̂(q_d) q̈_d + ĥ(q_d, q̇_d) + Kp (q_d − q̃) + Kd (q̇_d − θ̇)
//   kPosition:         τ_m = ĝ(q̃) + Kp (q_d − q̃) − Kd θ̇
// M̂, ĥ, ĝ come from an internal rigid model that knows no springs, no payload and carries
// per-link mass errors (params.internal_mass_scale); q̃ is the link encoder reading (with noise).
// The damping acts on the motor rate θ̇ (collocated): on the link rate, through the spring, the
// loop went unstable at useful gains.
// References arrive once per command period dt (20 Hz in the thesis) as a joint position and
// velocity to reach at the end of the period; the controller follows the cubic Hermite
// interpolant from the previous reference to the new one (which gives q̈_d), delayed by
// params.latency_s. A reference outside the joint limits is clipped to them, as a vendor driver
// does, and counted (clipped_references()).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "motiongen/core/error.hpp"
#include "motiongen/core/plant.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/dynamics.hpp"
#include "motiongen/kinematics/model_builder.hpp"

namespace motiongen::sim {

enum class InnerController {
  kInverseDynamics,  // feed-forward torque from the internal model + PD (the thesis's baseline)
  kPosition,         // PD on position with gravity compensation (Baxter's position mode)
};

inline const char* to_string(InnerController c) {
  return c == InnerController::kInverseDynamics ? "inverse-dynamics" : "position";
}

/// Everything about the plant that is not the rigid links: per-joint vectors have size dof, the
/// mass scale one entry per moving link (in joint order). Units SI.
struct FlexibleJointParams {
  Eigen::VectorXd stiffness;       // K, N·m/rad (> 0)
  Eigen::VectorXd spring_damping;  // D, N·m·s/rad (>= 0)
  Eigen::VectorXd motor_inertia;   // B, kg·m² reflected to the joint (> 0)
  Eigen::VectorXd motor_viscous;   // f_v, N·m·s/rad (>= 0)
  Eigen::VectorXd motor_coulomb;   // f_c, N·m (>= 0)
  Eigen::VectorXd kp;              // N·m/rad (>= 0)
  Eigen::VectorXd kd;              // N·m·s/rad (>= 0)
  Eigen::VectorXd internal_mass_scale;  // the controller model's mass and inertia of link i (> 0)
  double coulomb_velocity = 0.01;  // v_c of the smoothed sign, rad/s (> 0)
  double encoder_noise = 0.0;      // std of the reported q, rad (>= 0)
  double velocity_noise = 0.0;     // std of the reported q̇, rad/s (>= 0)
  double latency_s = 0.0;          // reference delay, s, in [0, dt)
  double step_s = 1e-3;            // integration and inner-loop period, s; dt must be a multiple
  double dt_s = 0.05;              // command period, s
  InnerController controller = InnerController::kInverseDynamics;

  /// Throws a motiongen::Error naming the first bad field.
  void validate(Index dof) const {
    auto vec = [&](const Eigen::VectorXd& v, const char* name, bool positive) {
      check(v.size() == dof, "FlexibleJointParams: ", name, " has ", v.size(), " entries, the arm has ", dof,
            " joints");
      for (Index i = 0; i < dof; ++i)
        check(std::isfinite(v(i)) && (positive ? v(i) > 0 : v(i) >= 0), "FlexibleJointParams: ", name, "[", i,
              "] = ", v(i), " must be ", positive ? "positive" : "non-negative", " and finite");
    };
    vec(stiffness, "stiffness", true);
    vec(spring_damping, "spring_damping", false);
    vec(motor_inertia, "motor_inertia", true);
    vec(motor_viscous, "motor_viscous", false);
    vec(motor_coulomb, "motor_coulomb", false);
    vec(kp, "kp", false);
    vec(kd, "kd", false);
    vec(internal_mass_scale, "internal_mass_scale", true);
    auto scalar = [](double v, const char* name, bool positive) {
      check(std::isfinite(v) && (positive ? v > 0 : v >= 0), "FlexibleJointParams: ", name, " = ", v, " must be ",
            positive ? "positive" : "non-negative", " and finite");
    };
    scalar(coulomb_velocity, "coulomb_velocity", true);
    scalar(encoder_noise, "encoder_noise", false);
    scalar(velocity_noise, "velocity_noise", false);
    scalar(latency_s, "latency_s", false);
    scalar(step_s, "step_s", true);
    scalar(dt_s, "dt_s", true);
    const double ratio = dt_s / step_s;
    check(std::abs(ratio - std::round(ratio)) < 1e-9 * ratio, "FlexibleJointParams: dt_s = ", dt_s,
          " is not a multiple of step_s = ", step_s);
    check(latency_s < dt_s, "FlexibleJointParams: latency_s = ", latency_s, " must be below dt_s = ", dt_s);
  }
};

/// A rigid payload the robot carries but its controller does not know about.
struct Payload {
  double mass = 0.0;                            // kg; 0: none
  std::string link;                             // link it is fixed to (e.g. "left_gripper")
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // its centre of mass in that link's frame
};

/// The physical state of the simulation (not what the encoders report).
struct FlexibleJointState {
  Eigen::VectorXd q, qd, theta, thetad;  // link angle and rate, motor angle and rate
};

class FlexibleJointArm {
 public:
  /// `links`: a rigid model of the arm alone (every joint actuated, no mimic joints; its joint
  /// damping and friction act on the link side). The plant's model adds `payload` and writes K
  /// and B into it; the controller's model scales each moving link's inertials by
  /// params.internal_mass_scale and knows neither the springs nor the payload.
  FlexibleJointArm(const kinematics::Model<double>& links, FlexibleJointParams params, const Payload& payload = {})
      : params_(std::move(params)),
        model_(plant_model(links, params_, payload)),
        internal_(internal_model(links, params_)),
        data_(model_),
        internal_data_(internal_),
        dof_(links.nq()) {
    params_.validate(dof_);
    lower_ = model_.lower_limits();
    upper_ = model_.upper_limits();
    substeps_ = static_cast<int>(std::lround(params_.dt_s / params_.step_s));
    latency_steps_ = static_cast<int>(std::lround(params_.latency_s / params_.step_s));
    auto z = [&] { return Eigen::VectorXd::Zero(dof_); };
    state_ = {z(), z(), z(), z()};
    for (auto* v : {&q_ref0_, &qd_ref0_, &q_ref1_, &qd_ref1_, &q_prev0_, &qd_prev0_, &q_d_, &qd_d_, &qdd_d_, &tau_m_,
                    &q_meas_, &qd_meas_, &tau_tmp_})
      *v = z();
    for (auto& s : k_) s = {z(), z(), z(), z()};
    tmp_ = {z(), z(), z(), z()};
  }

  Index dof() const { return dof_; }
  double dt() const { return params_.dt_s; }
  const FlexibleJointParams& params() const { return params_; }
  /// The simulated robot: links, payload, K as joint stiffness, B as armature.
  const kinematics::Model<double>& model() const { return model_; }
  /// The controller's rigid model (mass errors, no springs, no payload).
  const kinematics::Model<double>& internal_model() const { return internal_; }
  const FlexibleJointState& state() const { return state_; }
  double time() const { return t_; }
  /// References clipped to the joint limits since the last reset() (one per joint and command).
  long clipped_references() const { return clipped_; }

  /// At rest at q0 with the springs deflected to hold the arm against gravity (θ = q0 + K⁻¹g(q0)),
  /// so nothing moves until the first command. One draw from rng seeds the episode's encoder noise
  /// (the same rng state gives the same episode).
  void reset(Rng& rng, const PlantVector& q0, PlantObservation& observed) {
    check_size(q0.size(), dof_, "FlexibleJointArm::reset: q0");
    check_finite(q0, "FlexibleJointArm::reset: q0");
    observed.check_dof(dof_);
    for (Index i = 0; i < dof_; ++i)
      check(q0(i) >= lower_(i) && q0(i) <= upper_(i), "FlexibleJointArm::reset: q0[", i, "] = ", q0(i),
            " is outside the limits of joint '", model_.joint_name(static_cast<int>(i)), "' [", lower_(i), ", ",
            upper_(i), "]");
    noise_.reseed(rng.next_u64());
    t_ = 0.0;
    clipped_ = 0;
    state_.q = q0;
    state_.qd.setZero();
    state_.thetad.setZero();
    kinematics::gravity_torques(model_, data_, state_.q, tau_tmp_);
    state_.theta = state_.q + tau_tmp_.cwiseQuotient(params_.stiffness);
    q_ref0_ = q0;
    qd_ref0_.setZero();
    q_ref1_ = q0;
    qd_ref1_.setZero();
    q_prev0_ = q0;
    qd_prev0_.setZero();
    observe(observed);
  }

  /// One command period: the reference (q_ref, qd_ref) is the state to reach at the period's end.
  void command(const PlantVector& q_ref, const PlantVector& qd_ref, PlantObservation& observed) {
    check_size(q_ref.size(), dof_, "FlexibleJointArm::command: q_ref");
    check_size(qd_ref.size(), dof_, "FlexibleJointArm::command: qd_ref");
    check_finite(q_ref, "FlexibleJointArm::command: q_ref");
    check_finite(qd_ref, "FlexibleJointArm::command: qd_ref");
    observed.check_dof(dof_);
    // The segment being executed when this command arrives finishes during the latency.
    q_prev0_ = q_ref0_;
    qd_prev0_ = qd_ref0_;
    q_ref0_ = q_ref1_;
    qd_ref0_ = qd_ref1_;
    for (Index i = 0; i < dof_; ++i) {
      double v = q_ref(i);
      if (v < lower_(i) || v > upper_(i)) {
        v = std::min(std::max(v, lower_(i)), upper_(i));
        ++clipped_;
      }
      q_ref1_(i) = v;
    }
    qd_ref1_ = qd_ref;
    for (int s = 0; s < substeps_; ++s) {
      // Inner-loop time since this command arrived, minus the latency: < 0 is the old segment.
      const double local = (s - latency_steps_) * params_.step_s;
      if (local < 0)
        interpolate(q_prev0_, qd_prev0_, q_ref0_, qd_ref0_, local + params_.dt_s);
      else
        interpolate(q_ref0_, qd_ref0_, q_ref1_, qd_ref1_, local);
      control();
      step_torque(tau_m_);
    }
    observe(observed);
  }

  /// Advances the physics by one step_s with motor torque tau_m held constant (no controller):
  /// for tests and for users who bring their own joint controller.
  void step_torque(const Eigen::VectorXd& tau_m) {
    MOTIONGEN_ASSERT(tau_m.size() == dof_, "step_torque: tau_m has size ", tau_m.size());
    const double h = params_.step_s;
    derivative(state_, tau_m, k_[0]);
    axpy(state_, 0.5 * h, k_[0], tmp_);
    check_stage();
    derivative(tmp_, tau_m, k_[1]);
    axpy(state_, 0.5 * h, k_[1], tmp_);
    check_stage();
    derivative(tmp_, tau_m, k_[2]);
    axpy(state_, h, k_[2], tmp_);
    check_stage();
    derivative(tmp_, tau_m, k_[3]);
    state_.q += h / 6 * (k_[0].q + 2 * k_[1].q + 2 * k_[2].q + k_[3].q);
    state_.qd += h / 6 * (k_[0].qd + 2 * k_[1].qd + 2 * k_[2].qd + k_[3].qd);
    state_.theta += h / 6 * (k_[0].theta + 2 * k_[1].theta + 2 * k_[2].theta + k_[3].theta);
    state_.thetad += h / 6 * (k_[0].thetad + 2 * k_[1].thetad + 2 * k_[2].thetad + k_[3].thetad);
    t_ += h;
    check_diverged(state_, t_);
  }

  /// Total mechanical energy: link kinetic + rotor kinetic + gravity + spring (J).
  double energy() {
    kinematics::DynamicsOptions no_armature;
    no_armature.armature = false;
    const double link_kinetic = kinematics::kinetic_energy(model_, data_, state_.q, state_.qd, no_armature);
    const double rotor = 0.5 * (params_.motor_inertia.array() * state_.thetad.array().square()).sum();
    const double spring = 0.5 * (params_.stiffness.array() * (state_.theta - state_.q).array().square()).sum();
    return link_kinetic + rotor + spring + kinematics::potential_energy(model_, data_, state_.q);
  }

  /// The plant's model: links + payload, with K and B written into its joints.
  static kinematics::Model<double> plant_model(const kinematics::Model<double>& links,
                                               const FlexibleJointParams& params, const Payload& payload) {
    check(!links.has_mimic_joints(), "FlexibleJointArm: model '", links.name(),
          "' has mimic joints; the flexible-joint plant needs every joint actuated");
    params.validate(links.nq());
    kinematics::ModelBuilder<double> b(links);
    for (int i = 0; i < links.nq(); ++i) {
      b.set_stiffness(links.joint_name(i), params.stiffness(i));
      b.set_armature(links.joint_name(i), params.motor_inertia(i));
    }
    check(std::isfinite(payload.mass) && payload.mass >= 0, "FlexibleJointArm: payload mass ", payload.mass,
          " must be non-negative and finite");
    if (payload.mass > 0) {
      check(links.has_link(payload.link), "FlexibleJointArm: payload link '", payload.link, "' is not in model '",
            links.name(), "'");
      b.add_payload(payload.link, payload.mass, payload.com);
    }
    return b.build();
  }

  /// The controller's model: moving link i's mass and inertia scaled by internal_mass_scale(i).
  static kinematics::Model<double> internal_model(const kinematics::Model<double>& links,
                                                  const FlexibleJointParams& params) {
    params.validate(links.nq());
    kinematics::ModelBuilder<double> b(links);
    for (int i = 0; i < links.nq(); ++i) {
      b.set_armature(links.joint_name(i), params.motor_inertia(i));
      b.scale_link_inertial(links.link_name(links.joint_link(i)), params.internal_mass_scale(i));
    }
    return b.build();
  }

 private:
  // Cubic Hermite from (q0, v0) at 0 to (q1, v1) at dt, evaluated at s: q_d_, qd_d_, qdd_d_.
  void interpolate(const Eigen::VectorXd& q0, const Eigen::VectorXd& v0, const Eigen::VectorXd& q1,
                   const Eigen::VectorXd& v1, double s) {
    const double T = params_.dt_s, u = s / T;
    const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
    const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
    const double d00 = (6 * u * u - 6 * u) / T, d10 = 3 * u * u - 4 * u + 1;
    const double d01 = (-6 * u * u + 6 * u) / T, d11 = 3 * u * u - 2 * u;
    const double a00 = (12 * u - 6) / (T * T), a10 = (6 * u - 4) / T;
    const double a01 = (-12 * u + 6) / (T * T), a11 = (6 * u - 2) / T;
    q_d_ = h00 * q0 + h10 * T * v0 + h01 * q1 + h11 * T * v1;
    qd_d_ = d00 * q0 + d10 * v0 + d01 * q1 + d11 * v1;
    qdd_d_ = a00 * q0 + a10 * v0 + a01 * q1 + a11 * v1;
  }

  void control() {
    measure(q_meas_, qd_meas_);
    if (params_.controller == InnerController::kInverseDynamics) {
      kinematics::rnea_unchecked(internal_, internal_data_, q_d_, qd_d_, qdd_d_, tau_m_);
      tau_m_.array() += params_.kp.array() * (q_d_ - q_meas_).array() + params_.kd.array() * (qd_d_ - state_.thetad).array();
    } else {
      kinematics::gravity_torques(internal_, internal_data_, q_meas_, tau_m_);
      tau_m_.array() += params_.kp.array() * (q_d_ - q_meas_).array() - params_.kd.array() * state_.thetad.array();
    }
  }

  void measure(Eigen::VectorXd& q, Eigen::VectorXd& qd) {
    q = state_.q;
    qd = state_.qd;
    if (params_.encoder_noise > 0)
      for (Index i = 0; i < dof_; ++i) q(i) += params_.encoder_noise * noise_.normal();
    if (params_.velocity_noise > 0)
      for (Index i = 0; i < dof_; ++i) qd(i) += params_.velocity_noise * noise_.normal();
  }

  void observe(PlantObservation& observed) {
    measure(observed.q, observed.qd);
    observed.t = t_;
    observed.effort = params_.stiffness.cwiseProduct(state_.theta - state_.q);
    observed.has_effort = true;
  }

  // dx/dt of the state x under motor torque tau_m, into out (same layout as the state).
  void derivative(const FlexibleJointState& x, const Eigen::VectorXd& tau_m, FlexibleJointState& out) {
    tau_tmp_ = params_.stiffness.cwiseProduct(x.theta - x.q) + params_.spring_damping.cwiseProduct(x.thetad - x.qd);
    kinematics::DynamicsOptions no_armature;
    no_armature.armature = false;
    kinematics::aba_unchecked(model_, data_, x.q, x.qd, tau_tmp_, out.qd, nullptr, no_armature);  // q̈ into out.qd
    out.q = x.qd;
    out.theta = x.thetad;
    for (Index i = 0; i < dof_; ++i) {
      const double friction = params_.motor_viscous(i) * x.thetad(i) +
                              params_.motor_coulomb(i) * std::tanh(x.thetad(i) / params_.coulomb_velocity);
      out.thetad(i) = (tau_m(i) - tau_tmp_(i) - friction) / params_.motor_inertia(i);
    }
  }

  // A diverging state is an Error before it reaches ABA (whose debug tier would assert instead).
  static void check_diverged(const FlexibleJointState& x, double t) {
    check(x.q.allFinite() && x.qd.allFinite() && x.theta.allFinite() && x.thetad.allFinite(),
          "FlexibleJointArm: the simulation diverged at t = ", t,
          " s (a non-finite state; step_s too large for the stiffness, or unstable gains)");
  }
  void check_stage() const { check_diverged(tmp_, t_); }

  static void axpy(const FlexibleJointState& x, double a, const FlexibleJointState& k, FlexibleJointState& out) {
    out.q = x.q + a * k.q;
    out.qd = x.qd + a * k.qd;
    out.theta = x.theta + a * k.theta;
    out.thetad = x.thetad + a * k.thetad;
  }

  FlexibleJointParams params_;
  kinematics::Model<double> model_, internal_;
  kinematics::Data<double> data_, internal_data_;
  Index dof_;
  Eigen::VectorXd lower_, upper_;
  int substeps_ = 0, latency_steps_ = 0;
  FlexibleJointState state_, tmp_;
  FlexibleJointState k_[4];
  Eigen::VectorXd q_ref0_, qd_ref0_, q_ref1_, qd_ref1_, q_prev0_, qd_prev0_;
  Eigen::VectorXd q_d_, qd_d_, qdd_d_, tau_m_, q_meas_, qd_meas_, tau_tmp_;
  Rng noise_;
  double t_ = 0.0;
  long clipped_ = 0;
};

static_assert(Plant<FlexibleJointArm>);

}  // namespace motiongen::sim
