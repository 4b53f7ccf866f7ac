# One GoogleTest executable per module (tests/<module>/CMakeLists.txt calls
# motiongen_add_test_module), discovered as "<module>.<Suite>.<Test>" with the ctest label `unit`.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(motiongen_test_support STATIC support/alloc_counter.cpp)
target_include_directories(motiongen_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(motiongen_test_support PUBLIC motiongen motiongen_project_options GTest::gtest_main)

set(MOTIONGEN_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(MOTIONGEN_MODELS_DIR ${PROJECT_SOURCE_DIR}/examples/models)

function(motiongen_add_test_module MODULE)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(test_${MODULE} ${ARG_SOURCES})
  target_link_libraries(test_${MODULE} PRIVATE motiongen_test_support ${ARG_LIBS})
  target_compile_definitions(test_${MODULE} PRIVATE
    MOTIONGEN_TEST_DATA_DIR="${MOTIONGEN_TEST_DATA_DIR}" MOTIONGEN_MODELS_DIR="${MOTIONGEN_MODELS_DIR}")
  gtest_discover_tests(test_${MODULE} TEST_PREFIX "${MODULE}." PROPERTIES LABELS unit
                       DISCOVERY_TIMEOUT 120)
endfunction()

foreach(_module core kinematics collision scene fcl nn)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_module}/CMakeLists.txt)
    add_subdirectory(${_module})
  endif()
endforeach()
