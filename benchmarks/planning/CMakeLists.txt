# The planner's hot paths on Centauro in the shelf scene (thesis ch. 4.5.2).
if(TARGET motiongen_urdf AND TARGET motiongen_scene)
  motiongen_add_benchmark(bench_planning SOURCES bench_planning.cpp LIBS motiongen_urdf motiongen_scene)
  target_compile_definitions(bench_planning PRIVATE MOTIONGEN_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endif()
