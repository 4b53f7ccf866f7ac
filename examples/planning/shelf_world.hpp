// The Centauro shelf experiment's collision world (thesis ch. 4.5.1-4.5.2), shared by the planning
// examples: the planning model (torso_yaw locked, 14 DoF), one shelf scene, the two fields, the
// self-collision pairs and the collision report the planners use, and the exact checks the
// results are judged by. Built as examples/collision/scene_sdf.cpp builds them.
//
// Two verdicts per configuration:
//   field (the planners' check): no part's padded spheres within that part's margin, no sphere
//     outside the environment field's region: environment margin and static-body margin from the
//     scene, padding from the scene (1 cm), self-collision with the padded spheres.
//   exact (the thesis's validation): the unpadded spheres against the exact scene (FCL), against
//     the static body's own primitives (analytic distances), and against each other.
#pragma once

#include <algorithm>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "common/robots.hpp"
#include "motiongen/collision/collision.hpp"
#include "motiongen/collision/fcl.hpp"
#include "motiongen/collision/scene_field.hpp"
#include "motiongen/collision/scene_file.hpp"
#include "motiongen/kinematics/forward_kinematics.hpp"
#include "motiongen/kinematics/urdf.hpp"

namespace motiongen::examples {

/// Field and exact clearances of one configuration (metres). Field clearances are of the padded
/// spheres (d - r - padding), before the part's margin; exact ones of the unpadded spheres.
struct ShelfClearances {
  double env = 0, static_body = 0, self = 0;        // field
  double env_slack = 0, static_slack = 0;           // field clearance minus the part's margin
  Index outside = 0;                                // spheres outside the environment region
  bool field_free = false;                          // every slack >= 0, self >= 0, none outside
  double exact_env = 0, exact_static = 0, exact_self = 0;  // FCL, analytic static body, sphere pairs
  bool exact_free = false;
};

class ShelfWorld {
 public:
  using Parts = collision::CollisionParts<collision::FieldPart<collision::VoxelSdf<double>>,
                                          collision::FieldPart<collision::VoxelSdf<double>>,
                                          collision::SelfCollisionPart<double>>;

  /// The shelf experiment's world: a scene file, Centauro's two tool frames reported.
  ShelfWorld(const kinematics::Model<double>& model, const std::filesystem::path& scene_file)
      : ShelfWorld(model, collision::load_scene(scene_file), {"left_hand_tcp", "right_hand_tcp"}) {}

  /// Any scene and robot (a planning problem file's): `frames` are the robot's reported frames
  /// (tip frames), in order.
  ShelfWorld(const kinematics::Model<double>& model, collision::Scene<double> scene, std::vector<std::string> frames)
      : scene_(std::move(scene)),
        env_(collision::build_environment_field(scene_)),
        body_(model, collision::StaticBodyOptions<double>{scene_.resolution, 0.3}),
        robot_(model, std::move(frames)),
        acm_(make_acm(model, robot_, scene_.padding)),
        // Exact below 10 cm, so the self clearance a configuration search maximizes is not a bound
        // (the planners' verdict, overlap or not, is the same at any activation distance).
        self_(robot_, acm_, scene_.padding, 0.1),
        self_exact_(robot_, acm_, 0.0, 1.0),
        mask_(body_.sphere_mask(robot_)),
        parts_(collision::collision_parts(
            collision::environment_part(env_.sdf(), scene_.environment_margin),
            collision::static_body_part(body_.field(), scene_.static_body_margin, mask_), collision::self_part(self_))),
        scratch_(robot_),
        result_(parts_.size(), robot_.num_spheres()),
        fcl_scene_(scene_),
        fcl_spheres_(fcl_scene_, robot_.radii()),
        static_shapes_(static_primitives(model)) {
    options_.padding = scene_.padding;
    self_exact_.reserve(self_result_);
  }
  ShelfWorld(const ShelfWorld&) = delete;
  ShelfWorld& operator=(const ShelfWorld&) = delete;

  const collision::Scene<double>& scene() const { return scene_; }
  const collision::SphereRobot<double>& robot() const { return robot_; }
  const collision::EnvironmentField<double>& environment() const { return env_; }
  const std::vector<std::uint8_t>& static_mask() const { return mask_; }
  const collision::StaticBodyField<double>& static_body() const { return body_; }
  const collision::SelfCollisionPairs<double>& self_pairs() const { return self_; }
  const collision::AllowedCollisionMatrix& acm() const { return acm_; }

  /// The planners' verdict: the collision report with the scene's padding and margins finds no
  /// penetration in any part and no sphere outside the region.
  bool field_free(const Eigen::VectorXd& q) {
    report(q);
    for (std::size_t p = 0; p < result_.parts.size(); ++p)
      if (result_[p].within_margin > 0 || result_[p].colliding > 0) return false;
    return result_[0].outside_count == 0;
  }

  /// The planners' verdict with the environment margin and the self-collision padding lowered to
  /// the given values (everything else as the scene has it): for problems whose start or goal
  /// cannot meet the scene's values (deep-in-cell shelf configurations). set_relaxed first.
  bool relaxed_free(const Eigen::VectorXd& q) {
    check(relaxed_parts_.has_value(), "ShelfWorld::relaxed_free: call set_relaxed first");
    collision::collision_report(robot_, *relaxed_parts_, options_, q, scratch_, relaxed_result_);
    for (const auto& p : relaxed_result_.parts)
      if (p.within_margin > 0 || p.colliding > 0) return false;
    if (relaxed_result_[0].outside_count > 0) return false;
    relaxed_self_->evaluate(scratch_.centers_of(0), 0.0, self_result_);
    return self_result_.colliding_pairs == 0;
  }
  void set_relaxed(double environment_margin, double self_padding) {
    check(environment_margin >= 0 && environment_margin <= scene_.environment_margin,
          "ShelfWorld::set_relaxed: environment margin ", environment_margin, " outside [0, ", scene_.environment_margin, "]");
    check(self_padding >= 0 && self_padding <= scene_.padding, "ShelfWorld::set_relaxed: self padding ", self_padding,
          " outside [0, ", scene_.padding, "]");
    relaxed_self_.emplace(robot_, acm_, self_padding);
    relaxed_parts_.emplace(collision::collision_parts(
        collision::environment_part(env_.sdf(), environment_margin),
        collision::static_body_part(body_.field(), scene_.static_body_margin, mask_)));
    relaxed_result_ = collision::CollisionResult<double>(relaxed_parts_->size(), robot_.num_spheres());
  }

  /// The last report (after field_free or report), part 0 environment, 1 static body, 2 self.
  const collision::CollisionResult<double>& last() const { return result_; }
  /// Sphere centres and tool frames of the last report.
  Matrix3X<double> last_centres() const { return scratch_.centers_of(0); }
  Pose<double> last_tool(int f) const { return scratch_.frames_of(0)[static_cast<std::size_t>(f)]; }

  void report(const Eigen::VectorXd& q, bool all_distances = false) {
    options_.all_distances = all_distances;
    collision::collision_report(robot_, parts_, options_, q, scratch_, result_);
  }

  /// Both verdicts with their clearances.
  ShelfClearances clearances(const Eigen::VectorXd& q) {
    ShelfClearances c;
    c.field_free = field_free(q);
    c.env = result_[0].min_clearance;
    c.static_body = result_[1].min_clearance;
    c.self = result_[2].min_clearance;
    c.env_slack = c.env - scene_.environment_margin;
    c.static_slack = c.static_body - scene_.static_body_margin;
    c.outside = result_[0].outside_count;
    const Matrix3X<double> P = scratch_.centers_of(0);
    exact(P, c);
    return c;
  }

  /// Exact clearances of sphere centres P (unpadded spheres).
  void exact(const Matrix3X<double>& P, ShelfClearances& c) {
    collision::FclCheckResult r;
    fcl_spheres_.check(P, r, collision::FclCheckOptions{.distance = true, .depth = true, .stop_at_first = false});
    c.exact_env = r.in_collision ? -std::max(r.max_depth, 0.0) : r.min_distance;
    c.exact_static = std::numeric_limits<double>::infinity();
    for (Index s = 0; s < P.cols(); ++s)
      if (mask_[static_cast<std::size_t>(s)])
        c.exact_static = std::min(c.exact_static, static_shapes_.distance(Vector3<double>(P.col(s))) - robot_.radii()(s));
    self_exact_.evaluate(P, 0.0, self_result_);
    c.exact_self = self_result_.min_clearance;
    c.exact_free = !r.in_collision && r.solver_failures == 0 && c.exact_static > 0 && self_result_.colliding_pairs == 0;
  }

  /// An ExactChecker (trajectory_validation.hpp) over all three exact checks, for
  /// validate_trajectory: FCL against the scene, the static body's primitives, sphere pairs.
  struct ExactAll {
    ShelfWorld* world;
    int size() const { return static_cast<int>(world->robot_.num_spheres()); }
    void check_exact(const Eigen::Ref<const Eigen::MatrixXd>& P, bool first_only, collision::ExactCheck& out) {
      world->fcl_spheres_.check_exact(P, first_only, out);
      if (out.in_collision) return;
      out.object = {};
      for (Index s = 0; s < P.cols(); ++s)
        if (world->mask_[static_cast<std::size_t>(s)] &&
            world->static_shapes_.distance(Vector3<double>(P.col(s))) < world->robot_.radii()(s)) {
          out.in_collision = true;
          out.colliding_spheres = 1;
          out.sphere = static_cast<int>(s);
          out.object_index = -1;
          out.object = "static body";
          return;
        }
      world->self_exact_.evaluate(P, 0.0, world->self_result_);
      if (world->self_result_.colliding_pairs > 0) {
        out.in_collision = true;
        out.colliding_spheres = static_cast<int>(world->self_result_.colliding_pairs);
        out.sphere = static_cast<int>(world->self_result_.closest_i);
        out.object_index = -1;
        out.object = "self";
      }
    }
  };
  ExactAll exact_checker() { return ExactAll{this}; }

 private:
  static collision::AllowedCollisionMatrix make_acm(const kinematics::Model<double>& model,
                                                    const collision::SphereRobot<double>& robot, double padding) {
    auto acm = collision::AllowedCollisionMatrix::adjacent_and_rigid(model);
    acm.allow_overlapping_at(robot, model.neutral_configuration(), padding);
    // Each arm's links 2 and 4 (two joints apart, around the elbow): their padded spheres overlap
    // in 46 % of uniformly sampled configurations and the unpadded ones by up to 2.5 mm, so the
    // sphere model cannot tell a real contact there; MoveIt's setup would mark the pair as
    // colliding by default. Allowed, as the links 3 and 5 pair already is (Centauro only: other
    // robots keep their pairs).
    for (const char* arm : {"arm1_", "arm2_"})
      if (model.has_link(std::string(arm) + "2") && model.has_link(std::string(arm) + "4"))
        acm.allow(model, std::string(arm) + "2", std::string(arm) + "4");
    return acm;
  }

  // The static links' boxes, cylinders and spheres as exact primitives (Centauro has no meshes).
  static collision::PrimitiveUnion<double> static_primitives(const kinematics::Model<double>& model) {
    std::vector<char> is_static(static_cast<std::size_t>(model.num_links()), 0);
    is_static[0] = 1;
    for (int l = 1; l < model.num_links(); ++l)
      is_static[static_cast<std::size_t>(l)] = model.q_index(l) < 0 && is_static[static_cast<std::size_t>(model.parent(l))];
    kinematics::Data<double> data(model);
    kinematics::forward_kinematics(model, data, model.neutral_configuration());
    collision::PrimitiveUnion<double> u;
    for (const auto& e : model.collision_elements()) {
      if (!is_static[static_cast<std::size_t>(e.link)]) continue;
      const Pose<double> X = data.X_W_link[static_cast<std::size_t>(e.link)] * e.origin;
      switch (e.type) {
        case kinematics::ShapeType::kBox: u.add(collision::Box<double>(X, e.size)); break;
        case kinematics::ShapeType::kCylinder: u.add(collision::Cylinder<double>(X, e.size.x(), e.size.y())); break;
        case kinematics::ShapeType::kSphere: u.add(collision::Sphere<double>(X, e.radius())); break;
        case kinematics::ShapeType::kMesh:
          throw Error("ShelfWorld: static mesh element '" + e.name + "' has no exact primitive here");
      }
    }
    return u;
  }

  collision::Scene<double> scene_;
  collision::EnvironmentField<double> env_;
  collision::StaticBodyField<double> body_;
  collision::SphereRobot<double> robot_;
  collision::AllowedCollisionMatrix acm_;
  collision::SelfCollisionPairs<double> self_;        // padded: the planners' check
  collision::SelfCollisionPairs<double> self_exact_;  // unpadded, exact up to 1 m apart
  std::vector<std::uint8_t> mask_;
  Parts parts_;
  collision::CollisionOptions<double> options_;
  collision::CollisionScratch<collision::SphereRobot<double>> scratch_;
  collision::CollisionResult<double> result_;
  collision::FclScene fcl_scene_;
  collision::FclSphereSet fcl_spheres_;
  collision::PrimitiveUnion<double> static_shapes_;
  collision::SelfCollisionResult<double> self_result_;
  using FieldParts = collision::CollisionParts<collision::FieldPart<collision::VoxelSdf<double>>,
                                               collision::FieldPart<collision::VoxelSdf<double>>>;
  std::optional<collision::SelfCollisionPairs<double>> relaxed_self_;
  std::optional<FieldParts> relaxed_parts_;
  collision::CollisionResult<double> relaxed_result_;
};

/// Path lengths of a piecewise-linear joint path (one column per waypoint): the joint-space
/// length (rad) and each tool point's travel (m; the robot's frames 0 and 1, left and right; a
/// robot with one reported frame gives its travel as both),
/// every segment sampled `samples` times. The sampled tool points (3 × ((cols − 1) · samples + 1)
/// per tool) are written when asked.
struct PathLengths {
  double joint = 0, left = 0, right = 0;
};
inline PathLengths path_lengths(const collision::SphereRobot<double>& robot, const Eigen::MatrixXd& path,
                                int samples = 20, Eigen::MatrixXd* left_points = nullptr,
                                Eigen::MatrixXd* right_points = nullptr) {
  check(path.cols() >= 1 && samples >= 1, "path_lengths: need a waypoint and samples >= 1, got ", path.cols(), " and ",
        samples);
  PathLengths L;
  for (Index k = 0; k + 1 < path.cols(); ++k) L.joint += (path.col(k + 1) - path.col(k)).norm();
  const Index n = (path.cols() - 1) * samples + 1;
  Eigen::MatrixXd Q(path.rows(), n);
  for (Index k = 0; k + 1 < path.cols(); ++k)
    for (int s = 0; s < samples; ++s)
      Q.col(k * samples + s) = path.col(k) + (path.col(k + 1) - path.col(k)) * (s / static_cast<double>(samples));
  Q.col(n - 1) = path.col(path.cols() - 1);
  auto data = robot.make_data();
  Matrix3X<double> P(3, robot.num_spheres() * n);
  const auto F = static_cast<std::size_t>(robot.num_frames());
  std::vector<Pose<double>> X(F * static_cast<std::size_t>(n));
  sphere_centers(robot, data, Q, P, std::span<Pose<double>>(X));
  if (left_points) left_points->resize(3, n);
  if (right_points) right_points->resize(3, n);
  for (Index k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k) * F;
    const std::size_t r = F > 1 ? i + 1 : i;  // one reported frame: "right" repeats it
    if (left_points) left_points->col(k) = X[i].p;
    if (right_points) right_points->col(k) = X[r].p;
    if (k == 0) continue;
    L.left += (X[i].p - X[i - F].p).norm();
    L.right += (X[r].p - X[r - F].p).norm();
  }
  return L;
}

/// Centauro's planning model of the thesis (ch. 4.5.1, common/robots.hpp): torso_yaw locked at 0,
/// 14 arm joints, j_arm1_* (left) then j_arm2_* (right).
inline kinematics::Model<double> centauro_planning_model() {
  for (const RobotSpec& spec : example_robots(MOTIONGEN_MODELS_DIR))
    if (spec.name == "Centauro") return load_robot(spec);
  throw Error("centauro_planning_model: no Centauro in common/robots.hpp");
}

/// The scene files of the shelf experiment.
inline std::filesystem::path shelf_scene_file(const std::string& name) {
  return std::filesystem::path(MOTIONGEN_MODELS_DIR) / ".." / "scenes" / (name + ".json");
}

}  // namespace motiongen::examples
