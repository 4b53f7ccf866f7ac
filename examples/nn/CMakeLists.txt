# An empty MOTIONGEN_DATA_DIR points at a folder that does not exist: the smoke run exits 77 and
# ctest shows it as SKIPPED (an empty --data value would be an argument error instead).
if(MOTIONGEN_DATA_DIR)
  set(_nn_sysid_data ${MOTIONGEN_DATA_DIR})
else()
  set(_nn_sysid_data ${CMAKE_CURRENT_BINARY_DIR}/no-sysid-data)
endif()
motiongen_add_example(sysid_benchmarks SOURCES sysid_benchmarks.cpp SMOKE_ARGS --data ${_nn_sysid_data})
motiongen_add_example(duffing_feedback SOURCES duffing_feedback.cpp)
