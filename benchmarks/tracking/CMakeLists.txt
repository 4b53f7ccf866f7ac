# The simulated plant and the correction pipeline (thesis ch. 2): one control period of the
# flexible-joint Baxter against the ABA call it is made of, and a corrected command per trajectory.
if(TARGET motiongen_urdf)
  motiongen_add_benchmark(bench_tracking SOURCES bench_tracking.cpp LIBS motiongen_urdf)
else()
  motiongen_skip_module("needs the urdf component (Debian liburdfdom-dev) for the Baxter links")
endif()
