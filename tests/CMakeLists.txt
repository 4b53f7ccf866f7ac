# GoogleTest suites: every folder tests/<module>/ is a module (found without a hand-kept list,
# cmake/MotiongenModules.cmake). A module's CMakeLists.txt calls motiongen_add_test_module, which
# builds two executables from the folder's files:
#   test_<module>       every test_*.cpp, ctest label `unit`
#   test_<module>_slow  every slow_*.cpp (training, convergence: seconds to minutes), label `slow`
# Tests are discovered as "<module>.<Suite>.<Test>". The sanitizer build runs `-L unit` only, and
# builds no slow suite (MOTIONGEN_BUILD_SLOW_TESTS=OFF).
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(motiongen_test_support STATIC support/alloc_counter.cpp)
target_include_directories(motiongen_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(motiongen_test_support PUBLIC motiongen motiongen_project_options GTest::gtest_main)
# Eigen's run-time malloc check: AllocationCounter guards switch it off (alloc_counter.hpp).
target_compile_definitions(motiongen_test_support PUBLIC EIGEN_RUNTIME_NO_MALLOC)

set(MOTIONGEN_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(MOTIONGEN_MODELS_DIR ${PROJECT_SOURCE_DIR}/examples/models)

function(_motiongen_test_executable TARGET MODULE LABEL)
  add_executable(${TARGET} ${ARGN})
  target_link_libraries(${TARGET} PRIVATE motiongen_test_support ${_libs})
  target_include_directories(${TARGET} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${TARGET} PRIVATE
    MOTIONGEN_TEST_DATA_DIR="${MOTIONGEN_TEST_DATA_DIR}" MOTIONGEN_MODELS_DIR="${MOTIONGEN_MODELS_DIR}")
  if(MOTIONGEN_UNITY_TESTS)
    set_target_properties(${TARGET} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${MOTIONGEN_UNITY_TEST_BATCH})
  endif()
  gtest_discover_tests(${TARGET} TEST_PREFIX "${MODULE}." PROPERTIES LABELS ${LABEL}
                       DISCOVERY_TIMEOUT 120)
  motiongen_register_target(tests ${TARGET})
endfunction()

# motiongen_add_test_module(MODULE [SOURCES ...] [LIBS ...]): SOURCES overrides the test_*.cpp
# glob (for a module that builds fewer files when an optional dependency is missing).
function(motiongen_add_test_module MODULE)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(_libs ${ARG_LIBS})
  if(ARG_SOURCES)
    set(_unit ${ARG_SOURCES})
  else()
    file(GLOB _unit CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
  endif()
  file(GLOB _slow CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slow_*.cpp)
  if(NOT _unit AND NOT _slow)
    message(FATAL_ERROR "tests/${MODULE}/ has no test_*.cpp or slow_*.cpp file")
  endif()
  if(_unit)
    _motiongen_test_executable(test_${MODULE} ${MODULE} unit ${_unit})
  endif()
  if(_slow AND MOTIONGEN_BUILD_SLOW_TESTS)
    _motiongen_test_executable(test_${MODULE}_slow ${MODULE} slow ${_slow})
  endif()
endfunction()

include(MotiongenModules)
motiongen_add_module_folders(KIND tests IGNORE support data packaging)
