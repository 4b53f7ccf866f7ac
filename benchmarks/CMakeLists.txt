# Google Benchmark microbenchmarks, bench_<module>_<thing>.cpp, one binary each.
find_package(benchmark REQUIRED)
find_package(orocos_kdl QUIET)  # peer for kinematics and dynamics benchmarks (never in headers)

function(motiongen_add_benchmark NAME)
  cmake_parse_arguments(ARG "PLAIN;PORTABLE" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  if(ARG_PORTABLE)  # no -march=native (see motiongen_portable_options)
    target_link_libraries(${NAME} PRIVATE motiongen motiongen_portable_options ${ARG_LIBS})
  else()
    target_link_libraries(${NAME} PRIVATE motiongen motiongen_project_options ${ARG_LIBS})
  endif()
  if(NOT ARG_PLAIN)
    target_link_libraries(${NAME} PRIVATE benchmark::benchmark)
  endif()
  target_compile_definitions(${NAME} PRIVATE MOTIONGEN_MODELS_DIR="${PROJECT_SOURCE_DIR}/examples/models")
endfunction()

# ---- benchmarks (each block owned by one module) ----

# ---- nn (learning core) ----
motiongen_add_benchmark(bench_nn_core SOURCES bench_nn_core.cpp)
# ---- end nn ----

# ---- kinematics ----
if(TARGET motiongen_urdf AND orocos_kdl_FOUND)
  motiongen_add_benchmark(bench_kinematics SOURCES bench_kinematics.cpp
                          LIBS motiongen_urdf ${orocos_kdl_LIBRARIES})
  target_include_directories(bench_kinematics PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  # A plain program printing a table (the TRAC-IK protocol), not a Google Benchmark; portable
  # flags because it instantiates KDL's LMA solver (both libraries then run with the same flags).
  motiongen_add_benchmark(bench_kinematics_ik_protocol PLAIN PORTABLE SOURCES bench_kinematics_ik_protocol.cpp
                          LIBS motiongen_urdf ${orocos_kdl_LIBRARIES})
  target_include_directories(bench_kinematics_ik_protocol PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
# ---- end kinematics ----

# ---- collision ----
motiongen_add_benchmark(bench_collision_sdf SOURCES bench_collision_sdf.cpp)
if(TARGET motiongen_urdf AND TARGET motiongen_scene AND TARGET motiongen_fcl)
  motiongen_add_benchmark(bench_collision_report SOURCES bench_collision_report.cpp
                          LIBS motiongen_urdf motiongen_scene motiongen_fcl)
endif()
# ---- end collision ----
