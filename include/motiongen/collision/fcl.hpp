// Exact checks with FCL 0.7 and libccd 2.1 (component motiongen::fcl): everything at once.
//
//   fcl_scene.hpp              FclScene, FclSphereSet (an ExactChecker); needs FCL
//   ccd_hull.hpp               ConvexHull, hulls_intersect, hull_penetration; needs libccd
//   trajectory_validation.hpp  validate_trajectory over any ExactChecker; Eigen only
#pragma once

#include "motiongen/collision/ccd_hull.hpp"
#include "motiongen/collision/fcl_scene.hpp"
#include "motiongen/collision/trajectory_validation.hpp"
