// Rigid-body dynamics of kinematic trees: inverse dynamics (RNEA), the joint-space mass matrix
// (CRBA), forward dynamics (ABA, or CRBA + Cholesky for models with mimic joints), gravity
// torques, energies. Featherstone, "Rigid Body Dynamics Algorithms" (2008), ch. 5–7.
//
// Everything is expressed in world-aligned axes, so no per-link frame change is needed between
// parent and child: RNEA works with 3-vectors at each link's origin (ω, v, α, a; force and moment
// about the origin), CRBA and ABA with 6-D spatial vectors in Plücker coordinates at the world
// origin (motion [ω; v_O], force [n_O; f]), where composite inertias simply add.
//
// Joint terms (per joint, applied with the mimic multiplier m of the joint to its driver q_k):
//   τ_k += m·(armature·q̈_j + damping·q̇_j + coulomb·sign(q̇_j)),  q̇_j = m·q̇_k, q̈_j = m·q̈_k,
// with sign(0) = 0. External wrenches are one 6-vector per link, [f; n] in world axes with the
// moment about the link's origin; they act on the link, so τ = RNEA(q, q̇, q̈) − Σ J_iᵀ w_i.
// All functions run forward_kinematics themselves and allocate nothing once Data exists.
//
// Armature is optional (DynamicsOptions::armature, default on): with it off, crba gives the
// rigid-link mass matrix M(q) and armature_diagonal(model) the motor inertia B separately, as a
// flexible-joint (series-elastic) model needs: M(q)q̈ + h = K(θ − q), B θ̈ + K(θ − q) = τ_m, with
// K from Model::joint_stiffness() (Spong 1987). Every function validates its arguments; the
// `_unchecked` variants (rnea_unchecked, crba_unchecked, aba_unchecked) skip that for inner loops
// whose caller validated once (asserted in debug builds, see core/error.hpp).
#pragma once

#include <cmath>
#include <type_traits>
#include <vector>

#include "motiongen/kinematics/forward_kinematics.hpp"

namespace motiongen::kinematics {

template <class S>
using LinkWrenches = std::vector<Vector6<S>>;

/// Choices shared by the dynamics algorithms.
struct DynamicsOptions {
  // Add each joint's armature (rotor inertia reflected to the joint) to M's diagonal, RNEA's τ,
  // ABA's D and the kinetic energy. Off: the rigid-link dynamics alone (the motor inertia is
  // armature_diagonal(model), for a flexible-joint model that integrates the motors separately).
  bool armature = true;
};

namespace detail {

template <class S>
inline S sign0(S x) {
  return x > S(0) ? S(1) : (x < S(0) ? S(-1) : S(0));
}

template <class S>
void check_wrenches(const Model<S>& model, const std::type_identity_t<LinkWrenches<S>>* f_ext, const char* where) {
  if (f_ext == nullptr) return;
  check(static_cast<int>(f_ext->size()) == model.num_links(), where, ": expected one external wrench per link (",
        model.num_links(), "), got ", f_ext->size());
  for (std::size_t i = 0; i < f_ext->size(); ++i)
    check((*f_ext)[i].allFinite(), where, ": external wrench on link '", model.link_name(static_cast<int>(i)),
          "' is not finite");
}

// Copies q and qd into data.q and data.qd_work and checks them: sizes before the copy, finiteness
// of what was copied (an expression argument is evaluated once).
template <class S, class DQ, class DQD>
void check_q_qd(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DQD>& qd,
                const char* where) {
  check_data(model, data, where);
  check_size(q.size(), model.nq(), where, ": q");
  check_size(qd.size(), model.nq(), where, ": qd");
  data.q = q;
  data.qd_work = qd;
  check_finite(data.q, where, ": q");
  check_finite(data.qd_work, where, ": qd");
}

// check_q_qd, and qdd into data.qdd_work likewise.
template <class S, class DQ, class DQD, class DQDD>
void check_state(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DQD>& qd,
                 const Eigen::MatrixBase<DQDD>& qdd, const char* where) {
  check_size(qdd.size(), model.nq(), where, ": qdd");
  check_q_qd(model, data, q, qd, where);
  data.qdd_work = qdd;
  check_finite(data.qdd_work, where, ": qdd");
}

// The debug-build counterpart of check_state for the unchecked variants.
template <class S, class DQ, class DQD, class DQDD>
void assert_state([[maybe_unused]] const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                  const Eigen::MatrixBase<DQD>& qd, const Eigen::MatrixBase<DQDD>& qdd, [[maybe_unused]] const char* where) {
  MOTIONGEN_ASSERT(data.nq == model.nq() && static_cast<int>(data.X_W_link.size()) == model.num_links(), where,
                   ": Data made for another model");
  MOTIONGEN_ASSERT(q.size() == model.nq() && qd.size() == model.nq() && qdd.size() == model.nq(), where,
                   ": q, qd or qdd has the wrong size");
  data.q = q;
  data.qd_work = qd;
  data.qdd_work = qdd;
  MOTIONGEN_ASSERT(data.q.allFinite() && data.qd_work.allFinite() && data.qdd_work.allFinite(), where,
                   ": q, qd or qdd is not finite");
}

// RNEA forward pass at data.q, data.qd_work, data.qdd_work: FK, then each link's ω, v (of its
// origin), α and a, with the base accelerating at −gravity.
template <class S>
void rnea_forward_pass(const Model<S>& model, Data<S>& data, const std::type_identity_t<Vector3<S>>& gravity) {
  fk_sweep(model, data);
  const int n = model.num_links();
  const KinematicStep<S>* st = model.steps().data();
  data.omega[0].setZero();
  data.vel[0].setZero();
  data.alpha[0].setZero();
  data.acc[0] = -gravity;  // the base accelerates upwards: gravity acts on every link
  for (int i = 1; i < n; ++i) {
    const int p = st[i].parent;
    const Vector3<S>& wp = data.omega[p];
    const Vector3<S> r = data.X_W_link[i].p - data.X_W_link[p].p;
    data.omega[i] = wp;
    data.vel[i] = data.vel[p] + wp.cross(r);
    data.alpha[i] = data.alpha[p];
    data.acc[i] = data.acc[p] + data.alpha[p].cross(r) + wp.cross(wp.cross(r));
    if (st[i].q_index < 0) continue;
    const S qd_j = st[i].multiplier * data.qd_work(st[i].q_index);
    const S qdd_j = st[i].multiplier * data.qdd_work(st[i].q_index);
    const Vector3<S>& s = data.axis_W[i];
    if (st[i].prismatic) {
      data.vel[i] += s * qd_j;
      data.acc[i] += s * qdd_j + S(2) * qd_j * wp.cross(s);
    } else {
      data.omega[i] += s * qd_j;
      data.alpha[i] += s * qdd_j + qd_j * wp.cross(s);
    }
  }
}

// RNEA at data.q, data.qd_work, data.qdd_work into tau (size nq); joint terms (damping,
// friction, and armature when `armature`) when `joint_terms`. Arguments already validated.
template <class S, class DT>
void rnea_core(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DT>& tau_out,
               const std::type_identity_t<LinkWrenches<S>>* f_ext, bool joint_terms, bool armature,
               const std::type_identity_t<Vector3<S>>& gravity) {
  auto& tau = const_cast<Eigen::MatrixBase<DT>&>(tau_out);
  rnea_forward_pass(model, data, gravity);
  const int n = model.num_links();
  const KinematicStep<S>* st = model.steps().data();
  // Wrench each link needs (about its origin), minus what acts on it from outside.
  for (int i = 0; i < n; ++i) {
    const Inertia<S>& in = model.inertia(i);
    const Matrix3<S>& R = data.X_W_link[i].R;
    const Vector3<S> rc = R * in.com;
    const Vector3<S>& w = data.omega[i];
    const Vector3<S> a_c = data.acc[i] + data.alpha[i].cross(rc) + w.cross(w.cross(rc));
    const Vector3<S> f = in.mass * a_c;
    data.force[i] = f;
    // Rotational terms in link axes (three matrix-vector products instead of forming R Ic Rᵀ).
    const Vector3<S> w_b = R.transpose() * w, alpha_b = R.transpose() * data.alpha[i];
    const Vector3<S> n_b = in.inertia * alpha_b + w_b.cross(in.inertia * w_b);
    data.moment[i] = R * n_b + rc.cross(f);
    if (f_ext != nullptr) {
      data.force[i] -= (*f_ext)[static_cast<std::size_t>(i)].template head<3>();
      data.moment[i] -= (*f_ext)[static_cast<std::size_t>(i)].template tail<3>();
    }
  }
  tau.setZero();
  for (int i = n - 1; i >= 1; --i) {
    const int p = st[i].parent;
    if (st[i].q_index >= 0) {
      const Vector3<S>& s = data.axis_W[i];
      const S m = st[i].multiplier;
      S t = st[i].prismatic ? s.dot(data.force[i]) : s.dot(data.moment[i]);
      if (joint_terms) {
        const auto& dyn = model.joint(i).dynamics;
        const S qd_j = m * data.qd_work(st[i].q_index), qdd_j = m * data.qdd_work(st[i].q_index);
        if (armature) t += dyn.armature * qdd_j;
        t += dyn.damping * qd_j + dyn.friction * sign0(qd_j);
      }
      tau(st[i].q_index) += m * t;
    }
    data.moment[p] += data.moment[i] + (data.X_W_link[i].p - data.X_W_link[p].p).cross(data.force[i]);
    data.force[p] += data.force[i];
  }
}

template <class S>
Matrix3<S> skew3(const Vector3<S>& v) {
  Matrix3<S> m;
  m << S(0), -v.z(), v.y(), v.z(), S(0), -v.x(), -v.y(), v.x(), S(0);
  return m;
}

// Spatial motion cross product V ×m X, with V = [ω; v], X = [x_ω; x_v].
template <class S>
Vector6<S> cross_motion(const Vector6<S>& V, const Vector6<S>& X) {
  Vector6<S> out;
  out.template head<3>() = V.template head<3>().cross(X.template head<3>());
  out.template tail<3>() =
      V.template tail<3>().cross(X.template head<3>()) + V.template head<3>().cross(X.template tail<3>());
  return out;
}

// Spatial force cross product V ×* F, with F = [n; f].
template <class S>
Vector6<S> cross_force(const Vector6<S>& V, const Vector6<S>& F) {
  Vector6<S> out;
  out.template head<3>() =
      V.template head<3>().cross(F.template head<3>()) + V.template tail<3>().cross(F.template tail<3>());
  out.template tail<3>() = V.template head<3>().cross(F.template tail<3>());
  return out;
}

// Spatial inertias and motion subspaces in Plücker world coordinates (after FK).
template <class S>
void spatial_setup(const Model<S>& model, Data<S>& data) {
  const int n = model.num_links();
  const KinematicStep<S>* st = model.steps().data();
  for (int i = 0; i < n; ++i) {
    const Inertia<S>& in = model.inertia(i);
    const Matrix3<S>& R = data.X_W_link[i].R;
    const Vector3<S> c = data.X_W_link[i].p + R * in.com;
    const Matrix3<S> C = skew3(c);
    Matrix6<S>& I = data.I_spatial[i];
    I.template topLeftCorner<3, 3>() = R * in.inertia * R.transpose() - in.mass * C * C;
    I.template topRightCorner<3, 3>() = in.mass * C;
    I.template bottomLeftCorner<3, 3>() = -in.mass * C;
    I.template bottomRightCorner<3, 3>() = in.mass * Matrix3<S>::Identity();
    Vector6<S>& Sm = data.S_motion[i];
    if (i == 0 || st[i].q_index < 0) {
      Sm.setZero();
    } else if (st[i].prismatic) {
      Sm << Vector3<S>::Zero(), data.axis_W[i];
    } else {
      Sm << data.axis_W[i], data.X_W_link[i].p.cross(data.axis_W[i]);
    }
  }
}

// CRBA at data.q into data.M (armature on the diagonal when `armature`, added last so that
// the two choices differ by exactly that term).
template <class S>
void crba_core(const Model<S>& model, Data<S>& data, bool armature) {
  fk_sweep(model, data);
  spatial_setup(model, data);
  const int n = model.num_links();
  const KinematicStep<S>* st = model.steps().data();
  MatrixX<S>& M = data.M;
  for (int i = 0; i < n; ++i) data.I_articulated[i] = data.I_spatial[i];
  for (int i = n - 1; i >= 1; --i) data.I_articulated[st[i].parent] += data.I_articulated[i];
  M.setZero();
  for (int k = n - 1; k >= 1; --k) {
    if (st[k].q_index < 0) continue;
    const Vector6<S> F = data.I_articulated[k] * data.S_motion[k];
    const int b = st[k].q_index;
    const S mk = st[k].multiplier;
    for (int j = k; j >= 1; j = st[j].parent) {
      if (st[j].q_index < 0) continue;
      const int a = st[j].q_index;
      const S v = st[j].multiplier * mk * data.S_motion[j].dot(F);
      M(a, b) += v;
      if (j != k) M(b, a) += v;
    }
  }
  if (armature)
    for (int k = 1; k < n; ++k)
      if (st[k].q_index >= 0)
        M(st[k].q_index, st[k].q_index) += st[k].multiplier * st[k].multiplier * model.joint(k).dynamics.armature;
}

// ABA at data.q, data.qd_work, data.tau_work into qdd. Arguments already validated.
template <class S, class DA>
void aba_core(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DA>& qdd_out,
              const std::type_identity_t<LinkWrenches<S>>* f_ext, bool armature) {
  auto& qdd = const_cast<Eigen::MatrixBase<DA>&>(qdd_out);
  fk_sweep(model, data);
  spatial_setup(model, data);
  const int n = model.num_links();
  const KinematicStep<S>* st = model.steps().data();
  // Pass 1: velocities, velocity-product accelerations, bias forces.
  data.V[0].setZero();
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      const S qd_i = st[i].q_index >= 0 ? data.qd_work(st[i].q_index) : S(0);
      const Vector6<S> vJ = data.S_motion[i] * qd_i;
      data.V[i] = data.V[st[i].parent] + vJ;
      data.bias[i] = cross_motion(data.V[i], vJ);
    } else {
      data.bias[0].setZero();
    }
    data.I_articulated[i] = data.I_spatial[i];
    data.p_articulated[i] = cross_force(data.V[i], Vector6<S>(data.I_spatial[i] * data.V[i]));
    if (f_ext != nullptr) {
      const Vector6<S>& w = (*f_ext)[static_cast<std::size_t>(i)];
      // [f; n about the link origin] -> [n about the world origin; f]
      const Vector3<S> n_O = w.template tail<3>() + data.X_W_link[i].p.cross(w.template head<3>());
      // Segment by segment: GCC 12 misreads a comma initializer of two 3-vectors here as a
      // 4-wide load past the first one (-Warray-bounds).
      data.p_articulated[i].template head<3>() -= n_O;
      data.p_articulated[i].template tail<3>() -= w.template head<3>();
    }
  }
  // Pass 2: articulated inertias, leaves to root.
  for (int i = n - 1; i >= 1; --i) {
    const int p = st[i].parent;
    if (st[i].q_index >= 0) {
      const int k = st[i].q_index;
      const auto& dyn = model.joint(i).dynamics;
      const S qd_i = data.qd_work(k);
      data.U[i] = data.I_articulated[i] * data.S_motion[i];
      data.D[i] = data.S_motion[i].dot(data.U[i]) + (armature ? dyn.armature : S(0));
      data.u[i] = data.tau_work(k) - dyn.damping * qd_i - dyn.friction * sign0(qd_i) -
                  data.S_motion[i].dot(data.p_articulated[i]);
      const Matrix6<S> Ia = data.I_articulated[i] - data.U[i] * data.U[i].transpose() / data.D[i];
      data.I_articulated[p] += Ia;
      data.p_articulated[p] += data.p_articulated[i] + Ia * data.bias[i] + data.U[i] * (data.u[i] / data.D[i]);
    } else {
      data.I_articulated[p] += data.I_articulated[i];
      data.p_articulated[p] += data.p_articulated[i] + data.I_articulated[i] * data.bias[i];
    }
  }
  // Pass 3: accelerations, root to leaves (the base accelerates upwards to model gravity).
  data.A[0] << Vector3<S>::Zero(), -model.gravity();
  for (int i = 1; i < n; ++i) {
    const Vector6<S> a = data.A[st[i].parent] + data.bias[i];
    if (st[i].q_index >= 0) {
      const S qdd_i = (data.u[i] - data.U[i].dot(a)) / data.D[i];
      qdd(st[i].q_index) = qdd_i;
      data.A[i] = a + data.S_motion[i] * qdd_i;
    } else {
      data.A[i] = a;
    }
  }
}

}  // namespace detail

/// Inverse dynamics τ = M(q)q̈ + C(q, q̇)q̇ + g(q) + joint terms − Σ J_iᵀ f_ext,i (see the file
/// comment). q, qd, qdd and tau have size nq.
template <class S, class DQ, class DQD, class DQDD, class DT>
void rnea(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DQD>& qd,
          const Eigen::MatrixBase<DQDD>& qdd, const Eigen::MatrixBase<DT>& tau,
          const std::type_identity_t<LinkWrenches<S>>* f_ext = nullptr, const DynamicsOptions& options = {}) {
  check_size(tau.size(), model.nq(), "rnea: tau");
  detail::check_wrenches(model, f_ext, "rnea");
  detail::check_state(model, data, q, qd, qdd, "rnea");
  detail::rnea_core(model, data, tau, f_ext, true, options.armature, model.gravity());
}

/// rnea without the argument checks, for inner loops whose caller validated sizes, finiteness
/// and the wrenches once (asserted in debug builds). Identical results.
template <class S, class DQ, class DQD, class DQDD, class DT>
void rnea_unchecked(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                    const Eigen::MatrixBase<DQD>& qd, const Eigen::MatrixBase<DQDD>& qdd,
                    const Eigen::MatrixBase<DT>& tau, const std::type_identity_t<LinkWrenches<S>>* f_ext = nullptr,
                    const DynamicsOptions& options = {}) {
  MOTIONGEN_ASSERT(tau.size() == model.nq(), "rnea_unchecked: tau has size ", tau.size());
  detail::assert_state(model, data, q, qd, qdd, "rnea_unchecked");
  detail::rnea_core(model, data, tau, f_ext, true, options.armature, model.gravity());
}

/// Gravity torques g(q) (no joint terms).
template <class S, class DQ, class DT>
void gravity_torques(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                     const Eigen::MatrixBase<DT>& tau) {
  check_size(tau.size(), model.nq(), "gravity_torques: tau");
  check_data(model, data, "gravity_torques");
  check_size(q.size(), model.nq(), "gravity_torques: q");
  data.q = q;
  check_finite(data.q, "gravity_torques: q");
  data.qd_work.setZero();
  data.qdd_work.setZero();
  detail::rnea_core(model, data, tau, nullptr, false, false, model.gravity());
}

/// C(q, q̇)q̇ + g(q) + damping and friction torques (RNEA with q̈ = 0).
template <class S, class DQ, class DQD, class DT>
void nonlinear_effects(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                       const Eigen::MatrixBase<DQD>& qd, const Eigen::MatrixBase<DT>& tau,
                       const std::type_identity_t<LinkWrenches<S>>* f_ext = nullptr) {
  check_size(tau.size(), model.nq(), "nonlinear_effects: tau");
  detail::check_wrenches(model, f_ext, "nonlinear_effects");
  detail::check_q_qd(model, data, q, qd, "nonlinear_effects");
  data.qdd_work.setZero();
  detail::rnea_core(model, data, tau, f_ext, true, true, model.gravity());
}

/// Joint-space mass matrix M(q) (nq x nq, symmetric) by the composite rigid body algorithm;
/// mimic joints fold in as M = Σ m_j m_k S_jᵀ I^c S_k. With options.armature (the default) each
/// joint's m²·armature is on the diagonal; without it, M is the rigid-link mass matrix and
/// armature_diagonal(model) the motor inertia apart. Also left in data.M.
template <class S, class DQ, class DM>
void crba(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DM>& M_out,
          const DynamicsOptions& options = {}) {
  auto& M = const_cast<Eigen::MatrixBase<DM>&>(M_out);
  check_shape(M.rows(), M.cols(), model.nq(), model.nq(), "crba: M");
  check_data(model, data, "crba");
  check_size(q.size(), model.nq(), "crba: q");
  data.q = q;
  check_finite(data.q, "crba: q");
  detail::crba_core(model, data, options.armature);
  M = data.M;
}

/// crba without the argument checks (asserted in debug builds). Identical results.
template <class S, class DQ, class DM>
void crba_unchecked(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                    const Eigen::MatrixBase<DM>& M_out, const DynamicsOptions& options = {}) {
  auto& M = const_cast<Eigen::MatrixBase<DM>&>(M_out);
  MOTIONGEN_ASSERT(M.rows() == model.nq() && M.cols() == model.nq(), "crba_unchecked: M is ", M.rows(), "x", M.cols());
  detail::assert_fk_arguments(model, data, q);
  data.q = q;
  detail::crba_core(model, data, options.armature);
  M = data.M;
}

/// What crba adds to M's diagonal for armature: entry k is Σ m_j² armature_j over the joints j
/// that q_k drives (its own, and its mimics'), i.e. the motor inertia B of a flexible-joint model.
template <class S>
VectorX<S> armature_diagonal(const Model<S>& model) {
  VectorX<S> B = VectorX<S>::Zero(model.nq());
  for (int k = 1; k < model.num_links(); ++k) {
    const KinematicStep<S>& st = model.steps()[static_cast<std::size_t>(k)];
    if (st.q_index >= 0) B(st.q_index) += st.multiplier * st.multiplier * model.joint(k).dynamics.armature;
  }
  return B;
}

/// Forward dynamics by the articulated-body algorithm: q̈ from τ (joint terms subtracted first).
/// Needs a model without mimic joints (their coupling breaks ABA's recursion); forward_dynamics()
/// handles both kinds.
template <class S, class DQ, class DQD, class DT, class DA>
void aba(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DQD>& qd,
         const Eigen::MatrixBase<DT>& tau, const Eigen::MatrixBase<DA>& qdd,
         const std::type_identity_t<LinkWrenches<S>>* f_ext = nullptr, const DynamicsOptions& options = {}) {
  check(!model.has_mimic_joints(), "aba: model '", model.name(),
        "' has mimic joints, which the articulated-body recursion cannot couple; use forward_dynamics()");
  check_size(tau.size(), model.nq(), "aba: tau");
  check_size(qdd.size(), model.nq(), "aba: qdd");
  detail::check_wrenches(model, f_ext, "aba");
  detail::check_q_qd(model, data, q, qd, "aba");
  data.tau_work = tau;
  check_finite(data.tau_work, "aba: tau");
  detail::aba_core(model, data, qdd, f_ext, options.armature);
}

/// aba without the argument checks (asserted in debug builds). Identical results.
template <class S, class DQ, class DQD, class DT, class DA>
void aba_unchecked(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                   const Eigen::MatrixBase<DQD>& qd, const Eigen::MatrixBase<DT>& tau,
                   const Eigen::MatrixBase<DA>& qdd, const std::type_identity_t<LinkWrenches<S>>* f_ext = nullptr,
                   const DynamicsOptions& options = {}) {
  MOTIONGEN_ASSERT(!model.has_mimic_joints(), "aba_unchecked: model has mimic joints");
  MOTIONGEN_ASSERT(qdd.size() == model.nq(), "aba_unchecked: qdd has size ", qdd.size());
  detail::assert_state(model, data, q, qd, tau, "aba_unchecked");
  data.tau_work = data.qdd_work;
  detail::aba_core(model, data, qdd, f_ext, options.armature);
}

/// Forward dynamics for any model: ABA without mimic joints, otherwise q̈ = M⁻¹(τ − h) with M
/// from CRBA and h from RNEA (Cholesky in data.llt, preallocated).
template <class S, class DQ, class DQD, class DT, class DA>
void forward_dynamics(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                      const Eigen::MatrixBase<DQD>& qd, const Eigen::MatrixBase<DT>& tau,
                      const Eigen::MatrixBase<DA>& qdd_out, const std::type_identity_t<LinkWrenches<S>>* f_ext = nullptr,
                      const DynamicsOptions& options = {}) {
  if (!model.has_mimic_joints()) {
    aba(model, data, q, qd, tau, qdd_out, f_ext, options);
    return;
  }
  auto& qdd = const_cast<Eigen::MatrixBase<DA>&>(qdd_out);
  check_size(tau.size(), model.nq(), "forward_dynamics: tau");
  check_size(qdd.size(), model.nq(), "forward_dynamics: qdd");
  check_finite(tau, "forward_dynamics: tau");
  detail::check_wrenches(model, f_ext, "forward_dynamics");
  detail::check_q_qd(model, data, q, qd, "forward_dynamics");
  data.qdd_work.setZero();
  detail::rnea_core(model, data, qdd, f_ext, true, options.armature, model.gravity());  // h into qdd, as scratch
  data.qdd_work = tau - qdd;                                                           // τ − h
  detail::crba_core(model, data, options.armature);
  data.llt.compute(data.M);
  check(data.llt.info() == Eigen::Success, "forward_dynamics: mass matrix of model '", model.name(),
        "' is not positive definite (a moving joint with no mass beyond it?)");
  qdd = data.llt.solve(data.qdd_work);
}

/// Kinetic energy ½ Σ (m|v_c|² + ωᵀ I_c ω) + ½ Σ armature q̇_j² (the last term with
/// options.armature), from link velocities (not from M).
template <class S, class DQ, class DQD>
S kinetic_energy(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DQD>& qd,
                 const DynamicsOptions& options = {}) {
  detail::check_q_qd(model, data, q, qd, "kinetic_energy");
  data.qdd_work.setZero();
  detail::rnea_forward_pass(model, data, Vector3<S>::Zero());
  S T = S(0);
  const KinematicStep<S>* st = model.steps().data();
  for (int i = 1; i < model.num_links(); ++i) {
    const Inertia<S>& in = model.inertia(i);
    const Matrix3<S>& R = data.X_W_link[i].R;
    const Vector3<S> rc = R * in.com;
    const Vector3<S> v_c = data.vel[i] + data.omega[i].cross(rc);
    T += S(0.5) * (in.mass * v_c.squaredNorm() + data.omega[i].dot(R * in.inertia * R.transpose() * data.omega[i]));
    if (options.armature && st[i].q_index >= 0) {
      const S qd_j = st[i].multiplier * data.qd_work(st[i].q_index);
      T += S(0.5) * model.joint(i).dynamics.armature * qd_j * qd_j;
    }
  }
  return T;
}

/// Potential energy −Σ m gᵀ c (zero at the root's height).
template <class S, class DQ>
S potential_energy(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q) {
  forward_kinematics(model, data, q);
  S U = S(0);
  for (int i = 0; i < model.num_links(); ++i) {
    const Inertia<S>& in = model.inertia(i);
    U -= in.mass * model.gravity().dot(data.X_W_link[i] * in.com);
  }
  return U;
}

/// RNEA over many configurations at once (columns of Q, Qd, Qdd -> columns of Tau), e.g. the
/// planner's torque cost over a rollout. Validates the whole batch once, then runs
/// rnea_unchecked per column.
template <class S, class DQ, class DQD, class DQDD, class DT>
void rnea_batch(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<DQ>& Q, const Eigen::MatrixBase<DQD>& Qd,
                const Eigen::MatrixBase<DQDD>& Qdd, const Eigen::MatrixBase<DT>& Tau_out,
                const DynamicsOptions& options = {}) {
  auto& Tau = const_cast<Eigen::MatrixBase<DT>&>(Tau_out);
  check_data(model, data, "rnea_batch");
  check_shape(Q.rows(), Q.cols(), model.nq(), Q.cols(), "rnea_batch: Q");
  check_shape(Qd.rows(), Qd.cols(), model.nq(), Q.cols(), "rnea_batch: Qd");
  check_shape(Qdd.rows(), Qdd.cols(), model.nq(), Q.cols(), "rnea_batch: Qdd");
  check_shape(Tau.rows(), Tau.cols(), model.nq(), Q.cols(), "rnea_batch: Tau");
  check_finite(Q, "rnea_batch: Q");
  check_finite(Qd, "rnea_batch: Qd");
  check_finite(Qdd, "rnea_batch: Qdd");
  for (Eigen::Index k = 0; k < Q.cols(); ++k)
    rnea_unchecked(model, data, Q.col(k), Qd.col(k), Qdd.col(k), Tau.col(k), nullptr, options);
}

}  // namespace motiongen::kinematics
