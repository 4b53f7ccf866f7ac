// Umbrella header of motiongen::collision (Eigen only; scene_file.hpp needs nlohmann/json and
// fcl.hpp (fcl_scene.hpp, ccd_hull.hpp) needs FCL and libccd, so they are included on their own).
#pragma once

#include "motiongen/collision/edt.hpp"
#include "motiongen/collision/primitives.hpp"
#include "motiongen/collision/sdf.hpp"
#include "motiongen/collision/voxel_grid.hpp"
#include "motiongen/collision/voxel_sdf.hpp"
#include "motiongen/collision/checking_density.hpp"
#include "motiongen/collision/sphere_robot.hpp"
#include "motiongen/collision/self_collision.hpp"
#include "motiongen/collision/static_body.hpp"
#include "motiongen/collision/collision_parts.hpp"
#include "motiongen/collision/collision_report.hpp"
#include "motiongen/collision/trajectory_validation.hpp"
#include "motiongen/collision/mesh_fill.hpp"
#include "motiongen/collision/scene.hpp"
#include "motiongen/collision/scene_field.hpp"
