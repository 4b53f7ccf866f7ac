// scene_sdf: a scene file -> the planner's two distance fields -> the Centauro sphere model in
// them, checked against FCL's exact answer. Thesis ch. 4.4.1 and 4.5.1 (1 cm voxels, 1 cm
// padding, the environment and the static body as separate fields).
//
// Writes to --out: slice_z.csv and slice_y.csv (the environment field through the left hand, with
// the robot's spheres cut by the same plane in slice_*_spheres.csv; PNGs by plot_scene_sdf.py when
// matplotlib is installed), report.csv (the collision report per sampled
// configuration, field and FCL side by side) and summary.json (build and query timings, the
// field-vs-exact agreement). Everything runs on the simulated model; no robot is involved.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/plot.hpp"
#include "common/timing.hpp"
#include "motiongen/collision/collision.hpp"
#include "motiongen/collision/fcl.hpp"
#include "motiongen/collision/scene_field.hpp"
#include "motiongen/collision/scene_file.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/urdf.hpp"

namespace {

using namespace motiongen;
using namespace motiongen::collision;
using Eigen::Vector3d;
using Eigen::VectorXd;
using json = nlohmann::json;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The field on one axis-aligned plane (axis `normal` = `offset`), sampled every `step` metres over
// the field's region, as CSV (x,y,z,distance in m), and the spheres the plane cuts beside it
// (<stem>_spheres.csv: sphere,x,y,z,radius,cut_radius in m), for plot_scene_sdf.py.
void write_slice(const std::filesystem::path& path, const VoxelSdf<double>& field, int normal, double offset,
                 double step, const Matrix3X<double>& centres, const VectorXd& radii) {
  const int ax = 0, ay = normal == 2 ? 1 : 2;  // z-slice: x-y; y-slice: x-z
  const auto box = field.bounds();
  std::ofstream o(path);
  o << "x,y,z,distance\n";
  for (double u = box.min()(ax) + step / 2; u < box.max()(ax); u += step)
    for (double v = box.min()(ay) + step / 2; v < box.max()(ay); v += step) {
      Vector3d p;
      p(ax) = u;
      p(ay) = v;
      p(normal) = offset;
      o << p.x() << "," << p.y() << "," << p.z() << "," << field.distance(p) << "\n";
    }
  std::filesystem::path spheres_path = path;
  spheres_path.replace_extension();
  spheres_path += "_spheres.csv";
  std::ofstream c(spheres_path);
  c << "sphere,x,y,z,radius,cut_radius\n";
  for (Index s = 0; s < centres.cols(); ++s) {
    const double dz = centres(normal, s) - offset;
    if (std::abs(dz) >= radii(s)) continue;
    c << s << "," << centres(0, s) << "," << centres(1, s) << "," << centres(2, s) << "," << radii(s) << ","
      << std::sqrt(radii(s) * radii(s) - dz * dz) << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string scenes = std::string(MOTIONGEN_MODELS_DIR) + "/../scenes";
  const auto opt = examples::parse_options(
      argc, argv, "scene_sdf",
      "Loads a scene file, builds the environment and static-body distance fields of the Centauro\n"
      "sphere model (thesis ch. 4.4.1), draws SDF slices with the robot's spheres, times the\n"
      "collision report and compares the field's verdict with FCL's exact one on sampled\n"
      "configurations (simulated model only).",
      {{"scene", "scene file", scenes + "/shelf_easy.json"},
       {"configurations", "sampled configurations for the field-vs-FCL comparison (0: mode default)", "0"}});
  try {
    const Scene<double> scene = load_scene(opt.extra.at("scene"));
    std::cout << "scene_sdf: scene '" << scene.name << "' (" << scene.objects.size() << " objects), resolution "
              << scene.resolution << " m, padding " << scene.padding << " m, margins " << scene.environment_margin
              << " / " << scene.static_body_margin << " m (environment / static body)\n";

    // ---- fields ------------------------------------------------------------------------------
    const EnvironmentField<double> env = build_environment_field(scene);
    const auto model = kinematics::ModelBuilder<double>(
                           kinematics::load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/centauro/centauro.urdf"))
                           .lock_joints({{"torso_yaw", 0.0}})
                           .build();
    auto t0 = std::chrono::steady_clock::now();
    const StaticBodyField<double> body(model, StaticBodyOptions<double>{scene.resolution, 0.3});
    const double body_ms = ms_since(t0);
    const SphereRobot<double> robot(model);
    auto acm = AllowedCollisionMatrix::adjacent_and_rigid(model);
    const VectorXd home = model.neutral_configuration();
    const int allowed_at_home = acm.allow_overlapping_at(robot, home, scene.padding);
    const SelfCollisionPairs<double> self(robot, acm, scene.padding);
    const auto parts = collision_parts(environment_part(env.sdf(), scene.environment_margin),
                                       static_body_part(body.field(), scene.static_body_margin, body.sphere_mask(robot)),
                                       self_part(self));
    CollisionOptions<double> options;
    options.padding = scene.padding;
    const auto& gs = body.field().geometry().dims();
    std::cout << "environment field: " << env.stats().voxels << " voxels, rasterized in " << env.stats().rasterize_ms
              << " ms, signed EDT " << env.stats().edt_ms << " ms (thesis: 0.32 s on an i7-6700HQ)\n"
              << "static-body field: " << body.element_names().size() << " shapes, " << gs.prod() << " voxels, "
              << body_ms << " ms\n"
              << "robot: Centauro, " << robot.num_spheres() << " spheres, " << self.num_sphere_pairs() << " of "
              << self.num_all_pairs() << " sphere pairs admitted by the ACM (" << allowed_at_home
              << " link pairs overlap at home and are allowed)\n";

    // ---- the report at home, and sampled configurations against FCL ---------------------------
    CollisionScratch<SphereRobot<double>> scratch(robot);
    CollisionResult<double> report(parts.size(), robot.num_spheres());
    collision_report(robot, parts, options, home, scratch, report);
    const Matrix3X<double> home_centres = scratch.centers_of(0);
    const double home_env = report[0].min_clearance, home_static = report[1].min_clearance,
                 home_self = report[2].min_clearance;
    const Index home_outside = report[0].outside_count;
    FclScene exact(scene);
    FclSphereSet spheres(exact, robot.radii());
    FclCheckResult fcl_result;

    int n_cfg = std::stoi(opt.extra.at("configurations"));
    if (n_cfg <= 0) n_cfg = opt.pick(5000, 1000, 200);
    Rng rng(opt.seed);
    std::vector<VectorXd> configurations;
    for (int k = 0; k < n_cfg; ++k) {
      VectorXd q(robot.dof());
      for (int i = 0; i < robot.dof(); ++i)
        q(i) = std::clamp(home(i) + 0.8 * rng.normal(), robot.lower_limits()(i), robot.upper_limits()(i));
      configurations.push_back(q);
    }
    // Agreement: the field with padding and no margin is conservative, so "free by the field" must
    // imply "free by FCL" (the unpadded spheres against the exact scene); the converse may fail by
    // up to the padding plus the discretization error.
    int fcl_collisions = 0, field_collisions = 0, unsafe = 0, outside = 0;
    std::ofstream csv(opt.out / "report.csv");
    csv << "k,env_min_clearance,env_eta,env_penetration_sum,static_min_clearance,self_min_clearance,"
           "field_collision,fcl_collision,fcl_colliding_spheres\n";
    const auto free_parts = collision_parts(environment_part(env.sdf(), 0.0),
                                            static_body_part(body.field(), 0.0, body.sphere_mask(robot)), self_part(self));
    CollisionResult<double> r2(free_parts.size(), robot.num_spheres());
    for (std::size_t k = 0; k < configurations.size(); ++k) {
      collision_report(robot, free_parts, options, configurations[k], scratch, r2);
      spheres.check(scratch.centers_of(0), fcl_result);
      const bool field_hit = r2[0].colliding > 0 || r2[0].outside_count > 0;
      field_collisions += field_hit;
      fcl_collisions += fcl_result.in_collision;
      unsafe += fcl_result.in_collision && !field_hit;
      outside += r2[0].outside_count > 0;
      csv << k << "," << r2[0].min_clearance << "," << r2[0].eta << "," << r2[0].penetration_sum << ","
          << r2[1].min_clearance << "," << r2[2].min_clearance << "," << field_hit << "," << fcl_result.in_collision
          << "," << fcl_result.colliding_spheres << "\n";
    }

    // ---- timings (medians of batches) --------------------------------------------------------
    const int repeats = opt.pick(21, 11, 5), batch = opt.pick(2000, 1000, 200);
    const std::size_t nc = configurations.size();
    const auto timed_report = [&](int k) {
      collision_report(robot, parts, options, configurations[static_cast<std::size_t>(k) % nc], scratch, report);
    };
    const double t_report = examples::median_ns_per_call(timed_report, batch, repeats);
    options.gradients = true;
    const double t_report_grad = examples::median_ns_per_call(timed_report, batch, repeats);
    options.gradients = false;
    auto data = robot.make_data();
    Matrix3X<double> P(3, robot.num_spheres());
    const double t_centres = examples::median_ns_per_call(
        [&](int k) { sphere_centers(robot, data, configurations[static_cast<std::size_t>(k) % nc], P); }, batch,
        repeats);
    const double t_fcl = examples::median_ns_per_call(
        [&](int k) {
          sphere_centers(robot, data, configurations[static_cast<std::size_t>(k) % nc], P);
          spheres.check(P, fcl_result);
        },
        batch / 4, repeats);

    std::cout << "\nAt home (mid-range joints): environment min clearance " << home_env << " m (" << home_outside
              << " spheres outside the region), static body " << home_static << " m, self " << home_self << " m\n\n";
    std::cout << "Sampled configurations (home + N(0, 0.8 rad), seed " << opt.seed << "): " << nc << "\n"
              << "  in collision by FCL (unpadded spheres, exact scene): " << fcl_collisions << "\n"
              << "  in collision by the field (padded spheres)         : " << field_collisions << " (" << outside
              << " with a sphere outside the region)\n"
              << "  FCL collision the field missed (must be 0)         : " << unsafe << "\n\n";
    std::cout << "Per configuration (median of " << repeats << " batches):\n"
              << "  sphere centres (FK)                       " << std::setw(9) << std::fixed << std::setprecision(0)
              << t_centres << " ns\n"
              << "  collision_report (FK + 2 fields + self)    " << std::setw(9) << t_report << " ns\n"
              << "  collision_report with gradients            " << std::setw(9) << t_report_grad << " ns\n"
              << "  FCL broadphase check (FK + exact)          " << std::setw(9) << t_fcl << " ns  ("
              << std::setprecision(1) << t_fcl / t_report << "x the report)\n";

    // ---- slices ------------------------------------------------------------------------------
    const Index hand = robot.sphere_index("left_hand_s0");
    const Vector3d c = home_centres.col(hand);
    const double step = opt.pick(0.01, 0.02, 0.04);
    write_slice(opt.out / "slice_z.csv", env.sdf(), 2, c.z(), step, home_centres, robot.radii());
    write_slice(opt.out / "slice_y.csv", env.sdf(), 1, c.y(), step, home_centres, robot.radii());

    json summary;
    summary["scene"] = {{"name", scene.name}, {"file", scene.source}, {"objects", scene.objects.size()},
                        {"resolution", scene.resolution}};
    summary["environment_field"] = {{"voxels", env.stats().voxels}, {"rasterize_ms", env.stats().rasterize_ms},
                                    {"edt_ms", env.stats().edt_ms},
                                    {"build_ms", env.stats().rasterize_ms + env.stats().edt_ms}};
    summary["static_body_field"] = {{"voxels", gs.prod()}, {"build_ms", body_ms}};
    summary["robot"] = {{"spheres", robot.num_spheres()}, {"sphere_pairs_admitted", self.num_sphere_pairs()},
                        {"sphere_pairs_all", self.num_all_pairs()}};
    summary["home"] = {{"environment_min_clearance", home_env}, {"spheres_outside_region", home_outside},
                       {"static_body_min_clearance", home_static}, {"self_min_clearance", home_self}};
    summary["agreement"] = {{"configurations", nc}, {"fcl_collisions", fcl_collisions},
                            {"field_collisions", field_collisions}, {"missed_by_field", unsafe}};
    summary["timing_ns"] = {{"sphere_centers", t_centres}, {"collision_report", t_report},
                            {"collision_report_gradients", t_report_grad}, {"fcl_check", t_fcl},
                            {"fcl_over_report", t_fcl / t_report}};
    summary["run"] = {{"mode", examples::to_string(opt.mode)}, {"seed", opt.seed},
                      {"note", "simulated Centauro model; no real robot"}};
    {
      std::ofstream f(opt.out / "summary.json");
      f << summary.dump(2) << "\n";
    }
    std::ifstream back(opt.out / "summary.json");
    const json check = json::parse(back);
    const bool ok = check["agreement"]["missed_by_field"] == 0 && std::isfinite(t_report) && fcl_collisions > 0 &&
                    fcl_collisions < static_cast<int>(nc);
    std::cout << "\nWrote " << (opt.out / "summary.json").string()
              << ", report.csv, slice_z.csv, slice_y.csv (+ _spheres.csv)\n";
    const bool figures_ok = examples::run_plot_script("collision/plot_scene_sdf.py", opt.out);
    if (!ok) {
      std::cerr << "scene_sdf: check failed (a collision missed by the field, or no or only collisions sampled)\n";
      return 1;
    }
    return figures_ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "scene_sdf: " << e.what() << "\n";
    return 1;
  }
}
