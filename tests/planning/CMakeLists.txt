# planning: the generic STOMP core, the cost components, the trajectory problem, problem files and
# validation (thesis ch. 4.3-4.5).
motiongen_add_test_module(planning LIBS GTest::gmock motiongen_urdf motiongen_scene motiongen_fcl)
