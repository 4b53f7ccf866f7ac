// Initial trajectories for STOMP (thesis ch. 4.3.1: "a common naïve initial trajectory is the
// linear interpolation between the given start and goal configurations"): the straight line in
// joint space (stomp.hpp: straight_line), or the straight line in Cartesian space, each arm's tip
// moving on the segment between its start and goal poses (rotation along the geodesic), solved by
// IK keyframe by keyframe, each solve seeded with the previous keyframe's answer so the arm stays
// on one branch. A keyframe whose IK does not converge keeps the joint-space line's values for
// that arm and is counted: the optimizer starts from it anyway, and the count says how much of
// the Cartesian line was reached.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "motiongen/core/error.hpp"
#include "motiongen/core/so3.hpp"
#include "motiongen/kinematics/chain.hpp"
#include "motiongen/kinematics/forward_kinematics.hpp"
#include "motiongen/kinematics/ik.hpp"
#include "motiongen/kinematics/model.hpp"

namespace motiongen::planning {

struct CartesianLine {
  Eigen::MatrixXd Q;           // dof × (N + 2): start, keyframes, goal
  Index ik_failures = 0;       // (keyframe, arm) solves that did not converge
  Index ik_solves = 0;
};

/// The Cartesian straight line for every chain (arm) of `chains`, N keyframes between the fixed
/// start and goal. Joints in no chain follow the joint-space line. orientation_weight 0 makes
/// the targets position-only (an arm with fewer than six joints).
inline CartesianLine cartesian_line(const kinematics::Model<double>& model, const std::vector<kinematics::Chain>& chains,
                                    const Eigen::VectorXd& start, const Eigen::VectorXd& goal, int keyframes,
                                    const kinematics::IkOptions<double>& ik_options = {},
                                    double orientation_weight = 1.0) {
  check(keyframes >= 1, "cartesian_line: keyframes must be at least 1, got ", keyframes);
  check_size(start.size(), model.nq(), "cartesian_line: start");
  check_size(goal.size(), model.nq(), "cartesian_line: goal");
  check_finite(start, "cartesian_line: start");
  check_finite(goal, "cartesian_line: goal");
  check(!chains.empty(), "cartesian_line: no chains (arms) given");
  CartesianLine out;
  const Index n = keyframes;
  out.Q.resize(model.nq(), n + 2);
  for (Index i = 0; i < n + 2; ++i) out.Q.col(i) = start + (goal - start) * (static_cast<double>(i) / static_cast<double>(n + 1));
  kinematics::Data<double> data(model);
  kinematics::IkWorkspace<double> ws(model);
  kinematics::IkResult<double> result(model);
  for (const auto& chain : chains) {
    kinematics::forward_kinematics(model, data, start);
    const Pose<double> Xa = data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
    kinematics::forward_kinematics(model, data, goal);
    const Pose<double> Xb = data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
    const Eigen::Vector3d w = so3_log(Eigen::Matrix3d(Xb.R * Xa.R.transpose()));
    Eigen::VectorXd seed = start;
    for (Index i = 1; i <= n; ++i) {
      const double s = static_cast<double>(i) / static_cast<double>(n + 1);
      kinematics::IkTarget<double> target;
      target.p = Xa.p + s * (Xb.p - Xa.p);
      target.R = so3_exp(Eigen::Vector3d(s * w)) * Xa.R;
      target.orientation_weight = orientation_weight;
      // Seed: the previous keyframe's joints for this arm, the joint line elsewhere.
      Eigen::VectorXd q_seed = out.Q.col(i);
      for (int k = 0; k < chain.size(); ++k) {
        const int j = chain.q_indices[static_cast<std::size_t>(k)];
        q_seed(j) = seed(j);
      }
      kinematics::solve_ik(model, data, chain, target, q_seed, ik_options, ws, result);
      ++out.ik_solves;
      if (!result.converged) {
        ++out.ik_failures;
        continue;
      }
      for (int k = 0; k < chain.size(); ++k) {
        const int j = chain.q_indices[static_cast<std::size_t>(k)];
        out.Q(j, i) = result.q(j);
        seed(j) = result.q(j);
      }
    }
  }
  return out;
}

}  // namespace motiongen::planning
