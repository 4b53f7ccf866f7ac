# core: Rng, so3 / pose error, JointTrajectory, filters, Plant concept; debug assertions (a small
# TU of its own, since it forces MOTIONGEN_ASSERT on). Split so that the Eigen-heavy ones (so3,
# trajectory + filters) compile in parallel on two cores.
motiongen_add_test_module(core
  SOURCES test_rng_plant.cpp test_so3.cpp test_trajectory_filters.cpp test_error.cpp
  LIBS GTest::gmock)
