# core: Rng (with golden values), so3 / pose error, JointTrajectory, filters, Plant concept, and the
# allocation counter the other modules' tests rely on.
motiongen_add_test_module(core LIBS GTest::gmock)
