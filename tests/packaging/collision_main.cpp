// Downstream consumer of the scene and fcl components: reads a one-box scene from JSON text,
// builds its environment field and checks a sphere against the field and exactly with FCL.
// Exit code 0 only if both agree.
#include <iostream>

#include <motiongen/collision/fcl.hpp>
#include <motiongen/collision/scene_field.hpp>
#include <motiongen/collision/scene_file.hpp>

int main() {
  try {
    namespace mc = motiongen::collision;
    const std::string text = R"({"format_version": 1, "scene": {"name": "one_box",
      "region": {"min": [-1, -1, -1], "max": [1, 1, 1]}, "resolution": 0.04, "padding": 0.01,
      "environment_margin": 0.05, "static_body_margin": 0.01,
      "objects": [{"name": "box", "shape": "box", "size": [0.4, 0.4, 0.4],
                   "pose": {"xyz": [0.5, 0, 0], "rpy": [0, 0, 0]}}]}})";
    const mc::Scene<double> scene = mc::parse_scene(text, "<consumer>");
    const auto field = mc::build_environment_field(scene);
    mc::FclScene exact(scene);
    mc::FclSphereSet spheres(exact, Eigen::VectorXd::Constant(2, 0.05));
    Eigen::Matrix3Xd centres(3, 2);
    centres.col(0) << 0.3, 0, 0;   // 0.3: inside the box's face at x = 0.3
    centres.col(1) << -0.5, 0, 0;  // far
    mc::FclCheckResult result;
    spheres.check(centres, result);
    const double d_in = field.distance(centres.col(0)), d_out = field.distance(centres.col(1));
    std::cout << "consumer_collision: scene '" << scene.name << "', field " << field.stats().voxels
              << " voxels; FCL: " << result.colliding_spheres << " colliding sphere(s) (first: sphere "
              << result.sphere << " vs '" << result.object << "'); field distances " << d_in << ", " << d_out << "\n";
    return result.colliding_spheres == 1 && result.sphere == 0 && d_in < 0.05 && d_out > 0.05 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "consumer_collision: " << e.what() << "\n";
    return 1;
  }
}
