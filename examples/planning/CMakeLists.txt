# Planning examples. The OMPL baseline of the shelf experiment (thesis ch. 4.5.2) links OMPL,
# which is for comparisons only and never reaches include/motiongen. Debian's omplConfig.cmake
# (libompl-dev 1.5.2) defines variables, not targets: OMPL_INCLUDE_DIRS and OMPL_LIBRARIES (the
# latter with the Boost libraries and ODE it was built with).
if(NOT (TARGET motiongen_urdf AND TARGET motiongen_scene AND TARGET motiongen_fcl))
  motiongen_skip_module("needs the urdf, scene and fcl components")
  return()
endif()

# The configuration finder needs no OMPL.
motiongen_add_example(find_shelf_configurations SOURCES find_shelf_configurations.cpp
                      LIBS motiongen_urdf motiongen_scene motiongen_fcl)

find_package(ompl CONFIG QUIET)
if(NOT OMPL_FOUND)
  message(STATUS "motiongen: ompl_shelf_check skipped: OMPL not found (Debian: apt-get install libompl-dev "
                 "libboost-serialization-dev libboost-filesystem-dev libboost-system-dev)")
  return()
endif()
# The OMPL call in its own shared library, built without -march=native like libompl (SSE2) and
# with hidden inline symbols: OMPL's inline Eigen code then allocates with the library's alignment,
# not with the AVX-512 alignment of the rest of the example (ompl_baseline.hpp).
add_library(motiongen_example_ompl SHARED ompl_baseline.cpp)
set_target_properties(motiongen_example_ompl PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# SYSTEM: OMPL's and Boost's headers are not held to the project's -Werror.
target_include_directories(motiongen_example_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_include_directories(motiongen_example_ompl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motiongen_example_ompl PRIVATE motiongen_portable_options ${OMPL_LIBRARIES} PUBLIC motiongen)
motiongen_add_example(ompl_shelf_check SOURCES ompl_shelf_check.cpp
                      LIBS motiongen_urdf motiongen_scene motiongen_fcl motiongen_example_ompl)
motiongen_add_example(centauro_shelf SOURCES centauro_shelf.cpp SMOKE_ARGS --two-threads 0
                      LIBS motiongen_urdf motiongen_scene motiongen_fcl motiongen_example_ompl)
# The examples' own Eigen instantiations stay hidden, so the dynamic linker cannot bind libompl's
# calls to them (AVX-512 alignment) instead of libompl's own (SSE2).
set_target_properties(centauro_shelf ompl_shelf_check PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# A problem file planned with no C++ (centauro_shelf --problem): one of the shelf problems.
if(MOTIONGEN_BUILD_TESTS)
  add_test(NAME centauro_shelf.problem
           COMMAND centauro_shelf --smoke --time-limit 10
                   --problem ${CMAKE_CURRENT_SOURCE_DIR}/problems/shelf_easy_neutral_bottom.json
                   --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/centauro_shelf_problem)
  set_tests_properties(centauro_shelf.problem PROPERTIES LABELS example TIMEOUT 300)
endif()
