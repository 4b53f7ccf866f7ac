# Kinematics tests. KDL (Debian liborocos-kdl-dev) is the independent cross-check; it is linked
# here and in benchmarks/ only, never in headers or examples. Its chains are built from the
# urdfdom model in test code (kdl_parser drags in ROS).
find_package(orocos_kdl REQUIRED)
if(TARGET motiongen_urdf)
  motiongen_add_test_module(kinematics LIBS GTest::gmock motiongen_urdf ${orocos_kdl_LIBRARIES})
else()
  message(STATUS "motiongen: tests/kinematics without urdfdom: test_model.cpp only")
  motiongen_add_test_module(kinematics SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_model.cpp LIBS GTest::gmock)
endif()
