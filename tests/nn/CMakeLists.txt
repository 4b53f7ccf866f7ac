# nn (learning core).
motiongen_add_test_module(nn LIBS GTest::gmock)
