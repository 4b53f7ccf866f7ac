# Tracking examples (thesis ch. 2): supervised reference correction on the simulated
# flexible-joint Baxter arm. Needs urdfdom for the Baxter links.
if(NOT TARGET motiongen_urdf)
  motiongen_skip_module("needs the urdf component (Debian liburdfdom-dev)")
  return()
endif()
motiongen_add_example(baxter_tracking_supervised SOURCES baxter_tracking_supervised.cpp LIBS motiongen_urdf)
