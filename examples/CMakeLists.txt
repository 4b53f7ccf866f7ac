# Example binaries: one per experiment. Each is registered with ctest as "<name>.smoke"
# (label `example`), which runs it with --smoke and checks its summary.json.
set(MOTIONGEN_EXAMPLE_MODELS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/models)

function(motiongen_add_example NAME)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;SMOKE_ARGS" ${ARGN})
  add_executable(${NAME} ${ARG_SOURCES})
  target_include_directories(${NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${NAME} PRIVATE motiongen motiongen_project_options ${ARG_LIBS})
  target_compile_definitions(${NAME} PRIVATE MOTIONGEN_MODELS_DIR="${MOTIONGEN_EXAMPLE_MODELS_DIR}")
  if(MOTIONGEN_BUILD_TESTS)
    add_test(NAME ${NAME}.smoke
             COMMAND ${NAME} --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/${NAME} ${ARG_SMOKE_ARGS})
    set_tests_properties(${NAME}.smoke PROPERTIES LABELS example TIMEOUT 300 SKIP_RETURN_CODE 77)
  endif()
endfunction()

# ---- examples (each block owned by one module) ----
find_package(nlohmann_json 3 REQUIRED)

# ---- kinematics ----
if(TARGET motiongen_urdf)
  motiongen_add_example(models_kinematics SOURCES models_kinematics.cpp
                        LIBS motiongen_urdf nlohmann_json::nlohmann_json)
endif()
# ---- end kinematics ----

# ---- nn (learning core) ----
# An empty MOTIONGEN_DATA_DIR points at a folder that does not exist: the smoke run exits 77 and
# ctest shows it as SKIPPED (an empty --data value would be an argument error instead).
if(MOTIONGEN_DATA_DIR)
  set(_nn_sysid_data ${MOTIONGEN_DATA_DIR})
else()
  set(_nn_sysid_data ${CMAKE_CURRENT_BINARY_DIR}/no-sysid-data)
endif()
motiongen_add_example(sysid_benchmarks SOURCES sysid_benchmarks.cpp LIBS nlohmann_json::nlohmann_json
                      SMOKE_ARGS --data ${_nn_sysid_data})
# ---- end nn ----

# ---- collision ----
if(TARGET motiongen_urdf AND TARGET motiongen_scene AND TARGET motiongen_fcl)
  motiongen_add_example(scene_sdf SOURCES scene_sdf.cpp
                        LIBS motiongen_urdf motiongen_scene motiongen_fcl nlohmann_json::nlohmann_json)
endif()
# ---- end collision ----
