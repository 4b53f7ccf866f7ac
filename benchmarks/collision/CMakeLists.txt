motiongen_add_benchmark(bench_collision_sdf SOURCES bench_collision_sdf.cpp)
if(TARGET motiongen_urdf AND TARGET motiongen_scene AND TARGET motiongen_fcl)
  motiongen_add_benchmark(bench_collision_report SOURCES bench_collision_report.cpp
                          LIBS motiongen_urdf motiongen_scene motiongen_fcl)
endif()
