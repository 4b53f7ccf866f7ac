// Umbrella header of motiongen::collision (distance fields).
#pragma once

#include "motiongen/collision/edt.hpp"
#include "motiongen/collision/primitives.hpp"
#include "motiongen/collision/sdf.hpp"
#include "motiongen/collision/voxel_grid.hpp"
#include "motiongen/collision/voxel_sdf.hpp"
