// Parameters of the simulated flexible-joint Baxter arm (left arm, joints s0 s1 e0 e1 w0 w1 w2),
// the stand-in for the real robot of thesis ch. 2 and 3. The rigid links come from Rethink's URDF
// (examples/models/baxter/); Rethink publishes none of the values below, so every one is CHOSEN
// to reproduce the thesis's baseline tracking figures with the inverse-dynamics controller on
// functional trajectories (tracking/functional_trajectories.hpp, baxter.limits' 1 rad/s²). What
// carries which figure:
//   - the shoulder yaw's low gain (kp 22 N·m/rad on ~3 kg·m²) and its uncompensated motor
//     friction: its error, the largest (table 3.1), the end-effector error and the extra time;
//   - the other joints' friction over their gains: their errors; the gains of s1, e0, e1 (well
//     below their springs' stiffness) how much an unknown payload costs (table 2.3);
//   - the velocity error is NOT matched: the simulated arm's is a quarter of the thesis's (it
//     oscillates less than the real one); velocity_noise (0.005 rad/s) adds about a third of it.
// Measured with these values (tests/sim/slow_calibration.cpp, examples/tracking), 100
// trajectories at 1.0 rad/s against the thesis: joint position error 6.59e-2 rad per point
// (6.90), per joint 3.28 0.76 1.01 0.51 0.36 0.35 0.32 (table 3.1: 2.75 1.13 1.07 0.66 0.51
// 0.38 0.35), velocity 8.51e-2 rad/s (32.55), end effector 2.14 cm (2.98), extra time 0.80 s
// (0.75); the position controller 17.95e-2 rad (15.7); payloads 0.25 / 0.5 / 1.1 kg: 6.86 /
// 7.37 / 10.03 (7.37 / 8.01 / 10.83, 20 trajectories); 0.6 / 0.8 rad/s: 6.07 / 6.40.
#pragma once

#include "motiongen/sim/flexible_joint_arm.hpp"

namespace motiongen::sim {

inline FlexibleJointParams baxter_flexible_joint_params() {
  FlexibleJointParams p;
  p.stiffness.resize(7);
  p.stiffness << 150, 800, 300, 600, 250, 250, 250;  // N·m/rad; a soft shoulder yaw
  p.spring_damping.resize(7);
  p.spring_damping << 0.5, 0.5, 0.25, 0.25, 0.05, 0.05, 0.01;  // light, stable at 1 ms
  p.motor_inertia.resize(7);
  p.motor_inertia << 0.5, 0.5, 0.5, 0.5, 0.125, 0.125, 0.125;  // kg·m² (rotor x gear ratio²)
  p.motor_viscous.resize(7);
  p.motor_viscous << 1.0, 2.3, 2.3, 2.1, 0.1, 0.1, 0.1;  // N·m·s/rad, uncompensated
  p.motor_coulomb.resize(7);
  p.motor_coulomb << 0.5, 1.1, 1.1, 1.0, 0.05, 0.05, 0.05;  // N·m
  p.kp.resize(7);
  p.kp << 22, 230, 150, 300, 25, 30, 35;  // N·m/rad, each below its spring (link-side PD needs kp < K)
  p.kd = 0.03 * p.kp;                      // on the motor velocity (collocated damping)
  p.internal_mass_scale.resize(7);
  p.internal_mass_scale << 1.08, 0.93, 1.05, 0.95, 1.1, 0.9, 1.05;  // the vendor model's mass errors
  p.encoder_noise = 1e-4;    // rad
  p.velocity_noise = 0.005;  // rad/s
  p.latency_s = 0.002;       // s
  p.step_s = 1e-3;
  p.dt_s = 0.05;  // the thesis's 20 Hz
  p.controller = InnerController::kInverseDynamics;
  return p;
}

}  // namespace motiongen::sim
