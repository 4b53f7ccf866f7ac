// find_shelf_configurations: the start and goal configurations of the shelf experiment (thesis
// ch. 4.5.2): Neutral (both hands in front of the body, outside the shelf; one configuration for
// Easy and Hard), Bottom (each hand in its column's bottom cell) and Top (the top cells), on the
// 14-DoF Centauro planning model, written to shelf_configurations.json with their clearances.
//
// Procedure, per configuration and arm (left hand in the y > 0 column), deterministic in --seed:
//   1. A tool-point box and an approach cone: Neutral x 0.30-0.45 m, |y| 0.15-0.35 m, z 0.10 to
//      0.35 m (about the middle board's height, so that neither row is far below or above; with
//      -0.15 to 0.25 m the Top problems went unsolved, with 0.25 to 0.45 m the Bottom ones),
//      fingers within 60 deg of +x; Bottom/Top 8-14 cm behind the shelf's front face, |y|
//      0.14-0.30 m (cell centre 0.22), z within 6 cm of the cell centre (0.13 / 0.57 m), fingers
//      (the hand's -z axis) within 20 deg of +x (into the cell).
//   2. solve_ik (Levenberg-Marquardt, chain torso_2 -> *_hand_tcp) to random points of the box
//      with the fingers tilted within 3/4 of the cone and a random roll about them, from random
//      in-limit seeds: the arm's redundancy (elbow placement) comes out different from each seed.
//   3. The arm's slack: the smallest slack of its spheres in the collision report (environment
//      clearance minus the scene's margin, 2 cm, static-body clearance minus 1 cm, both with 1 cm
//      padding) and the self-collision clearance. The score is that slack capped at 3 cm, less
//      1 cm per radian of the arm's joint distance from a reference (the model's neutral joints
//      for Neutral, the Neutral found for Bottom and Top), so start and goal share an IK branch.
//      Bottom and Top also lose the arm's worst slack shortfall along the first 30 % of the joint
//      line toward Neutral (--exit-fraction): the straight way out of the cell should be free, or
//      STOMP, whose keyframes next to a fixed endpoint move least, is left to find it alone (without
//      this term 24 of 36 quick attempts succeeded, with it 30). The best IK answers are refined by a seeded random hill climb in
//      the arm's 7 joints that keeps the tool point in its box and cone and the joints in limits,
//      accepting a step that does not lower the score (step size adapted to the acceptance).
//   4. Left, right, then left again (self-collision couples the arms); Neutral is scored as the
//      worse of its Easy and Hard scores. Each result is then measured: field clearances (the
//      planners' report) and exact ones (FCL for the scene, analytic static body, sphere pairs).
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/chain.hpp"
#include "motiongen/kinematics/ik.hpp"
#include "shelf_world.hpp"

namespace {

using namespace motiongen;
using Eigen::Vector3d;
using Eigen::VectorXd;
using json = nlohmann::json;

enum class Kind { kNeutral, kBottom, kTop };
const char* to_string(Kind k) { return k == Kind::kNeutral ? "neutral" : k == Kind::kBottom ? "bottom" : "top"; }

// Where a tool point may be: an axis-aligned box and a cone about +x for the finger direction.
struct ToolRegion {
  Vector3d lo, hi;
  double max_angle;  // rad between the fingers (hand -z) and +x
  // How far X is from the region: metres outside the box plus radians outside the cone (0 inside).
  double violation(const Pose<double>& X) const {
    const Vector3d fingers = -X.R.col(2);
    const double box = (lo - X.p).cwiseMax(0.0).sum() + (X.p - hi).cwiseMax(0.0).sum();
    return box + std::max(0.0, std::acos(std::clamp(fingers.x(), -1.0, 1.0)) - max_angle);
  }
};

double neutral_z_lo = 0.10, neutral_z_hi = 0.35;  // --neutral-z

ToolRegion tool_region(Kind kind, double front_x, int side /* +1 left, -1 right */) {
  const double deg = std::numbers::pi / 180;
  const auto ys = [&](double a, double b) { return side > 0 ? std::pair{a, b} : std::pair{-b, -a}; };
  ToolRegion r;
  if (kind == Kind::kNeutral) {
    // The shoulders are at x 0.2 m: a tool point at x 0.3-0.45 m with the fingers straight ahead
    // would fold the wrist behind the elbow, so the fingers may tilt (down) by up to 60 deg.
    const auto [y0, y1] = ys(0.15, 0.35);
    r.lo = Vector3d(0.30, y0, neutral_z_lo);
    r.hi = Vector3d(0.45, y1, neutral_z_hi);
    r.max_angle = 60 * deg;
  } else {
    const double zc = kind == Kind::kBottom ? 0.13 : 0.57;  // cell centres (examples/scenes/README.md)
    const auto [y0, y1] = ys(0.14, 0.30);
    r.lo = Vector3d(front_x + 0.08, y0, zc - 0.06);
    r.hi = Vector3d(front_x + 0.14, y1, zc + 0.06);
    r.max_angle = 20 * deg;
  }
  return r;
}

// Fingers (hand -z) along +x, rolled by phi about it.
Matrix3<double> fingers_forward(double phi) {
  const Vector3d z(-1, 0, 0), x(0, std::sin(phi), std::cos(phi));
  Matrix3<double> R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

struct Arm {
  kinematics::Chain chain;
  int frame;                     // the tool frame's index among the robot's reported frames
  std::vector<std::uint8_t> sphere_on_arm;
};

// The arm's score in one world (file comment, step 3). Outside its region the tool scores below
// -1 by how far outside it is, so a climb from an IK answer that missed the region walks into it.
double arm_slack_of_last(examples::ShelfWorld& w, const Arm& arm);

double arm_score(examples::ShelfWorld& w, const Arm& arm, const ToolRegion& region, const VectorXd& q) {
  w.report(q, /*all_distances=*/true);
  const double outside = region.violation(w.last_tool(arm.frame));
  if (outside > 0) return -1 - outside;
  return arm_slack_of_last(w, arm);
}

// The arm's smallest slack at q, wherever its tool is.
double arm_slack(examples::ShelfWorld& w, const Arm& arm, const VectorXd& q) {
  w.report(q, /*all_distances=*/true);
  return arm_slack_of_last(w, arm);
}

// The arm's smallest slack in the last report.
double arm_slack_of_last(examples::ShelfWorld& w, const Arm& arm) {
  const auto& r = w.last();
  const auto& radii = w.robot().radii();
  const double pad = w.scene().padding;
  // Self: this arm's spheres only (the other arm's overlaps are not this search's to fix): the
  // deepest overlap of one of them, else the closest pair's clearance when its first sphere (the
  // one the report names) is on this arm.
  double self = std::numeric_limits<double>::infinity(), env = self, body = self;
  const auto on_arm = [&](Index i) { return i >= 0 && arm.sphere_on_arm[static_cast<std::size_t>(i)]; };
  for (Index i = 0; i < radii.size(); ++i)
    if (on_arm(i) && r[2].penetration(i) > 0) self = std::min(self, -r[2].penetration(i));
  if (!std::isfinite(self) && on_arm(r[2].closest_sphere)) self = r[2].min_clearance;
  for (Index i = 0; i < radii.size(); ++i) {
    if (!on_arm(i)) continue;
    env = std::min(env, r[0].distance(i) - radii(i) - pad - w.scene().environment_margin);
    if (w.static_mask()[static_cast<std::size_t>(i)])
      body = std::min(body, r[1].distance(i) - radii(i) - pad - w.scene().static_body_margin);
  }
  // The smallest slack of all: deep in a cell the environment margin and the padded upper-arm /
  // elbow spheres compete, so both share the shortfall rather than one being satisfied first.
  return std::min({self, env, body});
}

struct Search {
  const kinematics::Model<double>& model;
  std::vector<examples::ShelfWorld*> worlds;  // the score is the worst over these
  std::vector<double> fronts;                 // their shelves' front faces
  Kind kind;
  int ik_seeds, climb_steps;
  mutable int ik_converged = 0;  // of the last improve()

  // The search's objective: the smallest slack, capped at `enough_slack`, less `distance_weight`
  // per radian of the arm's joint distance from `reference` (step 3): among configurations with
  // enough clearance, the one nearest the reference, so start and goal lie on one IK branch.
  VectorXd reference;
  double enough_slack = 0.015, distance_weight = 0.01;

  double slack(const Arm& arm, int side, const VectorXd& q) const {
    double s = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < worlds.size(); ++k)
      s = std::min(s, arm_score(*worlds[k], arm, tool_region(kind, fronts[k], side), q));
    return s;
  }
  double distance(const Arm& arm, const VectorXd& q) const {
    double d2 = 0;
    for (int j : arm.chain.q_indices) d2 += (q(j) - reference(j)) * (q(j) - reference(j));
    return std::sqrt(d2);
  }
  // The smallest slack of the arm along the first `exit_fraction` of the joint line from q to the
  // reference (this arm's joints moving, the other's held), by the first world's field: how far
  // the straight way out of the cell is from free (0 when it is free).
  double exit_fraction = 0;
  int exit_samples = 6;
  double exit_shortfall(const Arm& arm, const VectorXd& q) const {
    if (exit_fraction <= 0) return 0;
    double worst = 0;
    VectorXd p = q;
    for (int k = 1; k <= exit_samples; ++k) {
      const double t = exit_fraction * k / exit_samples;
      for (int j : arm.chain.q_indices) p(j) = q(j) + t * (reference(j) - q(j));
      for (examples::ShelfWorld* w : worlds) worst = std::min(worst, arm_slack(*w, arm, p));
    }
    return worst;
  }
  double score(const Arm& arm, int side, const VectorXd& q) const {
    const double s = slack(arm, side, q);
    if (s < -1) return s;  // the tool is outside its region: walk into it first
    return std::min(s, enough_slack) + exit_shortfall(arm, q) - distance_weight * distance(arm, q);
  }

  // Improves the arm's joints in q (steps 2-3); returns the score reached.
  double improve(const Arm& arm, int side, VectorXd& q, Rng& rng) const {
    const ToolRegion region = tool_region(kind, fronts.front(), side);
    const VectorXd lo = model.lower_limits(), hi = model.upper_limits();
    kinematics::Data<double> data(model);
    kinematics::IkWorkspace<double> ws(model);
    kinematics::IkResult<double> res(model);
    kinematics::IkOptions<double> io;
    io.restarts = 20;
    struct Candidate {
      double score;
      VectorXd q;
    };
    std::vector<Candidate> cands;
    ik_converged = 0;
    const double kPi = std::numbers::pi;
    for (int k = 0; k < ik_seeds; ++k) {
      VectorXd seed = q;  // the first from the current joints, the others random in limits
      if (k > 0)
        for (int j : arm.chain.q_indices) seed(j) = rng.uniform(lo(j), hi(j));
      // A random point of the box, the fingers tilted within the cone and rolled at random (the
      // box centre with straight fingers is out of reach in some cells, e.g. Hard's top row).
      kinematics::IkTarget<double> t;
      for (int i = 0; i < 3; ++i) t.p(i) = rng.uniform(region.lo(i), region.hi(i));
      const double tilt = rng.uniform(-0.75, 0.75) * region.max_angle, turn = rng.uniform(-kPi, kPi);
      const Vector3d tilt_axis(0, std::cos(turn), std::sin(turn));  // any axis normal to +x
      t.R = Eigen::AngleAxisd(tilt, tilt_axis).toRotationMatrix() * fingers_forward(rng.uniform(-kPi, kPi));
      io.seed = rng.next_u64();
      kinematics::solve_ik(model, data, arm.chain, t, seed, io, ws, res);
      if (!res.converged) continue;
      ++ik_converged;
      cands.push_back({score(arm, side, res.q), res.q});
    }
    cands.push_back({score(arm, side, q), q});  // the current one competes too
    std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    // Hill-climb the best few briefly, then the winner for the rest of the budget.
    const std::size_t few = std::min<std::size_t>(8, cands.size());
    auto climb = [&](Candidate& c, int steps) {
      double sigma = 0.05;
      VectorXd trial = c.q;
      for (int it = 0; it < steps; ++it) {
        trial = c.q;
        for (int j : arm.chain.q_indices)
          trial(j) = std::clamp(c.q(j) + sigma * rng.normal(), lo(j) + 1e-6, hi(j) - 1e-6);
        const double s = score(arm, side, trial);
        if (s >= c.score) {
          c.score = s;
          c.q = trial;
          sigma = std::min(0.3, sigma * 1.2);
        } else {
          sigma = std::max(0.002, sigma * 0.97);
        }
      }
    };
    for (std::size_t i = 0; i < few; ++i) climb(cands[i], climb_steps / 8);
    std::sort(cands.begin(), cands.begin() + static_cast<std::ptrdiff_t>(few),
              [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    climb(cands.front(), climb_steps);
    q = cands.front().q;
    return slack(arm, side, q);
  }
};

json vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json a = json::array();
  for (Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

double round_to(double v, double step) { return std::round(v / step) * step; }

}  // namespace

int main(int argc, char** argv) {
  const auto opt = examples::parse_options(
      argc, argv, "find_shelf_configurations",
      "Finds the Neutral, Bottom and Top configurations of the shelf experiment (thesis ch. 4.5.2)\n"
      "for the Easy and Hard shelves with motiongen's IK and a clearance-maximizing search, and\n"
      "writes them with their field and exact clearances (simulated Centauro model).",
      {{"write", "also write the configurations file here (e.g. examples/planning/shelf_configurations.json)", ""},
       {"climb-steps", "hill-climb steps per arm and pass (0: mode default)", "0"},
       {"neutral-z", "Neutral's tool-point height range lo,hi (m; the middle board is at 0.33-0.37)", "0.10,0.35"},
       {"exit-fraction", "part of the joint line from a cell configuration toward Neutral that should be free (0: not scored)", "0.3"}});
  try {
    const auto model = examples::centauro_planning_model();
    examples::ShelfWorld easy(model, examples::shelf_scene_file("shelf_easy"));
    examples::ShelfWorld hard(model, examples::shelf_scene_file("shelf_hard"));
    const double front_easy = 0.80, front_hard = 0.70;  // examples/scenes/README.md
    const auto& robot = easy.robot();

    Arm arms[2];
    const char* tips[2] = {"left_hand_tcp", "right_hand_tcp"};
    for (int a = 0; a < 2; ++a) {
      arms[a].chain = kinematics::make_chain(model, "torso_2", tips[a]);
      arms[a].frame = a;
      arms[a].sphere_on_arm.assign(static_cast<std::size_t>(robot.num_spheres()), 0);
      for (Index s = 0; s < robot.num_spheres(); ++s)
        for (int l = robot.sphere_link(s); l > 0; l = model.parent(l))
          if (model.q_index(l) >= 0 &&
              std::find(arms[a].chain.q_indices.begin(), arms[a].chain.q_indices.end(), model.q_index(l)) !=
                  arms[a].chain.q_indices.end()) {
            arms[a].sphere_on_arm[static_cast<std::size_t>(s)] = 1;
            break;
          }
    }

    int steps = std::stoi(opt.extra.at("climb-steps"));
    if (steps <= 0) steps = opt.pick(8000, 2000, 200);
    const int ik_seeds = opt.pick(96, 32, 8);
    {
      const std::string z = opt.extra.at("neutral-z");
      const auto comma = z.find(',');
      check(comma != std::string::npos, "--neutral-z: expected lo,hi, got '", z, "'");
      neutral_z_lo = std::stod(z.substr(0, comma));
      neutral_z_hi = std::stod(z.substr(comma + 1));
      check(neutral_z_lo < neutral_z_hi, "--neutral-z: lo must be below hi, got '", z, "'");
    }
    const double exit_fraction = std::stod(opt.extra.at("exit-fraction"));
    check(exit_fraction >= 0 && exit_fraction <= 1, "--exit-fraction must be in [0, 1], got ", exit_fraction);
    Rng rng(opt.seed);

    json file;
    file["format_version"] = 1;
    file["joints"] = json::array();
    for (int i = 0; i < model.nq(); ++i) file["joints"].push_back(model.joint_name(i));
    json clear;
    bool all_ok = true, all_exact = true;
    double worst_env_slack = std::numeric_limits<double>::infinity(), worst_self = worst_env_slack;
    std::cout << std::fixed << std::setprecision(4)
              << "shelf  config   field env/slack   static/slack      self   | exact env  static    self  | free "
                 "field exact | tool L (x y z)            tool R\n";
    auto measure = [&](const std::string& shelf, examples::ShelfWorld& w, Kind kind, const VectorXd& q) {
      const examples::ShelfClearances c = w.clearances(q);
      const Pose<double> XL = w.last_tool(0), XR = w.last_tool(1);
      all_ok = all_ok && c.field_free && c.exact_free;
      worst_env_slack = std::min(worst_env_slack, c.env_slack);
      worst_self = std::min(worst_self, c.self);
      all_exact = all_exact && c.exact_free;
      const auto link_of = [&](Index sphere) {
        return sphere < 0 ? std::string("-") : model.link_name(w.robot().sphere_link(sphere));
      };
      const std::string env_link = link_of(w.last()[0].closest_sphere), static_link = link_of(w.last()[1].closest_sphere),
                        self_link = link_of(w.last()[2].closest_sphere);
      std::cout << std::setw(5) << shelf << "  " << std::setw(7) << to_string(kind) << "  " << std::setw(7) << c.env
                << "/" << std::setw(7) << c.env_slack << "  " << std::setw(7) << c.static_body << "/" << std::setw(7)
                << c.static_slack << "  " << std::setw(7) << c.self << "  | " << std::setw(7) << c.exact_env << "  "
                << std::setw(7) << c.exact_static << "  " << std::setw(7) << c.exact_self << " |  " << c.field_free
                << "     " << c.exact_free << "   | " << XL.p.transpose() << "   " << XR.p.transpose() << "\n"
                << "        closest spheres on links: environment " << env_link << ", static body " << static_link
                << ", self " << self_link << "\n";
      file[shelf][to_string(kind)] = vec(q.unaryExpr([](double v) { return round_to(v, 1e-6); }));
      clear[shelf][to_string(kind)] = {
          {"field", {{"environment", c.env}, {"environment_slack", c.env_slack}, {"static_body", c.static_body},
                     {"static_body_slack", c.static_slack}, {"self", c.self}, {"outside_region", c.outside},
                     {"closest_links", {{"environment", env_link}, {"static_body", static_link}, {"self", self_link}}},
                     {"free", c.field_free}}},
          {"exact", {{"environment_fcl", c.exact_env}, {"static_body", c.exact_static}, {"self", c.exact_self},
                     {"free", c.exact_free}}},
          {"tool_points", {{"left_hand_tcp", vec(XL.p)}, {"right_hand_tcp", vec(XR.p)}}}};
    };

    VectorXd neutral = model.neutral_configuration();
    for (Kind kind : {Kind::kNeutral, Kind::kBottom, Kind::kTop}) {
      std::vector<std::pair<std::string, examples::ShelfWorld*>> targets;
      if (kind == Kind::kNeutral)
        targets = {{"neutral", nullptr}};
      else
        targets = {{"easy", &easy}, {"hard", &hard}};
      for (const auto& [label, world] : targets) {
        Search search{model, {}, {}, kind, ik_seeds, steps, 0, neutral, 0.03, 0.01, kind == Kind::kNeutral ? 0.0 : exit_fraction};
        // Neutral near the model's neutral joints; Bottom and Top near the Neutral found.
        if (world == nullptr) {
          search.worlds = {&easy, &hard};
          search.fronts = {front_easy, front_hard};
        } else {
          search.worlds = {world};
          search.fronts = {world == &easy ? front_easy : front_hard};
        }
        // Start from Neutral so the other arm is out of the shelf while one arm is searched.
        VectorXd q = neutral;
        double score_l = 0, score_r = 0;
        for (int pass = 0; pass < 3; ++pass) {
          const int a = pass == 1 ? 1 : 0;
          (a == 0 ? score_l : score_r) = search.improve(arms[a], a == 0 ? 1 : -1, q, rng);
          std::cout << "  pass " << pass << " (" << (a == 0 ? "left" : "right") << "): " << search.ik_converged << " of "
                    << ik_seeds << " IK solves converged\n";
        }
        std::cout << "  search " << to_string(kind) << " (" << label << "): arm scores (smallest slack, m) left "
                  << score_l << ", right " << score_r << "\n";
        if (kind == Kind::kNeutral) {
          neutral = q;
          measure("easy", easy, kind, q);
          measure("hard", hard, kind, q);
        } else {
          measure(label, *world, kind, q);
        }
      }
    }
    file["notes"] =
        "Shelf experiment (thesis ch. 4.5.2) on the 14-DoF Centauro planning model (torso_yaw locked at 0). "
        "Found by examples/planning/find_shelf_configurations.cpp (seed " +
        std::to_string(opt.seed) +
        "): IK to a tool-point box (fingers into the cell), then a clearance-maximizing hill climb. "
        "'clearances': field values are the padded spheres' clearance (1 cm padding) before the margin "
        "(environment 2 cm, static body 1 cm); exact values are the unpadded spheres against the exact scene "
        "(FCL), the static body's primitives and each other. Neutral is the same for Easy and Hard. "
        "Smallest environment slack (field clearance minus the 2 cm margin) over all six: " +
        std::to_string(worst_env_slack) + " m; smallest padded self clearance: " + std::to_string(worst_self) +
        " m (the upper-arm/elbow spheres, links 2 and 4: their padded spheres overlap in about half of the joint "
        "space); exactly free (unpadded): " + (all_exact ? "all" : "NOT all") + ".";
    file["clearances"] = clear;

    json summary = {{"all_field_free", all_ok}, {"all_exact_free", all_exact}, {"seed", opt.seed}, {"climb_steps", steps},
                    {"mode", examples::to_string(opt.mode)}, {"configurations", file}};
    std::ofstream(opt.out / "summary.json") << summary.dump(2) << "\n";
    std::ofstream(opt.out / "shelf_configurations.json") << file.dump(2) << "\n";
    if (!opt.extra.at("write").empty()) {
      std::ofstream(opt.extra.at("write")) << file.dump(2) << "\n";
      std::cout << "wrote " << opt.extra.at("write") << "\n";
    }
    std::cout << "wrote " << (opt.out / "shelf_configurations.json").string() << "; all field-free: " << all_ok << ", all exactly free: " << all_exact << "\n";
    // The deep-in-cell configurations cannot meet every field margin (the notes say by how much),
    // so the run fails only when one is not exactly free; a smoke run's short search need not be.
    return all_exact || opt.mode == examples::RunMode::kSmoke ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "find_shelf_configurations: " << e.what() << "\n";
    return 1;
  }
}
