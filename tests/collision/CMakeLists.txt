# collision: distance fields. Two TUs (analytic fields + EDT, voxel fields + conformance) so they
# compile in parallel on two cores.
motiongen_add_test_module(collision
  SOURCES test_sdf_analytic.cpp test_sdf_voxel.cpp
  LIBS GTest::gmock)
target_include_directories(test_collision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
