# Planning examples of the shelf experiment (thesis ch. 4.5.2).
if(NOT (TARGET motiongen_urdf AND TARGET motiongen_scene AND TARGET motiongen_fcl))
  motiongen_skip_module("needs the urdf, scene and fcl components")
  return()
endif()

motiongen_add_example(find_shelf_configurations SOURCES find_shelf_configurations.cpp
                      LIBS motiongen_urdf motiongen_scene motiongen_fcl)
