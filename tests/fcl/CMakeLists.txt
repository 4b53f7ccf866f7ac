if(TARGET motiongen_fcl)
  motiongen_add_test_module(fcl SOURCES test_fcl.cpp LIBS motiongen_fcl)
endif()
