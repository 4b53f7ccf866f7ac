// kinematics::Data<S>: every buffer the kinematics algorithms write, sized once from a Model.
//
// After forward_kinematics(model, data, q): X_W_link[i] is the pose of link i in the world (root)
// frame, X_W_frame[f] that of frame f, and axis_W[i] the world direction of link i's joint axis.
// One Data per thread; algorithms allocate nothing once it exists.
#pragma once

#include <vector>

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
        J(Matrix6X<S>::Zero(6, model.nq())) {}

  int nq;                               // the model's nq, to catch a Data built for another model
  std::vector<Pose<S>> X_W_link;        // per link
  std::vector<Pose<S>> X_W_frame;       // per frame
  std::vector<Vector3<S>> axis_W;       // per link: joint axis in world axes
  std::vector<S> joint_value;           // per link: multiplier*q + offset (0 for fixed)
  VectorX<S> q;                         // the configuration of the last forward_kinematics call
  Matrix6X<S> J;                        // scratch for Jacobians over all of q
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
