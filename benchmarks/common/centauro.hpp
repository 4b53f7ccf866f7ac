// The Centauro planning model the collision and planning benchmarks share (thesis ch. 4.5.1):
// examples/models/centauro/centauro.urdf with torso_yaw locked at 0 (14 arm joints), loaded once.
#pragma once

#include <string>

#include "motiongen/kinematics/urdf.hpp"

namespace motiongen::bench {

inline const kinematics::Model<double>& centauro() {
  static const kinematics::Model<double> model =
      kinematics::ModelBuilder<double>(
          kinematics::load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/centauro/centauro.urdf"))
          .lock_joints({{"torso_yaw", 0.0}})
          .build();
  return model;
}

}  // namespace motiongen::bench
