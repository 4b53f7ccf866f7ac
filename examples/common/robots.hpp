// The example robots: where each model's files are, which arms (chains) it has, and an
// independent kinematic reference where one is published (Baxter's modified DH table, from
// examples/models/baxter/README.md). Later issues add Centauro and UR5e + SIH here.
#pragma once

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "motiongen/core/pose.hpp"
#include "motiongen/kinematics/limits_file.hpp"
#include "motiongen/kinematics/urdf.hpp"

namespace motiongen::examples {

struct ArmSpec {
  std::string name, base, tip;
  std::string mount;  // link the reference table starts from
  // Pose of the tip in the mount frame from the arm's own joint values, computed without the
  // URDF (null when no independent reference is published).
  std::function<Pose<double>(const Eigen::VectorXd&)> reference;
};

struct RobotSpec {
  std::string name;  // as in tables and summary.json
  std::filesystem::path urdf, limits;
  std::vector<ArmSpec> arms;
};

/// Modified (Craig) DH link transform: RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
inline Pose<double> craig_dh(double a, double alpha, double d, double theta) {
  Pose<double> X;
  const double ca = std::cos(alpha), sa = std::sin(alpha), ct = std::cos(theta), st = std::sin(theta);
  X.R << ct, -st, 0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca;
  X.p << a, -sa * d, ca * d;
  return X;
}

/// Baxter arm, mount -> hand: frame 0 is the arm mount shifted by (0.055695, 0, 0.011038), then
/// the verified modified DH table (examples/models/baxter/README.md).
inline Pose<double> baxter_dh_hand(const Eigen::VectorXd& q) {
  constexpr double kPi = 3.14159265358979323846;
  Pose<double> X;
  X.p << 0.055695, 0, 0.011038;
  const double a[7] = {0, 0.069, 0, 0.069, 0, 0.010, 0};
  const double alpha[7] = {0, -kPi / 2, kPi / 2, -kPi / 2, kPi / 2, -kPi / 2, kPi / 2};
  const double d[7] = {0.27035, 0, 0.36442, 0, 0.37429, 0, 0.229525};
  const double offset[7] = {0, kPi / 2, 0, 0, 0, 0, 0};
  for (int i = 0; i < 7; ++i) X = X * craig_dh(a[i], alpha[i], d[i], q(i) + offset[i]);
  return X;
}

inline std::vector<RobotSpec> example_robots(const std::filesystem::path& models_dir) {
  std::vector<RobotSpec> robots;
  robots.push_back({"Baxter",
                    models_dir / "baxter" / "baxter.urdf",
                    models_dir / "baxter" / "baxter.limits",
                    {{"left", "base", "left_hand", "left_arm_mount", baxter_dh_hand},
                     {"right", "base", "right_hand", "right_arm_mount", baxter_dh_hand}}});
  return robots;
}

inline kinematics::Model<double> load_robot(const RobotSpec& spec) {
  auto model = kinematics::load_urdf_file(spec.urdf);
  if (!spec.limits.empty()) model = kinematics::with_acceleration_limits(model, spec.limits);
  return model;
}

}  // namespace motiongen::examples
