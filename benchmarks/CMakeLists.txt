# Google Benchmark microbenchmarks, benchmarks/<module>/bench_<module>_<thing>.cpp, one binary
# each (module folders found without a hand-kept list, cmake/MotiongenModules.cmake).
find_package(benchmark REQUIRED)
find_package(orocos_kdl QUIET)  # peer for kinematics and dynamics benchmarks (never in headers)

# motiongen_add_benchmark(NAME SOURCES ... [LIBS ...] [PLAIN] [PORTABLE]): PLAIN is a program
# printing a table, not a Google Benchmark; PORTABLE builds without -march=native
# (motiongen_portable_options).
function(motiongen_add_benchmark NAME)
  cmake_parse_arguments(ARG "PLAIN;PORTABLE" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  if(ARG_PORTABLE)
    target_link_libraries(${NAME} PRIVATE motiongen motiongen_portable_options ${ARG_LIBS})
  else()
    target_link_libraries(${NAME} PRIVATE motiongen motiongen_project_options ${ARG_LIBS})
  endif()
  if(NOT ARG_PLAIN)
    target_link_libraries(${NAME} PRIVATE benchmark::benchmark)
  endif()
  target_compile_definitions(${NAME} PRIVATE MOTIONGEN_MODELS_DIR="${PROJECT_SOURCE_DIR}/examples/models")
  target_include_directories(${NAME} PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)  # common/
  motiongen_register_target(benchmarks ${NAME})
endfunction()

include(MotiongenModules)
motiongen_add_module_folders(KIND benchmarks IGNORE common)
