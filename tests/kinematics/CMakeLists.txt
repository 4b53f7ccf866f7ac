# Kinematics tests. KDL (Debian liborocos-kdl-dev) is the independent cross-check; it is linked
# here and in benchmarks/ only, never in headers or examples. Its chains are built from the
# urdfdom model in test code (kdl_parser drags in ROS).
find_package(orocos_kdl REQUIRED)
set(_sources test_model.cpp)
set(_libs GTest::gmock)
if(TARGET motiongen_urdf)
  list(APPEND _sources test_urdf.cpp test_kdl.cpp test_dynamics.cpp test_ik.cpp test_cast.cpp)
  list(APPEND _libs motiongen_urdf ${orocos_kdl_LIBRARIES})
endif()
motiongen_add_test_module(kinematics SOURCES ${_sources} LIBS ${_libs})
