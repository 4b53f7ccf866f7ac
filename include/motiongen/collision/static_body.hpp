// The static-body field: the robot's own parts that do not move while the arms plan (Centauro's
// pelvis and torso with the torso yaw locked), as a distance field of their own.
//
// Thesis ch. 4.4.1 and 4.5.1: the static part of the collision model is a separate SDF, so that
// self-collision with the torso and base gets its own, smaller safety margin (the robot's own
// geometry is known better than the scene's). Built from the model's non-sphere collision
// elements on static links (no moving joint between them and the root), rasterized like any
// obstacle and held in a posed voxel grid around them; outside that grid the field returns a
// conservative lower bound (OutsidePolicy::kLowerBound) instead of "collision", because the whole
// body lies inside it. Spheres on the first moving link after the static body (each arm's first
// link) touch it by construction and are masked out of the static-body test (sphere_mask()).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "motiongen/kinematics/mesh.hpp"

#include "motiongen/collision/mesh_fill.hpp"
#include "motiongen/collision/primitives.hpp"
#include "motiongen/collision/sphere_robot.hpp"
#include "motiongen/collision/voxel_grid.hpp"
#include "motiongen/collision/voxel_sdf.hpp"

namespace motiongen::collision {

template <class S = double>
struct StaticBodyOptions {
  S resolution = S(0.01);  // voxel side (thesis: 1 cm)
  S extent = S(0.3);       // the grid reaches this far past the static shapes (then the bound holds)
};

template <class S = double>
class StaticBodyField {
 public:
  using Scalar = S;

  /// Rasterizes every box, cylinder, sphere and mesh element of `model` on a static link. Meshes
  /// are read from their files (kinematics/mesh.hpp: STL, with the element's scale) and filled as
  /// solids; a mesh that is not closed is an error naming the element and its first bad edge (a
  /// robot's body has no "surface" marking, and a hole would leave its inside free).
  StaticBodyField(const kinematics::Model<S>& model, const StaticBodyOptions<S>& options)
      : field_(build(model, options, names_, static_links_)) {
    field_.set_outside_policy(OutsidePolicy::kLowerBound);
  }

  [[nodiscard]] const VoxelSdf<S>& field() const { return field_; }
  /// Names of the elements the field was built from.
  [[nodiscard]] const std::vector<std::string>& element_names() const { return names_; }
  /// Per link: 1 when the link is static (the root and links rigidly attached to it).
  [[nodiscard]] const std::vector<std::uint8_t>& static_links() const { return static_links_; }

  /// Per sphere of `robot`: 1 = test against the static body, 0 = the sphere's link is the first
  /// moving link below a static link (it touches the body at its joint by construction), or is
  /// itself static.
  [[nodiscard]] std::vector<std::uint8_t> sphere_mask(const SphereRobot<S>& robot) const {
    const auto& m = robot.model();
    check(static_cast<std::size_t>(m.num_links()) == static_links_.size(), "StaticBodyField::sphere_mask: robot model '",
          m.name(), "' has ", m.num_links(), " links, the field was built for ", static_links_.size());
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(robot.num_spheres()), 1);
    for (Index s = 0; s < robot.num_spheres(); ++s) {
      int l = robot.sphere_link(s);
      if (static_links_[static_cast<std::size_t>(l)]) {
        mask[static_cast<std::size_t>(s)] = 0;
        continue;
      }
      // Climb through fixed joints to the link's moving joint; mask when its parent is static.
      while (l > 0 && m.q_index(l) < 0) l = m.parent(l);
      if (l > 0 && static_links_[static_cast<std::size_t>(m.parent(l))]) mask[static_cast<std::size_t>(s)] = 0;
    }
    return mask;
  }

 private:
  static VoxelSdf<S> build(const kinematics::Model<S>& model, const StaticBodyOptions<S>& options,
                           std::vector<std::string>& names, std::vector<std::uint8_t>& static_links) {
    check_positive(options.resolution, "StaticBodyOptions: resolution");
    check(std::isfinite(options.extent) && options.extent >= S(0), "StaticBodyOptions: extent must be >= 0, got ",
          options.extent);
    static_links.assign(static_cast<std::size_t>(model.num_links()), 0);
    static_links[0] = 1;
    for (int l = 1; l < model.num_links(); ++l)
      static_links[static_cast<std::size_t>(l)] =
          model.q_index(l) < 0 && static_links[static_cast<std::size_t>(model.parent(l))] ? 1 : 0;
    // Static links do not move: their poses at any configuration are the poses.
    kinematics::Data<S> data(model);
    kinematics::forward_kinematics(model, data, model.neutral_configuration());
    PrimitiveUnion<S> shapes;
    struct PosedMesh {
      kinematics::TriangleMesh<S> mesh;
      Pose<S> X_W_O;
      std::string name;
    };
    std::vector<PosedMesh> meshes;
    AlignedBox3<S> box;  // of everything static, in the world (= root) frame
    for (const auto& e : model.collision_elements()) {
      if (!static_links[static_cast<std::size_t>(e.link)]) continue;
      const Pose<S> X = data.X_W_link[static_cast<std::size_t>(e.link)] * e.origin;
      switch (e.type) {
        case kinematics::ShapeType::kBox: shapes.add(Box<S>(X, e.size)); break;
        case kinematics::ShapeType::kCylinder: shapes.add(Cylinder<S>(X, e.size.x(), e.size.y())); break;
        case kinematics::ShapeType::kSphere: shapes.add(Sphere<S>(X, e.radius())); break;
        case kinematics::ShapeType::kMesh: {
          const std::string name = "model '" + model.name() + "': element '" + e.name + "' on static link '" +
                                   model.link_name(e.link) + "'";
          kinematics::TriangleMesh<S> mesh = kinematics::load_collision_mesh(model, e);
          check_closed_mesh(mesh, name);
          for (Index v = 0; v < mesh.vertices.cols(); ++v) box.extend(X * Vector3<S>(mesh.vertices.col(v)));
          meshes.push_back(PosedMesh{std::move(mesh), X, name});
          break;
        }
      }
      names.push_back(e.name);
    }
    check(!names.empty(), "StaticBodyField: model '", model.name(), "' has no collision elements on static links");
    if (!shapes.parts().empty()) box.extend(shapes.bounds());
    GridSpec<S> spec;
    spec.min_G = box.min().array() - options.extent;
    spec.max_G = box.max().array() + options.extent;
    spec.resolution = options.resolution;
    OccupancyGrid<S> grid(spec);
    bool touches_border = grid.add(shapes).touches_border;
    for (const PosedMesh& m : meshes)
      touches_border |= add_mesh(grid, m.mesh, m.X_W_O, MeshFill::kSolid, m.name).touches_border;
    check(!touches_border, "StaticBodyField: model '", model.name(), "': the static shapes reach the grid border",
          " (extent ", options.extent, " m is too small for resolution ", options.resolution, ")");
    return VoxelSdf<S>(grid);
  }

  std::vector<std::string> names_;
  std::vector<std::uint8_t> static_links_;
  VoxelSdf<S> field_;
};

}  // namespace motiongen::collision
