if(TARGET motiongen_scene)
  motiongen_add_test_module(scene SOURCES test_scene_file.cpp test_mesh_fill.cpp LIBS motiongen_scene)
endif()
