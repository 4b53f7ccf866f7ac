// Parameters of the simulated flexible-joint Baxter arm (left arm, joints s0 s1 e0 e1 w0 w1 w2),
// the stand-in for the real robot of thesis ch. 2 and 3. The rigid links come from Rethink's URDF
// (examples/models/baxter/); nothing below is published by Rethink, so every value is chosen to
// reproduce the thesis's tracking figures with the inverse-dynamics controller and is marked as
// such. Calibration status (tests/sim, examples/tracking): PRELIMINARY. On 20 functional
// trajectories at 1.0 rad/s the average cumulative joint position error per point is within the
// ±30 % band of table 2.1's 6.9e-2 rad, and the position controller is 2-3x worse (thesis:
// 0.157 against 0.069 rad); the per-joint split (table 3.1: the shoulder yaw carrying 2.75e-2),
// the velocity error (32.6e-2 rad/s) and the end-effector error (3 cm) are not matched yet.
#pragma once

#include "motiongen/sim/flexible_joint_arm.hpp"

namespace motiongen::sim {

inline FlexibleJointParams baxter_flexible_joint_params() {
  FlexibleJointParams p;
  p.stiffness.resize(7);
  // Chosen: soft shoulder yaw (the thesis's largest error), stiffer pitch and elbow; SEAs of
  // this class are a few hundred N·m/rad.
  p.stiffness << 150, 800, 300, 500, 250, 250, 250;
  p.spring_damping.resize(7);
  p.spring_damping << 0.5, 0.5, 0.25, 0.25, 0.05, 0.05, 0.01;  // chosen; light, stable at 1 ms
  p.motor_inertia.resize(7);
  p.motor_inertia << 0.5, 0.5, 0.5, 0.5, 0.125, 0.125, 0.125;  // chosen (rotor x gear ratio²)
  p.motor_viscous.resize(7);
  p.motor_viscous << 1.0, 1.0, 1.0, 1.0, 0.2, 0.2, 0.2;  // chosen, uncompensated by the controller
  p.motor_coulomb.resize(7);
  p.motor_coulomb << 0.5, 0.5, 0.5, 0.5, 0.1, 0.1, 0.1;
  p.kp.resize(7);
  p.kp << 120, 120, 120, 120, 40, 40, 40;  // below each stiffness (link-side PD needs kp < K)
  p.kd = 0.03 * p.kp;                     // on the motor velocity (collocated damping)
  p.internal_mass_scale.resize(7);
  p.internal_mass_scale << 1.08, 0.93, 1.05, 0.95, 1.1, 0.9, 1.05;  // the vendor model's mass errors
  p.encoder_noise = 1e-4;   // rad, chosen
  p.velocity_noise = 1e-3;  // rad/s, chosen
  p.latency_s = 0.01;       // s, chosen
  p.step_s = 1e-3;
  p.dt_s = 0.05;  // the thesis's 20 Hz
  p.controller = InnerController::kInverseDynamics;
  return p;
}

}  // namespace motiongen::sim
