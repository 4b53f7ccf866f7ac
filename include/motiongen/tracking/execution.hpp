// Running a reference on any Plant (core/plant.hpp) and scoring it, thesis ch. 2.6.
//
// execute(): the plant starts at rest at the reference's first point, receives the command
// columns 1..N-1 one per control period (the command is the reference itself for the baseline,
// or a corrected one), and then receives the reference's last point at zero velocity until every
// joint is within `goal_tolerance` of it; that wait is the "extra time to reach the final point"
// of table 2.2 (capped at max_extra_s; then `reached_goal` is false). The goal, not the last
// corrected command, is held: a correction is meant for the motion, not for the standstill.
//
// Metrics (eq. 2.9-2.11), over the N points of the reference and the observation at the same
// times: e_q = (1/N) Σ_n Σ_m |q_r(t_n, m) − q_o(t_n, m)|, e_q̇ likewise, and
// e_eef = (1/N) Σ_n ‖F(q_r(t_n)) − F(q_o(t_n))‖ with F the tool frame's position.
#pragma once

#include <string>

#include "motiongen/core/error.hpp"
#include "motiongen/core/plant.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/forward_kinematics.hpp"

namespace motiongen::tracking {

struct ExecutionOptions {
  double goal_tolerance = 0.01;  // rad, every joint, for the end of the extra time
  double max_extra_s = 5.0;      // s of waiting at the end before giving up
};

/// What the plant did: observed q and q̇ at the reference's times (column n is the state after
/// command n; column 0 is the state reset() reported).
struct Execution {
  Eigen::MatrixXd q, qd;
  double extra_time_s = 0.0;
  bool reached_goal = false;
};

template <Plant P>
void execute(P& plant, Rng& rng, const Eigen::Ref<const Eigen::MatrixXd>& q_reference,
             const Eigen::Ref<const Eigen::MatrixXd>& q_command, const Eigen::Ref<const Eigen::MatrixXd>& qd_command,
             const ExecutionOptions& options, Execution& out, PlantObservation& observed) {
  const Index dof = static_cast<Index>(plant.dof()), n = q_reference.cols();
  check(q_reference.rows() == dof && n >= 2, "execute: q_reference must be ", dof, " x N with N >= 2, got ",
        q_reference.rows(), " x ", n);
  check(q_command.rows() == dof && q_command.cols() == n && qd_command.rows() == dof && qd_command.cols() == n,
        "execute: the commands must be ", dof, " x ", n, " like the reference, got ", q_command.rows(), " x ",
        q_command.cols(), " and ", qd_command.rows(), " x ", qd_command.cols());
  check(options.goal_tolerance > 0 && options.max_extra_s >= 0, "execute: goal_tolerance must be positive and ",
        "max_extra_s non-negative");
  out.q.resize(dof, n);
  out.qd.resize(dof, n);
  plant.reset(rng, q_reference.col(0), observed);
  out.q.col(0) = observed.q;
  out.qd.col(0) = observed.qd;
  for (Index k = 1; k < n; ++k) {
    plant.command(q_command.col(k), qd_command.col(k), observed);
    out.q.col(k) = observed.q;
    out.qd.col(k) = observed.qd;
  }
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dof);
  out.extra_time_s = 0.0;
  out.reached_goal = (observed.q - q_reference.col(n - 1)).cwiseAbs().maxCoeff() <= options.goal_tolerance;
  while (!out.reached_goal && out.extra_time_s + 1e-9 < options.max_extra_s) {
    plant.command(q_reference.col(n - 1), zero, observed);
    out.extra_time_s += plant.dt();
    out.reached_goal = (observed.q - q_reference.col(n - 1)).cwiseAbs().maxCoeff() <= options.goal_tolerance;
  }
}

struct TrackingErrors {
  double joint_pos = 0.0;  // e_q, rad (eq. 2.9)
  double joint_vel = 0.0;  // e_q̇, rad/s (eq. 2.10)
  double eef = 0.0;        // e_eef, m (eq. 2.11); 0 unless computed with a model
  Eigen::VectorXd per_joint_pos;  // (1/N) Σ_n |q_r − q_o| per joint
};

inline TrackingErrors joint_errors(const Eigen::Ref<const Eigen::MatrixXd>& q_r, const Eigen::Ref<const Eigen::MatrixXd>& qd_r,
                                   const Eigen::Ref<const Eigen::MatrixXd>& q_o, const Eigen::Ref<const Eigen::MatrixXd>& qd_o) {
  check(q_r.cols() >= 1 && q_r.rows() == q_o.rows() && q_r.cols() == q_o.cols() && qd_r.rows() == q_r.rows() &&
            qd_r.cols() == q_r.cols() && qd_o.rows() == q_r.rows() && qd_o.cols() == q_r.cols(),
        "joint_errors: reference and observation must all be dof x N (", q_r.rows(), " x ", q_r.cols(), ")");
  TrackingErrors e;
  const double n = static_cast<double>(q_r.cols());
  e.per_joint_pos = (q_r - q_o).cwiseAbs().rowwise().sum() / n;
  e.joint_pos = e.per_joint_pos.sum();
  e.joint_vel = (qd_r - qd_o).cwiseAbs().sum() / n;
  return e;
}

/// e_eef of eq. 2.11 for `frame` of `model` (m).
template <class S>
double eef_error(const kinematics::Model<S>& model, kinematics::Data<S>& data, int frame,
                 const Eigen::Ref<const Eigen::MatrixXd>& q_r, const Eigen::Ref<const Eigen::MatrixXd>& q_o) {
  check(q_r.rows() == model.nq() && q_o.rows() == model.nq() && q_r.cols() == q_o.cols() && q_r.cols() >= 1,
        "eef_error: q_r and q_o must both be ", model.nq(), " x N");
  double sum = 0.0;
  for (Index k = 0; k < q_r.cols(); ++k) {
    kinematics::forward_kinematics(model, data, q_r.col(k));
    const Eigen::Vector3d p_r = kinematics::frame_pose(model, data, frame).p;
    kinematics::forward_kinematics(model, data, q_o.col(k));
    sum += (p_r - kinematics::frame_pose(model, data, frame).p).norm();
  }
  return sum / static_cast<double>(q_r.cols());
}

}  // namespace motiongen::tracking
