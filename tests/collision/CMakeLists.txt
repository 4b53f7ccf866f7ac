# collision: distance fields, robot spheres, self-collision and the collision report.
motiongen_add_test_module(collision LIBS GTest::gmock motiongen_urdf)
