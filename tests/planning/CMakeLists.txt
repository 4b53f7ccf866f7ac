# planning: the generic STOMP core, the cost components, the trajectory problem and its exact
# validation (FCL), and problem files read against the Centauro model (thesis ch. 4.3-4.5).
if(TARGET motiongen_scene AND TARGET motiongen_urdf AND TARGET motiongen_fcl)
  motiongen_add_test_module(planning LIBS GTest::gmock motiongen_scene motiongen_urdf motiongen_fcl)
else()
  motiongen_skip_module("needs nlohmann/json (Debian nlohmann-json3-dev), urdfdom (liburdfdom-dev) and FCL (libfcl-dev)")
endif()
