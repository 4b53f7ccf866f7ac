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
add_library(motiongen_example_ompl INTERFACE)
# SYSTEM: OMPL's and Boost's headers are not held to the project's -Werror.
target_include_directories(motiongen_example_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(motiongen_example_ompl INTERFACE ${OMPL_LIBRARIES})
motiongen_add_example(ompl_shelf_check SOURCES ompl_shelf_check.cpp
                      LIBS motiongen_urdf motiongen_scene motiongen_fcl motiongen_example_ompl)
