cmake_minimum_required(VERSION 3.22)
project(motiongen VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 toolkit for learned and optimized manipulator motion generation")

# Top-level build or add_subdirectory(): tests, examples and benchmarks are on by default only at
# the top level, so a downstream project that adds motiongen as a subdirectory gets the targets only.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MOTIONGEN_TOP_LEVEL ON)
else()
  set(MOTIONGEN_TOP_LEVEL OFF)
endif()

option(MOTIONGEN_BUILD_TESTS "Build the GoogleTest suites" ${MOTIONGEN_TOP_LEVEL})
option(MOTIONGEN_BUILD_SLOW_TESTS "Also build the slow_*.cpp suites (label slow; the sanitizer build, which never runs them, turns this off)" ON)
option(MOTIONGEN_BUILD_EXAMPLES "Build the example binaries" ${MOTIONGEN_TOP_LEVEL})
option(MOTIONGEN_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ${MOTIONGEN_TOP_LEVEL})
option(MOTIONGEN_NATIVE "Add -march=native to project targets (never to the exported interface)" ON)
option(MOTIONGEN_SANITIZE "Build project targets with ASan + UBSan" OFF)
# Unity builds of the test executables: a module's test files compiled in batches of
# MOTIONGEN_UNITY_TEST_BATCH, so that the templates they share are instantiated (and, under the
# sanitizers, instrumented) once per batch instead of once per file. CI's sanitizer build turns it
# on; its Release build keeps it off, so every test file is also checked to compile on its own.
option(MOTIONGEN_UNITY_TESTS "Compile each test executable's files in unity batches" OFF)
set(MOTIONGEN_UNITY_TEST_BATCH 4 CACHE STRING "Test files per unity batch (with MOTIONGEN_UNITY_TESTS)")
option(MOTIONGEN_INSTALL "Generate install rules" ${MOTIONGEN_TOP_LEVEL})
option(MOTIONGEN_WITH_URDF "Fail if urdfdom (component motiongen::urdf) is missing" OFF)
option(MOTIONGEN_WITH_FCL "Fail if FCL or libccd (component motiongen::fcl) is missing" OFF)
option(MOTIONGEN_WITH_SCENE "Fail if nlohmann/json (component motiongen::scene) is missing" OFF)
option(MOTIONGEN_WITH_MUJOCO "Fail if MuJoCo (component motiongen::mujoco) is missing" OFF)
set(MOTIONGEN_DATA_DIR "$ENV{MOTIONGEN_DATA_DIR}" CACHE PATH
    "Folder with the public system-identification datasets (shared/data); empty skips those tests")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(MotiongenDependencies)

# ---- Exported interface targets --------------------------------------------------------------
# motiongen::motiongen needs Eigen only; each component links one optional dependency.
add_library(motiongen INTERFACE)
add_library(motiongen::motiongen ALIAS motiongen)
target_include_directories(motiongen INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(motiongen INTERFACE cxx_std_20)
target_link_libraries(motiongen INTERFACE Eigen3::Eigen Threads::Threads)
set(MOTIONGEN_EXPORTED_TARGETS motiongen)
set(MOTIONGEN_AVAILABLE_COMPONENTS "")

# motiongen_component(NAME DEPENDENCIES...): the INTERFACE target motiongen::NAME linking
# motiongen and the dependencies, exported in its own set (MotiongenInstall.cmake).
macro(motiongen_component NAME)
  add_library(motiongen_${NAME} INTERFACE)
  add_library(motiongen::${NAME} ALIAS motiongen_${NAME})
  set_target_properties(motiongen_${NAME} PROPERTIES EXPORT_NAME ${NAME})
  target_link_libraries(motiongen_${NAME} INTERFACE motiongen ${ARGN})
  list(APPEND MOTIONGEN_EXPORTED_TARGETS motiongen_${NAME})
  list(APPEND MOTIONGEN_AVAILABLE_COMPONENTS ${NAME})
endmacro()

if(MOTIONGEN_HAVE_URDF)
  motiongen_component(urdf urdfdom::urdfdom_model)  # kinematics/urdf.hpp
endif()
if(MOTIONGEN_HAVE_FCL)
  motiongen_component(fcl fcl ccd)  # collision/fcl.hpp: exact checks with FCL 0.7 and libccd 2.1
endif()
if(MOTIONGEN_HAVE_SCENE)
  motiongen_component(scene nlohmann_json::nlohmann_json)  # collision/scene_file.hpp: JSON scene files
endif()
if(MOTIONGEN_HAVE_MUJOCO)
  motiongen_component(mujoco mujoco::mujoco)  # sim/mujoco/*.hpp: MuJoCo 2.2.2 models, environments, tasks
endif()

# ---- Options for project targets only (tests, examples, benchmarks) ---------------------------
# motiongen_portable_options: warnings and sanitizers; motiongen_project_options adds the native
# flags. A target that instantiates KDL classes with Eigen members beyond fixed-size alignment
# (ChainIkSolverPos_LMA embeds Eigen's LDLT and JacobiSVD) must use the portable set: Debian's
# KDL is built for SSE2, and those classes' layout differs under -march=native (heap corruption
# seen here).
add_library(motiongen_portable_options INTERFACE)
target_compile_options(motiongen_portable_options INTERFACE -Wall -Wextra -Wpedantic -Werror)
if(MOTIONGEN_SANITIZE)
  target_compile_options(motiongen_portable_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g1)
  target_link_options(motiongen_portable_options INTERFACE -fsanitize=address,undefined)
  # -O1 turns on flow analysis whose false positives GCC 12 reports under ASan.
  target_compile_options(motiongen_portable_options INTERFACE -Wno-error=maybe-uninitialized)
endif()
add_library(motiongen_project_options INTERFACE)
target_link_libraries(motiongen_project_options INTERFACE motiongen_portable_options)
if(MOTIONGEN_NATIVE)
  # Debian's KDL and FCL are built for 16-byte Eigen alignment: every native-built target
  # must agree with them, or objects crossing the library boundary are misaligned (segfault).
  target_compile_options(motiongen_project_options INTERFACE -march=native)
  target_compile_definitions(motiongen_project_options INTERFACE EIGEN_MAX_ALIGN_BYTES=16)
  # GCC 12 raises false positives inside its AVX-512 headers: keep them visible, not fatal.
  target_compile_options(motiongen_project_options INTERFACE
    -Wno-error=array-bounds -Wno-error=maybe-uninitialized -Wno-error=uninitialized
    -Wno-error=stringop-overflow)
endif()

if(MOTIONGEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MOTIONGEN_BUILD_EXAMPLES)
  if(MOTIONGEN_BUILD_TESTS)
    enable_testing()
  endif()
  add_subdirectory(examples)
endif()
if(MOTIONGEN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(MOTIONGEN_INSTALL)
  include(MotiongenInstall)
endif()
