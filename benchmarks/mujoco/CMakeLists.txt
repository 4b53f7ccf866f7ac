# The MuJoCo bridge: the raw mj_step rate of the InvertedPendulum model beside the environment's
# step rate (two physics steps each), from the same run.
if(TARGET motiongen_mujoco)
  motiongen_add_benchmark(bench_mujoco SOURCES bench_mujoco.cpp LIBS motiongen_mujoco)
else()
  motiongen_skip_module("needs MuJoCo (Debian libmujoco-dev libqhull-dev libopengl-dev)")
endif()
