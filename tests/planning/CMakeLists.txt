# planning: problem files (problem.hpp, problem_file.hpp) read against the Centauro model.
if(TARGET motiongen_scene AND TARGET motiongen_urdf)
  motiongen_add_test_module(planning LIBS GTest::gmock motiongen_scene motiongen_urdf)
else()
  motiongen_skip_module("needs nlohmann/json (Debian nlohmann-json3-dev) and urdfdom (liburdfdom-dev)")
endif()
