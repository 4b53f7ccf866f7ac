# mujoco: the MuJoCo bridge (sim/mujoco/): load errors, name lookups, stepping under a control
# period (free fall against ½gt²), PD control, contacts and sensors, divergence and engine errors
# as flags and Errors, no allocation in a step, and Gymnasium's InvertedPendulum-v4 task.
if(TARGET motiongen_mujoco)
  motiongen_add_test_module(mujoco LIBS GTest::gmock motiongen_mujoco)
else()
  motiongen_skip_module("needs MuJoCo (Debian libmujoco-dev libqhull-dev libopengl-dev)")
endif()
