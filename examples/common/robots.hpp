// The example robots: where each model's files are, which arms (chains) it has, and an
// independent kinematic reference where one is published (Baxter's modified DH table and UR's
// standard DH table for the UR5e, from the models' READMEs; Centauro publishes none).
#pragma once

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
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
  std::vector<std::pair<std::string, double>> locked;  // joints fixed in the planning model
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

/// Standard DH link transform: RotZ(theta) TransZ(d) TransX(a) RotX(alpha).
inline Pose<double> standard_dh(double a, double alpha, double d, double theta) {
  Pose<double> X;
  const double ca = std::cos(alpha), sa = std::sin(alpha), ct = std::cos(theta), st = std::sin(theta);
  X.R << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
  X.p << a * ct, a * st, d;
  return X;
}

/// UR5e, DH frame 0 (= link base_link_inertia) -> tool0, from UR's published DH parameters
/// (examples/models/ur5e_sih/README.md).
inline Pose<double> ur5e_dh_tool0(const Eigen::VectorXd& q) {
  constexpr double kPi = 3.14159265358979323846;
  const double a[6] = {0, -0.425, -0.3922, 0, 0, 0};
  const double d[6] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  const double alpha[6] = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  Pose<double> X;
  for (int i = 0; i < 6; ++i) X = X * standard_dh(a[i], alpha[i], d[i], q(i));
  return X;
}

inline std::vector<RobotSpec> example_robots(const std::filesystem::path& models_dir) {
  std::vector<RobotSpec> robots;
  robots.push_back({"Baxter",
                    models_dir / "baxter" / "baxter.urdf",
                    models_dir / "baxter" / "baxter.limits",
                    {{"left", "base", "left_hand", "left_arm_mount", baxter_dh_hand},
                     {"right", "base", "right_hand", "right_arm_mount", baxter_dh_hand}},
                    {}});
  // The planning model of the thesis (ch. 4.5.1) holds the torso still.
  robots.push_back({"Centauro",
                    models_dir / "centauro" / "centauro.urdf",
                    models_dir / "centauro" / "centauro.limits",
                    {{"left", "torso_2", "arm1_7", "torso_2", nullptr}, {"right", "torso_2", "arm2_7", "torso_2", nullptr}},
                    {{"torso_yaw", 0.0}}});
  robots.push_back({"UR5e",
                    models_dir / "ur5e_sih" / "ur5e_sih.urdf",
                    models_dir / "ur5e_sih" / "ur5e_sih.limits",
                    {{"arm", "base_link", "tool0", "base_link_inertia", ur5e_dh_tool0}},
                    {}});
  return robots;
}

inline kinematics::Model<double> load_robot(const RobotSpec& spec) {
  auto model = kinematics::load_urdf_file(spec.urdf);
  if (!spec.limits.empty()) model = kinematics::with_acceleration_limits(model, spec.limits);
  if (!spec.locked.empty()) model = kinematics::ModelBuilder<double>(model).lock_joints(spec.locked).build();
  return model;
}

}  // namespace motiongen::examples
