# Finds motiongen's dependencies. Eigen is required; each optional component is skipped with a
# message naming the Debian package unless MOTIONGEN_WITH_<X>=ON makes its absence fatal.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

macro(motiongen_optional_component NAME FLAG DEBIAN_PACKAGE)
  if(${FLAG})
    set(MOTIONGEN_HAVE_${NAME} ON)
  elseif(MOTIONGEN_WITH_${NAME})
    message(FATAL_ERROR "motiongen: MOTIONGEN_WITH_${NAME}=ON but the dependency was not found; "
                        "install the Debian package ${DEBIAN_PACKAGE}")
  else()
    set(MOTIONGEN_HAVE_${NAME} OFF)
    message(STATUS "motiongen: component ${NAME} skipped: dependency not found "
                   "(install the Debian package ${DEBIAN_PACKAGE})")
  endif()
endmacro()

# urdfdom: Debian installs no version file, so find_package(urdfdom <version>) fails; ask for none.
find_package(urdfdom QUIET)
if(urdfdom_FOUND AND TARGET urdfdom::urdfdom_model)
  set(_motiongen_urdf_found ON)
else()
  set(_motiongen_urdf_found OFF)
endif()
motiongen_optional_component(URDF _motiongen_urdf_found liburdfdom-dev)
