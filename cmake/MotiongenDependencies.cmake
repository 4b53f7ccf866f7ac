# Finds motiongen's dependencies. Eigen is required; each optional component is skipped with a
# message naming the Debian package unless MOTIONGEN_WITH_<X>=ON makes its absence fatal.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# The threaded field build (collision/edt.hpp) uses std::jthread: -pthread where the C library needs it.
find_package(Threads REQUIRED)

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

# FCL 0.7 and libccd 2.1 (motiongen::fcl): Debian's targets are plain `fcl` and `ccd`, and libccd's
# config says version 2.0, so ask for no version of ccd (collision-notes.md sec. 3.1).
find_package(fcl 0.7 QUIET)
find_package(ccd QUIET)
if(fcl_FOUND AND TARGET fcl AND ccd_FOUND AND TARGET ccd)
  set(_motiongen_fcl_found ON)
else()
  set(_motiongen_fcl_found OFF)
endif()
motiongen_optional_component(FCL _motiongen_fcl_found "libfcl-dev libccd-dev")

# nlohmann/json (motiongen::scene): scene files are JSON, read by a well-kept parser.
find_package(nlohmann_json 3 QUIET)
if(nlohmann_json_FOUND AND TARGET nlohmann_json::nlohmann_json)
  set(_motiongen_scene_found ON)
else()
  set(_motiongen_scene_found OFF)
endif()
motiongen_optional_component(SCENE _motiongen_scene_found nlohmann-json3-dev)

# MuJoCo 2.2.2 (motiongen::mujoco; Debian libmujoco-dev). Two packaging gaps of Debian's config
# (rl-notes.md sec. 5.1): it calls find_dependency(OpenGL), which needs libopengl-dev, and its
# imported target lists /usr/include/libqhull_r/ as an include directory, so without libqhull-dev
# the generate step fails ("includes non-existent path"). Count MuJoCo as found only when every
# include directory it names exists, so that a missing libqhull-dev skips the component with the
# package named instead of breaking the configuration.
find_package(mujoco QUIET)
set(_motiongen_mujoco_found OFF)
if(mujoco_FOUND AND TARGET mujoco::mujoco)
  set(_motiongen_mujoco_found ON)
  get_target_property(_motiongen_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  foreach(_dir IN LISTS _motiongen_mujoco_includes)
    if(_dir AND NOT _dir MATCHES "^\\$<" AND NOT EXISTS "${_dir}")
      message(STATUS "motiongen: MuJoCo's CMake target names the missing include directory ${_dir}")
      set(_motiongen_mujoco_found OFF)
    endif()
  endforeach()
endif()
motiongen_optional_component(MUJOCO _motiongen_mujoco_found "libmujoco-dev libqhull-dev libopengl-dev")
