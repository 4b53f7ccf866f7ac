# A downstream project, built by .ci/run in two ways:
#   MOTIONGEN_CONSUMER_MODE=installed     find_package(motiongen CONFIG REQUIRED COMPONENTS urdf scene fcl mujoco)
#   MOTIONGEN_CONSUMER_MODE=subdirectory  add_subdirectory(<motiongen source>)
cmake_minimum_required(VERSION 3.22)
project(motiongen_consumer LANGUAGES CXX)

set(MOTIONGEN_CONSUMER_MODE "installed" CACHE STRING "installed or subdirectory")
if(MOTIONGEN_CONSUMER_MODE STREQUAL "installed")
  find_package(motiongen 0.1 CONFIG REQUIRED COMPONENTS urdf)
  # A component that does not exist must be reported, not silently ignored.
  find_package(motiongen CONFIG QUIET COMPONENTS no_such_component)
  if(motiongen_FOUND)
    message(FATAL_ERROR "find_package(motiongen COMPONENTS no_such_component) should fail")
  endif()
  find_package(motiongen 0.1 CONFIG REQUIRED COMPONENTS urdf scene fcl mujoco)
elseif(MOTIONGEN_CONSUMER_MODE STREQUAL "subdirectory")
  set(MOTIONGEN_SOURCE_DIR "" CACHE PATH "motiongen source tree")
  add_subdirectory(${MOTIONGEN_SOURCE_DIR} motiongen)
else()
  message(FATAL_ERROR "MOTIONGEN_CONSUMER_MODE must be installed or subdirectory")
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE motiongen::urdf)

# Scene files (nlohmann/json) and exact checks (FCL, libccd) through their components.
add_executable(consumer_collision collision_main.cpp)
target_link_libraries(consumer_collision PRIVATE motiongen::scene motiongen::fcl)

# The learning core with the consumer's flags and warnings as errors (no -march=native).
add_executable(consumer_nn nn_main.cpp)
target_link_libraries(consumer_nn PRIVATE motiongen::motiongen)
target_compile_options(consumer_nn PRIVATE -Wall -Wextra -Wpedantic -Werror)

# MuJoCo (found again through the package's find_dependency(mujoco)) through its component.
add_executable(consumer_mujoco mujoco_main.cpp)
target_link_libraries(consumer_mujoco PRIVATE motiongen::mujoco)
target_compile_options(consumer_mujoco PRIVATE -Wall -Wextra -Wpedantic -Werror)
