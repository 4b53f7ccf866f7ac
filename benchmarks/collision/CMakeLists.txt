# With the scene-file reader the shelf scene is read from examples/scenes; without, built in code.
if(TARGET motiongen_scene)
  motiongen_add_benchmark(bench_collision_sdf SOURCES bench_collision_sdf.cpp LIBS motiongen_scene)
  target_compile_definitions(bench_collision_sdf PRIVATE MOTIONGEN_BENCH_SCENE_FILE=1)
else()
  motiongen_add_benchmark(bench_collision_sdf SOURCES bench_collision_sdf.cpp)
endif()
if(TARGET motiongen_urdf AND TARGET motiongen_scene AND TARGET motiongen_fcl)
  motiongen_add_benchmark(bench_collision_report SOURCES bench_collision_report.cpp
                          LIBS motiongen_urdf motiongen_scene motiongen_fcl)
endif()
