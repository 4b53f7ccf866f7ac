# collision: distance fields, robot spheres, self-collision and the collision report. Three TUs
# (analytic fields + EDT, voxel fields + conformance, robot collision) compile in parallel.
motiongen_add_test_module(collision
  SOURCES test_sdf_analytic.cpp test_sdf_voxel.cpp test_robot_collision.cpp
  LIBS GTest::gmock motiongen_urdf)
target_include_directories(test_collision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
