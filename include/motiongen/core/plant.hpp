// Plant: the seam between the tracking methods and whatever executes joint references.
//
// Thesis ch. 2 and 3 treat the robot with its vendor controller as a black box that, once per
// control period (dt = 0.05 s, 20 Hz), takes a joint position and velocity reference and reports
// the observed joint state (Fig. 2.2, sec. 2.4, 3.4). The simulated flexible-joint arm (sim/), a
// learned coarse simulator (sec. 3.4.6) and a user's real robot driver satisfy one concept, so the
// dataset collection, the SRCP environment and the metrics run unchanged on any of them.
#pragma once

#include <concepts>

#include "motiongen/core/error.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen {

/// What a plant reports after each control period, in caller-owned buffers of size dof(): the
/// plant writes into them and never resizes them, so a control loop allocates nothing.
struct PlantObservation {
  double t = 0.0;      // seconds since the last reset(); the time the state below was measured
  Eigen::VectorXd q;   // joint positions, rad
  Eigen::VectorXd qd;  // joint velocities, rad/s (as the driver reports them; not differentiated)
  Eigen::VectorXd effort;   // joint torques, N m, when the plant measures them
  bool has_effort = false;  // false: `effort` is untouched and meaningless

  PlantObservation() = default;
  explicit PlantObservation(Index dof) { resize(dof); }

  void resize(Index dof) {
    check(dof >= 1, "PlantObservation: dof must be at least 1, got ", dof);
    q = Eigen::VectorXd::Zero(dof);
    qd = Eigen::VectorXd::Zero(dof);
    effort = Eigen::VectorXd::Zero(dof);
    has_effort = false;
  }
  /// Throws unless every buffer has size dof (called by plants at their entry points).
  void check_dof(Index dof) const {
    check_size(q.size(), dof, "PlantObservation: q");
    check_size(qd.size(), dof, "PlantObservation: qd");
    check_size(effort.size(), dof, "PlantObservation: effort");
  }
};

/// How a plant receives joint vectors: any contiguous double column (an Eigen::VectorXd, a
/// column of a dof x T reference matrix, a segment) binds without a copy. A plant that takes
/// `const Eigen::VectorXd&` instead still satisfies the concept, but then every call with a
/// column converts it into a temporary vector: an allocation per control step.
using PlantVector = Eigen::Ref<const Eigen::VectorXd>;

/// A joint-reference-tracking system stepped at a fixed period.
template <class P>
concept Plant = requires(P& plant, const P& const_plant, Rng& rng, const PlantVector& q0,
                         const PlantVector& q_ref, const PlantVector& qd_ref, PlantObservation& observed) {
  // Number of joints: the size of q0, q_ref, qd_ref and of every buffer in the observation.
  { const_plant.dof() } -> std::convertible_to<Index>;
  // Control period in seconds: each command() advances the plant's time by exactly dt().
  { const_plant.dt() } -> std::convertible_to<double>;
  // Starts an episode at rest at q0 (t = 0) and writes the state it actually starts from into
  // `observed` (a randomized simulator or a real robot that settled near q0 is not exactly at
  // q0). Any randomness (initial perturbation, noise, randomized parameters) is drawn from rng
  // only, so the same seed gives the same episode; a real robot moves to q0 and waits until it
  // has settled. (DESIGN.md lists reset(rng, q0); the observation is added so that the first
  // state is known before the first command.)
  { plant.reset(rng, q0, observed) };
  // Sends the reference (q_ref in rad, qd_ref in rad/s) for the next period, lets it act for
  // dt(), and writes the state measured at the end of the period into `observed`. Throws
  // motiongen::Error on wrong sizes or non-finite references; must not resize `observed`.
  { plant.command(q_ref, qd_ref, observed) };
};

}  // namespace motiongen
