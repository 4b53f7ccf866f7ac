// Simulation: the base MuJoCo environments are built on (issue 15, "The MuJoCo bridge"). It steps
// the physics at the model's timestep under a control period (frame skip), with optional PD joint
// control, reads contacts and sensors into caller-owned buffers, and turns a diverged simulation
// into a flag instead of a NaN state. A task (inverted_pendulum.hpp, the pre-grasp scene of
// thesis ch. 5) owns one and adds its observation, reward and episode logic; nothing here is
// virtual.
//
// Divergence. MuJoCo 2.2.2 checks qpos, qvel and qacc in every step (mj_checkPos/Vel/Acc); a
// NaN, an infinity or a magnitude above mjMAXVAL = 1e10 raises mjWARN_BADQPOS / BADQVEL /
// BADQACC, and the engine then resets mjData to the model's reference state and goes on: the state
// is finite again, but it is not a continuation of the episode (measured: a 1e-9 kg body under a
// 1e12 gear motor comes back at qpos = 0 with warning[mjWARN_BADQACC].number = 1). So after every
// physics step the counters of those warnings (cleared at the start of each control period) and
// the finiteness of qpos and qvel are checked; a hit ends the control period early and reports
// StepStatus::diverged; the next step() throws until reset(). A MuJoCo error inside a step (its
// stack overflowing, say) is a motiongen::Error naming the time, and also needs a reset.
//
// Contact overflow (mjWARN_CONTACTFULL, mjWARN_CNSTRFULL: 2.2.2 has fixed-size contact and
// constraint buffers and drops what does not fit) is counted in StepStatus, not an episode end.
//
// Allocation: step(), the PD law and the readouts allocate nothing (tests/mujoco).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"
#include "motiongen/sim/mujoco/model.hpp"

namespace motiongen::sim::mujoco {

using Vector = Eigen::Ref<const Eigen::VectorXd>;
using VectorOut = Eigen::Ref<Eigen::VectorXd>;

/// What one control period did.
struct StepStatus {
  bool diverged = false;
  /// The MuJoCo warning that flagged the divergence (mjWARN_BADQACC, ...), or -1 if it was a
  /// non-finite qpos or qvel entry that MuJoCo had not flagged yet.
  int warning = -1;
  /// MuJoCo's index for that warning (the dof), or the qpos/qvel entry.
  int index = -1;
  /// Physics steps taken (frame_skip, fewer when the period ended on a divergence).
  int physics_steps = 0;
  /// Times MuJoCo dropped contacts or constraints that did not fit its buffers in this period.
  int contact_overflows = 0;
  /// Simulation time at the end of the period, s.
  double time = 0.0;

  /// A sentence for logs ("ok", "MuJoCo flagged bad qacc (Nan, Inf or huge)", ...).
  [[nodiscard]] const char* reason() const {
    if (!diverged) return "ok";
    switch (warning) {
      case mjWARN_BADQPOS: return "MuJoCo flagged a bad qpos (NaN, Inf or above 1e10) and reset the state";
      case mjWARN_BADQVEL: return "MuJoCo flagged a bad qvel (NaN, Inf or above 1e10) and reset the state";
      case mjWARN_BADQACC: return "MuJoCo flagged a bad qacc (NaN, Inf or above 1e10) and reset the state";
      case mjWARN_INERTIA: return "MuJoCo flagged a (near) singular inertia matrix";
      default: return "qpos or qvel is not finite";
    }
  }
};

/// Per-contact readout into caller-owned storage sized once (capacity). `count` entries are
/// written; `total` is how many contacts MuJoCo has, so a buffer too small is visible, never
/// silent.
struct ContactBuffer {
  Eigen::VectorXi geom1, geom2;   // geom ids (Model::geom_id)
  Eigen::VectorXd distance;       // m; negative: penetration
  Eigen::VectorXd normal_force;   // N, along the contact normal (mj_contactForce, first entry)
  Eigen::Matrix3Xd position;      // world frame, midpoint between the geoms
  Eigen::Matrix3Xd normal;        // world frame, the contact frame's first axis (geom1 → geom2)
  int count = 0;
  int total = 0;

  explicit ContactBuffer(int capacity = 0) { resize(capacity); }
  void resize(int capacity) {
    check(capacity >= 0, "mujoco::ContactBuffer: negative capacity ", capacity);
    geom1.setZero(capacity);
    geom2.setZero(capacity);
    distance.setZero(capacity);
    normal_force.setZero(capacity);
    position.setZero(3, capacity);
    normal.setZero(3, capacity);
    count = total = 0;
  }
  [[nodiscard]] int capacity() const { return static_cast<int>(geom1.size()); }
};

/// Owns one mjData on a shared, read-only Model and steps it under a control period.
class Simulation {
 public:
  /// `control_dt` must be a whole multiple of the model's timestep (frame_skip = control_dt /
  /// timestep, within 1e-9 relative); 0 means one physics step per control period.
  explicit Simulation(std::shared_ptr<const Model> model, double control_dt = 0.0)
      : model_(std::move(model)), data_(checked_model(model_)) {
    const double h = model_->timestep();
    check_positive(h, "mujoco::Simulation: the model's timestep");
    if (control_dt == 0.0) control_dt = h;
    check_positive(control_dt, "mujoco::Simulation: control_dt");
    const double ratio = control_dt / h;
    const double whole = std::round(ratio);
    check(whole >= 1.0 && std::abs(ratio - whole) <= 1e-9 * whole, "mujoco::Simulation(", model_->source(),
          "): control_dt = ", control_dt, " s is not a whole multiple of the model's timestep ", h, " s (ratio ", ratio,
          ")");
    check(whole <= 1e6, "mujoco::Simulation: control_dt / timestep = ", whole, " physics steps per control period");
    frame_skip_ = static_cast<int>(whole);
    control_dt_ = control_dt;
    reset();
  }

  Simulation(Simulation&&) noexcept = default;
  Simulation& operator=(Simulation&&) noexcept = default;

  [[nodiscard]] const Model& model() const { return *model_; }
  [[nodiscard]] const std::shared_ptr<const Model>& shared_model() const { return model_; }
  [[nodiscard]] const mjModel* m() const { return model_->get(); }
  /// The data, for reads and for writes MuJoCo defines between steps (ctrl, qfrc_applied, ...).
  [[nodiscard]] mjData* d() { return data_.get(); }
  [[nodiscard]] const mjData* d() const { return data_.get(); }
  [[nodiscard]] double timestep() const { return model_->timestep(); }
  [[nodiscard]] double control_dt() const { return control_dt_; }
  [[nodiscard]] int frame_skip() const { return frame_skip_; }
  /// True after a divergence or a MuJoCo error in a step, until reset().
  [[nodiscard]] bool needs_reset() const { return needs_reset_; }
  [[nodiscard]] const StepStatus& last_status() const { return status_; }

  /// The model's reference state (mj_resetData), then mj_forward. Clears the divergence flag and
  /// the control, keeps the PD gains and targets.
  void reset() {
    const mjModel* m = model_->get();
    mjData* d = data_.get();
    auto call = [&] {
      mj_resetData(m, d);
      mj_forward(m, d);
    };
    detail::checked(call, "mujoco::Simulation::reset (", model_->source(), ")");
    needs_reset_ = false;
    status_ = StepStatus{};
  }

  /// Sets qpos and qvel (sizes nq and nv, finite) and runs mj_forward.
  void set_state(const Vector& qpos, const Vector& qvel) {
    const mjModel* m = model_->get();
    mjData* d = data_.get();
    check_size(qpos.size(), m->nq, "mujoco::Simulation::set_state: qpos");
    check_size(qvel.size(), m->nv, "mujoco::Simulation::set_state: qvel");
    check_finite(qpos, "mujoco::Simulation::set_state: qpos");
    check_finite(qvel, "mujoco::Simulation::set_state: qvel");
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = qpos[i];
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = qvel[i];
    auto call = [&] { mj_forward(m, d); };
    detail::checked(call, "mujoco::Simulation::set_state (", model_->source(), ")");
  }

  /// Writes the control vector (size nu, finite, and inside ctrlrange for every actuator with
  /// ctrllimited): out-of-range values are an Error, not clipped as MuJoCo would clip them.
  void set_ctrl(const Vector& ctrl) {
    const mjModel* m = model_->get();
    check_size(ctrl.size(), m->nu, "mujoco::Simulation::set_ctrl: ctrl");
    for (int i = 0; i < m->nu; ++i) {
      check(std::isfinite(ctrl[i]), "mujoco::Simulation::set_ctrl: ctrl[", i, "] is not finite (", ctrl[i], ")");
      if (m->actuator_ctrllimited[i] != 0) {
        const double lo = m->actuator_ctrlrange[2 * i], hi = m->actuator_ctrlrange[2 * i + 1];
        if (!(ctrl[i] >= lo && ctrl[i] <= hi))  // the name only on failure: a passing call allocates nothing
          fail("mujoco::Simulation::set_ctrl: ctrl[", i, "] = ", ctrl[i], " (actuator '",
               name_or_index(mjOBJ_ACTUATOR, i), "') is outside its ctrlrange [", lo, ", ", hi, "]");
      }
    }
    mjData* d = data_.get();
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = ctrl[i];
  }

  // ---- PD joint control -------------------------------------------------------------------
  // Each PD entry drives one actuator that transmits to a hinge or slide joint, towards a target
  // position and velocity, recomputed before every physics step (so at the physics rate, not the
  // control rate):
  //   a motor (fixed gain, no bias): force = kp (q* − q) + kd (q̇* − q̇), ctrl = force / (gain·gear);
  //   a position servo (MuJoCo's <position>: bias −kp·q): ctrl = q*, MuJoCo applies its own kp
  //     (2.2.2's <position> has no derivative term; add joint damping for one).
  // A ctrl outside ctrlrange (ctrllimited actuators) is saturated to it, as a real drive
  // saturates; each saturation is counted (pd_saturations()). PD entries overwrite their
  // actuators' ctrl; set_ctrl() still sets the others.

  /// Adds a PD loop on a motor actuator; returns its index in the target vectors.
  int add_pd(int actuator, double kp, double kd) {
    const PdEntry e = make_pd_entry(actuator, false);
    check(std::isfinite(kp) && kp >= 0.0 && std::isfinite(kd) && kd >= 0.0, "mujoco::Simulation::add_pd('",
          name_or_index(mjOBJ_ACTUATOR, actuator), "'): gains must be finite and non-negative, got kp = ", kp,
          ", kd = ", kd);
    PdEntry entry = e;
    entry.kp = kp;
    entry.kd = kd;
    return push_pd(entry);
  }
  /// Adds a position-servo actuator (its target is written to ctrl); returns its index.
  int add_servo(int actuator) { return push_pd(make_pd_entry(actuator, true)); }

  [[nodiscard]] int pd_size() const { return static_cast<int>(pd_.size()); }
  /// Targets of every PD entry (sizes pd_size(); finite).
  void set_pd_targets(const Vector& q_target, const Vector& qd_target) {
    check_size(q_target.size(), pd_size(), "mujoco::Simulation::set_pd_targets: q_target");
    check_size(qd_target.size(), pd_size(), "mujoco::Simulation::set_pd_targets: qd_target");
    check_finite(q_target, "mujoco::Simulation::set_pd_targets: q_target");
    check_finite(qd_target, "mujoco::Simulation::set_pd_targets: qd_target");
    for (int i = 0; i < pd_size(); ++i) {
      pd_[static_cast<std::size_t>(i)].q_target = q_target[i];
      pd_[static_cast<std::size_t>(i)].qd_target = qd_target[i];
    }
  }
  /// How many ctrl values the PD law saturated to ctrlrange since construction.
  [[nodiscard]] long long pd_saturations() const { return pd_saturations_; }

  // ---- Stepping ---------------------------------------------------------------------------

  /// Advances one control period: frame_skip physics steps with the current ctrl (PD entries
  /// recomputed before each). Returns the status (also last_status()); on a divergence the period
  /// ends early, the state is whatever MuJoCo left (its reference state after a bad-number reset,
  /// or non-finite) and the next step() throws until reset(). Allocates nothing.
  const StepStatus& step() {
    check(!needs_reset_, "mujoco::Simulation::step (", model_->source(), "): the simulation ",
          status_.diverged ? "diverged" : "failed", " at t = ", status_.time, " s (", status_.reason(),
          "); call reset() first");
    const mjModel* m = model_->get();
    mjData* d = data_.get();
    status_ = StepStatus{};
    for (int w = 0; w < mjNWARNING; ++w) d->warning[w].number = 0;
    StepStatus& status = status_;
    auto run = [&] {
      for (int k = 0; k < frame_skip_; ++k) {
        apply_pd(m, d);
        mj_step(m, d);
        ++status.physics_steps;
        if (detect_divergence(m, d, status)) break;
      }
    };
    if (!detail::trap_errors(run)) {
      needs_reset_ = true;
      status_.time = d->time;
      fail("mujoco::Simulation::step (", model_->source(), ") at t = ", d->time,
           " s: MuJoCo error: ", detail::handler_state().error, "; call reset() before stepping again");
    }
    status.contact_overflows = d->warning[mjWARN_CONTACTFULL].number + d->warning[mjWARN_CNSTRFULL].number;
    status.time = d->time;
    if (status.diverged) needs_reset_ = true;
    return status_;
  }

  // ---- Readouts ---------------------------------------------------------------------------
  // mj_step runs the forward dynamics (sensors, contacts, forces) and then integrates, so after
  // step() the sensors, contacts and contact forces describe the state one physics step before
  // qpos/qvel, as in any MuJoCo loop; forward() recomputes them for the current state (one
  // mj_forward, about the cost of a physics step).

  /// mj_forward on the current state.
  void forward() {
    const mjModel* m = model_->get();
    mjData* d = data_.get();
    auto call = [&] { mj_forward(m, d); };
    detail::checked(call, "mujoco::Simulation::forward (", model_->source(), ")");
  }

  [[nodiscard]] Eigen::Map<const Eigen::VectorXd> qpos() const {
    return Eigen::Map<const Eigen::VectorXd>(data_.get()->qpos, model_->get()->nq);
  }
  [[nodiscard]] Eigen::Map<const Eigen::VectorXd> qvel() const {
    return Eigen::Map<const Eigen::VectorXd>(data_.get()->qvel, model_->get()->nv);
  }
  [[nodiscard]] double time() const { return data_.get()->time; }

  [[nodiscard]] int contact_count() const { return data_.get()->ncon; }

  /// Writes min(ncon, capacity) contacts into `out` (geoms, distance, normal force, position,
  /// normal) and returns how many; out.total is ncon.
  int read_contacts(ContactBuffer& out) const {
    const mjModel* m = model_->get();
    const mjData* d = data_.get();
    out.total = d->ncon;
    out.count = std::min(d->ncon, out.capacity());
    for (int i = 0; i < out.count; ++i) {
      const mjContact& c = d->contact[i];
      out.geom1[i] = c.geom1;
      out.geom2[i] = c.geom2;
      out.distance[i] = c.dist;
      mjtNum f[6];
      mj_contactForce(m, d, i, f);  // contact frame: f[0] along the normal
      out.normal_force[i] = f[0];
      for (int k = 0; k < 3; ++k) {
        out.position(k, i) = c.pos[k];
        out.normal(k, i) = c.frame[k];
      }
    }
    return out.count;
  }

  /// Copies every sensor's output (mjData::sensordata, size nsensordata).
  void read_sensors(VectorOut out) const {
    const int n = model_->get()->nsensordata;
    check_size(out.size(), n, "mujoco::Simulation::read_sensors: out");
    const mjtNum* s = data_.get()->sensordata;
    for (int i = 0; i < n; ++i) out[i] = s[i];
  }
  /// Copies one sensor's output (size sensor_dim of that sensor, see sensor_size()).
  void read_sensor(int sensor, VectorOut out) const {
    const mjModel* m = model_->get();
    check(sensor >= 0 && sensor < m->nsensor, "mujoco::Simulation::read_sensor: sensor id ", sensor,
          " is out of range [0, ", m->nsensor, ")");
    const int dim = m->sensor_dim[sensor], adr = m->sensor_adr[sensor];
    if (out.size() != dim)
      fail("mujoco::Simulation::read_sensor('", name_or_index(mjOBJ_SENSOR, sensor), "'): out: expected size ", dim,
           ", got ", out.size());
    const mjtNum* s = data_.get()->sensordata + adr;
    for (int i = 0; i < dim; ++i) out[i] = s[i];
  }
  [[nodiscard]] int sensor_size(int sensor) const {
    const mjModel* m = model_->get();
    check(sensor >= 0 && sensor < m->nsensor, "mujoco::Simulation::sensor_size: sensor id ", sensor,
          " is out of range [0, ", m->nsensor, ")");
    return m->sensor_dim[sensor];
  }

 private:
  struct PdEntry {
    int actuator = -1;
    int qpos_adr = -1;
    int dof_adr = -1;
    bool servo = false;
    double kp = 0.0, kd = 0.0;
    double force_per_ctrl = 1.0;  // gain · gear (motors)
    double q_target = 0.0, qd_target = 0.0;
  };

  static const Model& checked_model(const std::shared_ptr<const Model>& model) {
    check(model != nullptr && model->get() != nullptr, "mujoco::Simulation: no model");
    return *model;
  }

  std::string name_or_index(mjtObj type, int id) const {
    const char* nm = mj_id2name(model_->get(), type, id);
    if (nm != nullptr && *nm != '\0') return nm;
    return "#" + std::to_string(id);
  }

  PdEntry make_pd_entry(int actuator, bool servo) const {
    const mjModel* m = model_->get();
    const char* what = servo ? "mujoco::Simulation::add_servo" : "mujoco::Simulation::add_pd";
    check(actuator >= 0 && actuator < m->nu, what, ": actuator id ", actuator, " is out of range [0, ", m->nu, ")");
    const std::string name = name_or_index(mjOBJ_ACTUATOR, actuator);
    check(m->actuator_trntype[actuator] == mjTRN_JOINT, what, "('", name, "'): the actuator does not drive a joint");
    const int joint = m->actuator_trnid[2 * actuator];
    const int type = m->jnt_type[joint];
    check(type == mjJNT_HINGE || type == mjJNT_SLIDE, what, "('", name,
          "'): PD control needs a hinge or slide joint (one dof)");
    const mjtNum* gain = m->actuator_gainprm + mjNGAIN * actuator;
    const mjtNum* bias = m->actuator_biasprm + mjNBIAS * actuator;
    PdEntry e;
    e.actuator = actuator;
    e.servo = servo;
    e.qpos_adr = m->jnt_qposadr[joint];
    e.dof_adr = m->jnt_dofadr[joint];
    check(m->actuator_gaintype[actuator] == mjGAIN_FIXED && m->actuator_dyntype[actuator] == mjDYN_NONE, what, "('",
          name, "'): needs a fixed-gain actuator without activation dynamics");
    if (servo) {
      check(m->actuator_biastype[actuator] == mjBIAS_AFFINE && bias[0] == 0.0 && bias[1] == -gain[0] && gain[0] > 0.0,
            what, "('", name, "'): not a position servo (MuJoCo <position>: bias = -kp * q)");
    } else {
      check(m->actuator_biastype[actuator] == mjBIAS_NONE, what, "('", name,
            "'): not a motor (it has a bias term; use add_servo for a <position> actuator)");
      e.force_per_ctrl = gain[0] * m->actuator_gear[6 * actuator];
      check(e.force_per_ctrl != 0.0 && std::isfinite(e.force_per_ctrl), what, "('", name,
            "'): gain · gear is ", e.force_per_ctrl);
    }
    for (const PdEntry& other : pd_)
      check(other.actuator != actuator, what, "('", name, "'): the actuator already has a PD entry");
    return e;
  }

  int push_pd(const PdEntry& e) {
    pd_.push_back(e);
    return static_cast<int>(pd_.size()) - 1;
  }

  // The PD law, before each physics step (no allocation, no throw: it runs inside the trap).
  void apply_pd(const mjModel* m, mjData* d) noexcept {
    for (PdEntry& e : pd_) {
      double u = e.q_target;
      if (!e.servo) {
        const double force = e.kp * (e.q_target - d->qpos[e.qpos_adr]) + e.kd * (e.qd_target - d->qvel[e.dof_adr]);
        u = force / e.force_per_ctrl;
      }
      if (m->actuator_ctrllimited[e.actuator] != 0) {
        const double lo = m->actuator_ctrlrange[2 * e.actuator], hi = m->actuator_ctrlrange[2 * e.actuator + 1];
        if (u < lo || u > hi) {
          u = std::clamp(u, lo, hi);
          ++pd_saturations_;
        }
      }
      d->ctrl[e.actuator] = u;
    }
  }

  static bool detect_divergence(const mjModel* m, const mjData* d, StepStatus& status) noexcept {
    for (int w : {mjWARN_BADQACC, mjWARN_BADQVEL, mjWARN_BADQPOS, mjWARN_INERTIA}) {
      if (d->warning[w].number > 0) {
        status.diverged = true;
        status.warning = w;
        status.index = d->warning[w].lastinfo;
        return true;
      }
    }
    for (int i = 0; i < m->nq; ++i)
      if (!std::isfinite(d->qpos[i])) {
        status.diverged = true;
        status.index = i;
        return true;
      }
    for (int i = 0; i < m->nv; ++i)
      if (!std::isfinite(d->qvel[i])) {
        status.diverged = true;
        status.index = i;
        return true;
      }
    return false;
  }

  std::shared_ptr<const Model> model_;
  Data data_;
  int frame_skip_ = 1;
  double control_dt_ = 0.0;
  bool needs_reset_ = false;
  StepStatus status_;
  std::vector<PdEntry> pd_;
  long long pd_saturations_ = 0;
};

}  // namespace motiongen::sim::mujoco
