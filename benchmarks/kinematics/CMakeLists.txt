if(TARGET motiongen_urdf AND orocos_kdl_FOUND)
  motiongen_add_benchmark(bench_kinematics SOURCES bench_kinematics.cpp
                          LIBS motiongen_urdf ${orocos_kdl_LIBRARIES})
  target_include_directories(bench_kinematics PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  # A plain program printing a table (the TRAC-IK protocol), not a Google Benchmark; portable
  # flags because it instantiates KDL's LMA solver (both libraries then run with the same flags).
  motiongen_add_benchmark(bench_kinematics_ik_protocol PLAIN PORTABLE SOURCES bench_kinematics_ik_protocol.cpp
                          LIBS motiongen_urdf ${orocos_kdl_LIBRARIES})
  target_include_directories(bench_kinematics_ik_protocol PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
else()
  motiongen_skip_module("needs urdfdom and KDL (Debian liburdfdom-dev, liborocos-kdl-dev)")
endif()
