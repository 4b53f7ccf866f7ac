// Inverse kinematics behind one interface, solve_ik / ik_step, with the method an option
// (IkOptions::method): Levenberg-Marquardt with error-dependent damping (the default; Sugihara
// 2011, "Solvability-unconcerned inverse kinematics by the Levenberg-Marquardt method", IEEE
// T-RO 27(5)), selectively damped least squares (Buss & Kim 2005, "Selectively damped least
// squares for inverse kinematics", J. Graphics Tools 10(3)), damped least squares and the
// pseudo-inverse. As Data is apart from Model, the solver's scratch (IkWorkspace) is apart from
// what it reports (IkResult).
//
// One iteration:
//   1. e = pose_error(target, FK(q)), weighted per block; each block clamped in norm to
//      max_position_step / max_rotation_step (the paper's target clamping) into e_w.
//   2. J = weighted chain Jacobian, less the columns of the joints that sit on a limit and whose
//      step (computed once with all columns) points out of it: those joints are held and the step
//      is recomputed without them (an active set; projecting such a step instead wastes it and
//      made the attempts on Baxter and Centauro crawl along the limits).
//   3. The step Δq, by method:
//      SDLS (the paper's algorithm, not Bullet's rescaled variant): J = Σ σ_i u_i v_iᵀ from the
//        6 x 6 Gram matrix J Jᵀ = U Σ² Uᵀ (fixed size: no allocation), v_i = Jᵀ u_i / σ_i,
//        σ_i below sqrt(ε)·σ_max treated as zero; α_i = u_iᵀ e_w; N_i = Σ_blocks ‖u_i,block‖
//        (position and orientation are the paper's "end effectors", two 3-blocks);
//        M_i = σ_i⁻¹ Σ_j |v_ji| ρ_j with ρ_j = Σ_blocks ‖J_block,j‖; γ_i = min(1, N_i/M_i)·γ_max;
//        φ_i = ClampMaxAbs(σ_i⁻¹ α_i v_i, γ_i); Δq = ClampMaxAbs(Σ φ_i, γ_max).
//      Levenberg-Marquardt: Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e_w with λ = lm_error_damping·½‖e_w‖² +
//        lm_bias_damping (Sugihara's W_N = E·I + W̄_N): heavily damped far from the target,
//        Newton's step close to it (quadratic convergence). 6 x 6 Cholesky, no SVD.
//      DLS: Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e_w with a fixed λ (6 x 6 Cholesky).
//      Pseudo-inverse: Σ σ_i⁻¹ α_i v_i over σ_i ≥ pinv_threshold·σ_max (SVD as for SDLS).
//      The DLS-type steps are ClampMaxAbs'd to max_dls_step, the pseudo-inverse's to max_pinv_step
//      (ClampMaxAbs scales the whole vector, keeping direction; Buss's code: 45° and 5°).
//   4. q ← q + Δq, then projected onto the joint limits (counted in IkResult::limit_projections).
//
// Convergence: every component of the (unweighted) pose error of an active block below
// `tolerance` (x, y, z in m; the rotation vector's components in rad, the TRAC-IK/KDL criterion),
// with q within limits. Restarts: an attempt ends when the error has not improved by 1 % over
// `stall_iterations` iterations; with restarts left, q is redrawn uniformly from Rng(seed) within
// the limits and, for a revolute joint whose range exceeds one turn, within the turn centred on
// the range (every angle has a representative there, away from the limits). The result is the
// best configuration reached over all attempts. With restarts = 0 the solve is deterministic in
// q_seed alone. Neither solve_ik nor ik_step allocates: their buffers live in the caller's
// IkWorkspace (sized once for the model; one per thread). Arguments are validated once per call;
// the iterations run the unchecked FK and Jacobian (forward_kinematics_unchecked).
#pragma once

#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "motiongen/core/rng.hpp"
#include "motiongen/core/so3.hpp"
#include "motiongen/kinematics/forward_kinematics.hpp"
#include "motiongen/kinematics/jacobian.hpp"

namespace motiongen::kinematics {

enum class IkMethod { kSdls, kLevenbergMarquardt, kDls, kPseudoInverse };

inline const char* to_string(IkMethod m) {
  switch (m) {
    case IkMethod::kSdls: return "SDLS";
    case IkMethod::kLevenbergMarquardt: return "Levenberg-Marquardt";
    case IkMethod::kDls: return "DLS";
    case IkMethod::kPseudoInverse: return "pseudo-inverse";
  }
  return "unknown";
}

/// A pose target for a chain's tip, in the root frame. A block with weight 0 is inactive
/// (position-only or orientation-only targets).
template <class S = double>
struct IkTarget {
  Vector3<S> p = Vector3<S>::Zero();
  Matrix3<S> R = Matrix3<S>::Identity();
  S position_weight = S(1);
  S orientation_weight = S(1);

  static IkTarget from_pose(const Pose<S>& X) { return IkTarget{X.p, X.R, S(1), S(1)}; }
};

template <class S = double>
struct IkOptions {
  // Levenberg-Marquardt is the default: on the TRAC-IK protocol it needs ~15 iterations of ~0.8 us
  // per solve where SDLS needs ~70-90 of ~2.5 us (its 6 x 6 eigensolver), at the same or a better
  // solve rate (README). SDLS stays the paper's algorithm, one option away.
  IkMethod method = IkMethod::kLevenbergMarquardt;
  int max_iterations = 500;       // over all attempts
  double time_budget_s = 0.0;     // 0: none (tests use iteration budgets only)
  int restarts = 0;               // seeded random restarts after a stalled attempt
  std::uint64_t seed = 0;         // of the restart draws
  int stall_iterations = 5;       // an attempt stalls without 1 % improvement over this many iterations
                                  // (protocol, LM: 2/3/5/7 within 10 % of each other; SDLS: 5 beat 10/20/40)
  S tolerance = S(1e-5);          // per error component (m, rad)
  S gamma_max = S(M_PI / 4);      // SDLS: largest joint step, rad (Buss & Kim)
  S max_position_step = S(0.5);   // target clamping, m
  S max_rotation_step = S(1.0);   // target clamping, rad
  S lm_error_damping = S(0.1);    // LM: λ = lm_error_damping·½‖e_w‖² + lm_bias_damping
  S lm_bias_damping = S(1e-6);    //     (in J Jᵀ's units: m² per rad²)
  S dls_lambda = S(0.05);         // DLS damping (ad hoc, as DLS needs)
  S max_dls_step = S(M_PI / 4);   // largest joint step of LM and DLS, rad
  S pinv_threshold = S(0.01);     // relative singular value cut-off for the pseudo-inverse
  S max_pinv_step = S(5 * M_PI / 180);
};

enum class IkStatus { kConverged, kIterationBudget, kTimeBudget, kStalled };

inline const char* to_string(IkStatus s) {
  switch (s) {
    case IkStatus::kConverged: return "converged";
    case IkStatus::kIterationBudget: return "iteration budget reached";
    case IkStatus::kTimeBudget: return "time budget reached";
    case IkStatus::kStalled: return "stalled (no restarts left)";
  }
  return "unknown";
}

/// Scratch for solve_ik, ik_step and ik_step_direction, sized once for a model (one per thread):
/// what the solver writes while it runs, as Data is for FK. Any chain of that model can use it.
template <class S = double>
struct IkWorkspace {
  explicit IkWorkspace(const Model<S>& model)
      : J(Matrix6X<S>::Zero(6, model.nq())),
        V(MatrixX<S>::Zero(model.nq(), 6)),
        dq(VectorX<S>::Zero(model.nq())),
        phi(VectorX<S>::Zero(model.nq())),
        rho(VectorX<S>::Zero(model.nq())),
        q(VectorX<S>::Zero(model.nq())),
        lower(model.lower_limits()),
        upper(model.upper_limits()) {
    // The decompositions' status fields are uninitialized until a first compute(); run one so
    // that copying or moving a fresh workspace reads initialized state (see Data).
    eig.compute(Matrix6<S>::Identity());
    llt.compute(Matrix6<S>::Identity());
  }

  Matrix6X<S> J;  // weighted chain Jacobian in its first chain.size() columns
  MatrixX<S> V;   // right singular vectors (chain.size() x 6)
  VectorX<S> dq, phi, rho, q;
  VectorX<S> lower, upper;
  Eigen::SelfAdjointEigenSolver<Matrix6<S>> eig{6};
  Eigen::LLT<Matrix6<S>> llt{6};
};

/// What solve_ik reports (the scratch is IkWorkspace's).
template <class S = double>
struct IkResult {
  explicit IkResult(const Model<S>& model) : q(VectorX<S>::Zero(model.nq())) {}

  bool converged = false;
  IkStatus status = IkStatus::kIterationBudget;
  VectorX<S> q;                            // the best configuration reached (all of q)
  Vector6<S> error = Vector6<S>::Zero();   // pose_error(target, FK(q)), unweighted
  S position_error = S(0);                 // ‖e_p‖, m
  S rotation_error = S(0);                 // ‖e_R‖, rad
  int iterations = 0;                      // over all attempts
  int restarts_used = 0;
  int limit_projections = 0;               // joint values projected onto their limits
  bool iteration_budget_hit = false;
  bool time_budget_hit = false;

  void reset() {
    converged = false;
    status = IkStatus::kIterationBudget;
    error.setZero();
    position_error = rotation_error = S(0);
    iterations = restarts_used = limit_projections = 0;
    iteration_budget_hit = time_budget_hit = false;
  }
};

namespace detail {

template <class D>
void clamp_max_abs(Eigen::MatrixBase<D>& w, typename D::Scalar d) {
  const auto m = w.cwiseAbs().maxCoeff();
  if (m > d) w *= d / m;
}

template <class S>
Vector6<S> weighted_clamped_error(const Vector6<S>& e, const IkTarget<S>& t, const IkOptions<S>& o) {
  Vector6<S> ew;
  ew.template head<3>() = t.position_weight * e.template head<3>();
  ew.template tail<3>() = t.orientation_weight * e.template tail<3>();
  const S np = ew.template head<3>().norm(), nr = ew.template tail<3>().norm();
  const S cp = t.position_weight * o.max_position_step, cr = t.orientation_weight * o.max_rotation_step;
  if (np > cp && np > S(0)) ew.template head<3>() *= cp / np;
  if (nr > cr && nr > S(0)) ew.template tail<3>() *= cr / nr;
  return ew;
}

template <class S>
S max_active_error(const Vector6<S>& e, const IkTarget<S>& t) {
  S m = S(0);
  if (t.position_weight > S(0)) m = std::max(m, e.template head<3>().cwiseAbs().maxCoeff());
  if (t.orientation_weight > S(0)) m = std::max(m, e.template tail<3>().cwiseAbs().maxCoeff());
  return m;
}

template <class S>
S weighted_error_norm(const Vector6<S>& e, const IkTarget<S>& t) {
  return std::hypot(t.position_weight * e.template head<3>().norm(), t.orientation_weight * e.template tail<3>().norm());
}

template <class S>
void check_ik_arguments(const Model<S>& model, const Data<S>& data, const Chain& chain, const IkTarget<S>& target,
                        const IkOptions<S>& o, const IkWorkspace<S>& ws, const char* where) {
  check_data(model, data, where);
  check_size(static_cast<Eigen::Index>(chain.column_of.size()), model.nq(), where, ": chain (made for another model)");
  check_size(ws.dq.size(), model.nq(), where, ": workspace (made for another model)");
  // The workspace holds the limits it was made with: a workspace of another model with the same
  // nq (or of the model before a limit changed) would project onto the wrong limits.
  for (const int i : chain.q_indices) {
    const JointLimits<S>& l = model.limits(i);
    check(ws.lower(i) == l.lower && ws.upper(i) == l.upper, where,
          ": workspace (made for another model): its limits of joint '", model.joint_name(i), "' are [", ws.lower(i),
          ", ", ws.upper(i), "], the model's [", l.lower, ", ", l.upper, "]");
  }
  check_finite(target.p, where, ": target position");
  check_finite(target.R, where, ": target rotation");
  check(target.position_weight >= S(0) && target.orientation_weight >= S(0) &&
            target.position_weight + target.orientation_weight > S(0),
        where, ": target weights must be >= 0 and not both 0, got ", target.position_weight, " and ",
        target.orientation_weight);
  check((target.R * target.R.transpose() - Matrix3<S>::Identity()).norm() < S(1e-6) && target.R.determinant() > S(0), where,
        ": target rotation is not a rotation matrix");
  check(o.max_iterations >= 1, where, ": max_iterations must be >= 1, got ", o.max_iterations);
  check(o.restarts >= 0, where, ": restarts must be >= 0, got ", o.restarts);
  check(o.tolerance > S(0), where, ": tolerance must be positive, got ", o.tolerance);
  check(o.gamma_max > S(0) && o.max_position_step > S(0) && o.max_rotation_step > S(0) && o.max_dls_step > S(0) &&
            o.max_pinv_step > S(0),
        where, ": gamma_max and the step clamps must be positive");
  check(o.lm_error_damping >= S(0) && o.lm_bias_damping > S(0) && o.dls_lambda > S(0), where,
        ": lm_error_damping must be >= 0, lm_bias_damping and dls_lambda > 0");
  check(o.stall_iterations >= 1, where, ": stall_iterations must be >= 1, got ", o.stall_iterations);
  check(o.time_budget_s >= 0.0, where, ": time_budget_s must be >= 0, got ", o.time_budget_s);
}

// The step of o.method for the weighted error ew and the weighted Jacobian J (6 x n, held joints'
// columns zeroed) into dq (n).
template <class S, class DJ, class DQ>
void method_step(const Vector6<S>& ew, const Eigen::MatrixBase<DJ>& J, const IkOptions<S>& o, IkWorkspace<S>& ws,
                 Eigen::MatrixBase<DQ>& dq) {
  const auto n = J.cols();
  Matrix6<S> G;
  G.noalias() = J * J.transpose();
  if (o.method == IkMethod::kLevenbergMarquardt || o.method == IkMethod::kDls) {
    // Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e_w: the 6 x 6 system is SPD (λ > 0), Cholesky suffices.
    const S lambda = o.method == IkMethod::kDls ? o.dls_lambda * o.dls_lambda
                                                : o.lm_error_damping * S(0.5) * ew.squaredNorm() + o.lm_bias_damping;
    G.diagonal().array() += lambda;
    ws.llt.compute(G);
    dq.noalias() = J.transpose() * ws.llt.solve(ew);
    clamp_max_abs(dq, o.max_dls_step);
    return;
  }
  // SDLS and the pseudo-inverse: the singular system of J from J Jᵀ = U Σ² Uᵀ.
  ws.eig.compute(G);
  const Vector6<S>& lambda = ws.eig.eigenvalues();
  const S sigma_max = std::sqrt(std::max(lambda(5), S(0)));
  const S cutoff = std::sqrt(std::numeric_limits<S>::epsilon()) * sigma_max;
  dq.setZero();
  const bool sdls = o.method == IkMethod::kSdls;
  if (sdls)
    for (Eigen::Index j = 0; j < n; ++j) ws.rho(j) = J.col(j).template head<3>().norm() + J.col(j).template tail<3>().norm();
  for (int i = 0; i < 6; ++i) {
    const S sigma = std::sqrt(std::max(lambda(i), S(0)));
    if (!(sigma > cutoff) || sigma == S(0)) continue;
    if (!sdls && sigma < o.pinv_threshold * sigma_max) continue;
    const auto u = ws.eig.eigenvectors().col(i);
    auto v = ws.V.col(i).head(n);
    // Product, then scale: (Jᵀu)/σ as one expression evaluates Jᵀu into a heap temporary.
    v.noalias() = J.transpose() * u;
    v /= sigma;
    const S alpha = u.dot(ew);
    if (sdls) {
      // Buss & Kim: damp each singular direction by how far its joints move the end effectors.
      const S N = u.template head<3>().norm() + u.template tail<3>().norm();
      const S M = v.cwiseAbs().dot(ws.rho.head(n)) / sigma;
      const S gamma = std::min(S(1), N / M) * o.gamma_max;
      auto phi = ws.phi.head(n);
      phi = (alpha / sigma) * v;
      clamp_max_abs(phi, gamma);
      dq += phi;
    } else {
      dq += (alpha / sigma) * v;
    }
  }
  clamp_max_abs(dq, sdls ? o.gamma_max : o.max_pinv_step);
}

// One step at q (all of q; FK along the chain current, e its unweighted pose error): writes the
// joint step into ws.dq (chain columns). Joints on a limit whose step points out of it are held
// and the step recomputed without them (the file comment, step 2).
template <class S, class DQ>
void step_direction(const Model<S>& model, const Data<S>& data, const Chain& chain, const IkTarget<S>& target,
                    const Vector6<S>& e, const Eigen::MatrixBase<DQ>& q, const IkOptions<S>& o, IkWorkspace<S>& ws) {
  const int n = chain.size();
  const Vector6<S> ew = weighted_clamped_error(e, target, o);
  auto J = ws.J.leftCols(n);
  chain_jacobian_unchecked(model, data, chain, J);  // arguments validated by the entry point
  J.template topRows<3>() *= target.position_weight;
  J.template bottomRows<3>() *= target.orientation_weight;
  auto dq = ws.dq.head(n);
  method_step(ew, J, o, ws, dq);
  bool held = false;
  for (int k = 0; k < n; ++k) {
    const int i = chain.q_indices[static_cast<std::size_t>(k)];
    if ((q(i) <= ws.lower(i) && dq(k) < S(0)) || (q(i) >= ws.upper(i) && dq(k) > S(0))) {
      J.col(k).setZero();
      held = true;
    }
  }
  if (held) method_step(ew, J, o, ws, dq);
}

// q ← q + Δq on the chain's joints, projected onto the limits; returns the number projected.
template <class S, class DQ>
int apply_step(const Chain& chain, const IkWorkspace<S>& ws, Eigen::MatrixBase<DQ>& q) {
  int projected = 0;
  for (int k = 0; k < chain.size(); ++k) {
    const int i = chain.q_indices[static_cast<std::size_t>(k)];
    S v = q(i) + ws.dq(k);
    if (v < ws.lower(i)) v = ws.lower(i), ++projected;
    if (v > ws.upper(i)) v = ws.upper(i), ++projected;
    q(i) = v;
  }
  return projected;
}

// A restart's draw for the chain's joints: uniform within the limits; for a revolute joint whose
// range exceeds one turn (or is unbounded), within the turn centred on the range (on the UR5e's
// ±2π joints this cut the protocol's mean iterations from 21 to 15); an unbounded side of a
// prismatic joint is replaced by ±π.
template <class S>
void draw_restart(const Model<S>& model, const Chain& chain, Rng& rng, IkWorkspace<S>& ws) {
  for (int k = 0; k < chain.size(); ++k) {
    const int i = chain.q_indices[static_cast<std::size_t>(k)];
    S lo = ws.lower(i), hi = ws.upper(i);
    if (model.joint_type(i) != JointType::kPrismatic) {
      const S c = std::isfinite(lo) && std::isfinite(hi) ? S(0.5) * (lo + hi) : S(0);
      lo = std::max(lo, c - S(M_PI));
      hi = std::min(hi, c + S(M_PI));
    } else {
      if (!std::isfinite(lo)) lo = S(-M_PI);
      if (!std::isfinite(hi)) hi = S(M_PI);
    }
    ws.q(i) = static_cast<S>(rng.uniform(lo, hi));
  }
}

}  // namespace detail

/// One iteration's step at q (all of q): FK along the chain must be current (ik_step computes
/// it). Writes the step into ws.dq (chain columns; other joints 0) and returns the unweighted pose
/// error before the step.
template <class S, class DQ>
Vector6<S> ik_step_direction(const Model<S>& model, const Data<S>& data, const Chain& chain, const IkTarget<S>& target,
                             const Eigen::MatrixBase<DQ>& q, const IkOptions<S>& o, IkWorkspace<S>& ws) {
  detail::check_ik_arguments(model, data, chain, target, o, ws, "ik_step_direction");
  check_size(q.size(), model.nq(), "ik_step_direction: q");
  const Pose<S>& X = data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
  const Vector6<S> e = pose_error(target.p, target.R, X.p, X.R);
  ws.dq.setZero();
  detail::step_direction(model, data, chain, target, e, q, o, ws);
  return e;
}

/// One IK iteration of options.method from q (all of q, updated in place): FK along the chain,
/// the step, the joint limit projection. Returns the number of joints projected onto a limit.
/// Allocation-free.
template <class S, class DQ>
int ik_step(const Model<S>& model, Data<S>& data, const Chain& chain, const IkTarget<S>& target,
            const Eigen::MatrixBase<DQ>& q_io, const IkOptions<S>& options, IkWorkspace<S>& ws) {
  auto& q = const_cast<Eigen::MatrixBase<DQ>&>(q_io);
  detail::check_ik_arguments(model, data, chain, target, options, ws, "ik_step");
  check_size(q.size(), model.nq(), "ik_step: q");
  forward_kinematics(model, data, q, chain);
  const Pose<S>& X = data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
  ws.dq.setZero();
  detail::step_direction(model, data, chain, target, pose_error(target.p, target.R, X.p, X.R), q, options, ws);
  return detail::apply_step(chain, ws, q);
}

/// Solves for the chain's tip reaching `target` by options.method, starting from q_seed (all of q;
/// joints outside the chain are kept), writing into `result` and using `ws` as scratch. See the
/// file comment for the methods, convergence, restarts and budgets. Allocation-free.
template <class S, class DQ>
void solve_ik(const Model<S>& model, Data<S>& data, const Chain& chain, const IkTarget<S>& target,
              const Eigen::MatrixBase<DQ>& q_seed, const IkOptions<S>& options, IkWorkspace<S>& ws,
              IkResult<S>& result) {
  detail::check_ik_arguments(model, data, chain, target, options, ws, "solve_ik");
  check_size(q_seed.size(), model.nq(), "solve_ik: q_seed");
  check_size(result.q.size(), model.nq(), "solve_ik: result.q (made for another model)");
  ws.q = q_seed;
  check_finite(ws.q, "solve_ik: q_seed");
  for (int k = 0; k < chain.size(); ++k) {
    const int i = chain.q_indices[static_cast<std::size_t>(k)];
    check(ws.q(i) >= ws.lower(i) && ws.q(i) <= ws.upper(i), "solve_ik: seed of joint '", model.joint_name(i), "' (",
          ws.q(i), ") is outside its limits [", ws.lower(i), ", ", ws.upper(i), "]");
  }
  const auto t0 = std::chrono::steady_clock::now();
  Rng rng(options.seed);
  result.reset();
  result.q = ws.q;
  S best = std::numeric_limits<S>::infinity();
  S attempt_best = best;
  int attempt_best_iter = 0, attempt_iter = 0;
  ws.dq.setZero();
  for (int it = 0;; ++it) {
    // Validated above; ws.q stays finite and sized (steps are finite, projections keep it so).
    forward_kinematics_unchecked(model, data, ws.q, chain);
    const Pose<S>& X = data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
    const Vector6<S> e = pose_error(target.p, target.R, X.p, X.R);
    const S norm = detail::weighted_error_norm(e, target);
    // The best configuration over all attempts is the answer.
    if (norm < best) {
      best = norm;
      result.q = ws.q;
      result.error = e;
    }
    if (detail::max_active_error(e, target) < options.tolerance) {
      result.converged = true;
      result.status = IkStatus::kConverged;
      break;
    }
    if (it >= options.max_iterations) {
      result.iteration_budget_hit = true;
      result.status = IkStatus::kIterationBudget;
      break;
    }
    if (options.time_budget_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > options.time_budget_s) {
      result.time_budget_hit = true;
      result.status = IkStatus::kTimeBudget;
      break;
    }
    // Stall: no 1 % improvement over stall_iterations; restart from a seeded random draw.
    if (norm < S(0.99) * attempt_best) {
      attempt_best = norm;
      attempt_best_iter = attempt_iter;
    }
    if (attempt_iter - attempt_best_iter >= options.stall_iterations) {
      if (result.restarts_used >= options.restarts) {
        result.status = IkStatus::kStalled;
        break;
      }
      ++result.restarts_used;
      detail::draw_restart(model, chain, rng, ws);
      attempt_best = std::numeric_limits<S>::infinity();
      attempt_iter = attempt_best_iter = 0;
      ++result.iterations;
      continue;
    }
    detail::step_direction(model, data, chain, target, e, ws.q, options, ws);
    result.limit_projections += detail::apply_step(chain, ws, ws.q);
    ++result.iterations;
    ++attempt_iter;
  }
  result.position_error = result.error.template head<3>().norm();
  result.rotation_error = result.error.template tail<3>().norm();
}

}  // namespace motiongen::kinematics
