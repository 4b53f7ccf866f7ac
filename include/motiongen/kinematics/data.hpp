// kinematics::Data<S>: every buffer the kinematics algorithms write, sized once from a Model.
//
// After forward_kinematics(model, data, q): X_W_link[i] is the pose of link i in the world (root)
// frame, X_W_frame[f] that of frame f, and axis_W[i] the world direction of link i's joint axis.
// One Data per thread; algorithms allocate nothing once it exists.
#pragma once

#include <vector>

#include <Eigen/Cholesky>

#include "motiongen/kinematics/model.hpp"

namespace motiongen::kinematics {

template <class S = double>
struct Data {
  explicit Data(const Model<S>& model)
      : nq(model.nq()),
        X_W_link(static_cast<std::size_t>(model.num_links())),
        X_W_frame(static_cast<std::size_t>(model.num_frames())),
        axis_W(static_cast<std::size_t>(model.num_links()), Vector3<S>::Zero()),
        joint_value(static_cast<std::size_t>(model.num_links()), S(0)),
        q(VectorX<S>::Zero(model.nq())),
        J(Matrix6X<S>::Zero(6, model.nq())),
        omega(static_cast<std::size_t>(model.num_links())),
        vel(static_cast<std::size_t>(model.num_links())),
        alpha(static_cast<std::size_t>(model.num_links())),
        acc(static_cast<std::size_t>(model.num_links())),
        force(static_cast<std::size_t>(model.num_links())),
        moment(static_cast<std::size_t>(model.num_links())),
        I_spatial(static_cast<std::size_t>(model.num_links())),
        I_articulated(static_cast<std::size_t>(model.num_links())),
        V(static_cast<std::size_t>(model.num_links())),
        A(static_cast<std::size_t>(model.num_links())),
        bias(static_cast<std::size_t>(model.num_links())),
        p_articulated(static_cast<std::size_t>(model.num_links())),
        S_motion(static_cast<std::size_t>(model.num_links())),
        U(static_cast<std::size_t>(model.num_links())),
        D(static_cast<std::size_t>(model.num_links()), S(0)),
        u(static_cast<std::size_t>(model.num_links()), S(0)),
        M(MatrixX<S>::Zero(model.nq(), model.nq())),
        tau_work(VectorX<S>::Zero(model.nq())),
        qd_work(VectorX<S>::Zero(model.nq())),
        qdd_work(VectorX<S>::Zero(model.nq())),
        llt(model.nq()) {
    // A sized but never computed LLT leaves its status enum uninitialized, so copying or moving a
    // fresh Data (a std::vector<Data> growing, say) would read it (UBSan: invalid enum load).
    // Factor the identity once, so every copy is of initialized state.
    llt.compute(MatrixX<S>::Identity(model.nq(), model.nq()));
  }

  int nq;                               // the model's nq, to catch a Data built for another model
  std::vector<Pose<S>> X_W_link;        // per link
  std::vector<Pose<S>> X_W_frame;       // per frame
  std::vector<Vector3<S>> axis_W;       // per link: joint axis in world axes
  std::vector<S> joint_value;           // per link: multiplier*q + offset (0 for fixed)
  VectorX<S> q;                         // the configuration of the last forward_kinematics call
  Matrix6X<S> J;                        // scratch for Jacobians over all of q

  // ---- dynamics (dynamics.hpp); world-aligned, at each link's origin unless noted ----------
  std::vector<Vector3<S>> omega, vel, alpha, acc;  // angular/linear velocity and acceleration
  std::vector<Vector3<S>> force, moment;           // RNEA: wrench transmitted to the link (moment about its origin)
  std::vector<Matrix6<S>> I_spatial;               // spatial inertia, Plücker world coordinates at the world origin
  std::vector<Matrix6<S>> I_articulated;           // ABA articulated inertia / CRBA composite inertia
  std::vector<Vector6<S>> V, A, bias, p_articulated, S_motion, U;  // spatial [angular; linear]
  std::vector<S> D, u;
  MatrixX<S> M;                                    // joint-space mass matrix (crba)
  VectorX<S> tau_work, qd_work, qdd_work;
  Eigen::LLT<MatrixX<S>> llt;                      // forward dynamics of models with mimic joints
};

/// Throws unless `data` was made for `model` (same sizes).
template <class S>
void check_data(const Model<S>& model, const Data<S>& data, const char* where) {
  check(data.nq == model.nq() && static_cast<int>(data.X_W_link.size()) == model.num_links() &&
            static_cast<int>(data.X_W_frame.size()) == model.num_frames(),
        where, ": Data was made for another model (nq ", data.nq, ", ", data.X_W_link.size(), " links, ",
        data.X_W_frame.size(), " frames) than model '", model.name(), "' (nq ", model.nq(), ", ",
        model.num_links(), " links, ", model.num_frames(), " frames)");
}

}  // namespace motiongen::kinematics
