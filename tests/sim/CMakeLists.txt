# sim: the flexible-joint arm plant (energy, determinism, gravity hold, latency, payload, clipping,
# errors, no allocation per command) on the Baxter links from the URDF.
if(TARGET motiongen_urdf)
  motiongen_add_test_module(sim LIBS GTest::gmock motiongen_urdf)
else()
  motiongen_skip_module("needs urdfdom (Debian liburdfdom-dev) for the Baxter links")
endif()
