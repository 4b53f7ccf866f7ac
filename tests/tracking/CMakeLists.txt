# tracking: functional trajectories (the generator's checks and rejection counts), execution on a
# plant and the metrics of eq. 2.9-2.11 against hand-computed values.
if(TARGET motiongen_urdf)
  motiongen_add_test_module(tracking LIBS GTest::gmock motiongen_urdf)
else()
  motiongen_skip_module("needs urdfdom (Debian liburdfdom-dev) for the Baxter model")
endif()
