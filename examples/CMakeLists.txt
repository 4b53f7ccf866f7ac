# Example binaries: one per experiment, in examples/<module>/ (found without a hand-kept list,
# cmake/MotiongenModules.cmake). Each is registered with ctest as "<name>.smoke" (label
# `example`), which runs it with --smoke and checks its summary.json. Shared files: common/
# (command line, robots, timing, plots), models/ (robot descriptions), scenes/ (scene files).
set(MOTIONGEN_EXAMPLE_MODELS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/models)
find_package(nlohmann_json 3 REQUIRED)  # every example writes summary.json

function(motiongen_add_example NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;SMOKE_ARGS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  # The module folder (its own helpers) and examples/ (common/) are on the include path.
  target_include_directories(${NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
  target_link_libraries(${NAME} PRIVATE motiongen motiongen_project_options nlohmann_json::nlohmann_json ${ARG_LIBS})
  # MOTIONGEN_EXAMPLES_DIR: where common/plot.hpp finds the examples' matplotlib scripts.
  target_compile_definitions(${NAME} PRIVATE MOTIONGEN_MODELS_DIR="${MOTIONGEN_EXAMPLE_MODELS_DIR}"
                                             MOTIONGEN_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  if(MOTIONGEN_BUILD_TESTS)
    add_test(NAME ${NAME}.smoke
             COMMAND ${NAME} --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/${NAME} ${ARG_SMOKE_ARGS})
    set_tests_properties(${NAME}.smoke PROPERTIES LABELS example TIMEOUT 300 SKIP_RETURN_CODE 77)
  endif()
  motiongen_register_target(examples ${NAME})
endfunction()

include(MotiongenModules)
motiongen_add_module_folders(KIND examples IGNORE common models scenes)
