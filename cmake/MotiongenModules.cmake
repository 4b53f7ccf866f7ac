# motiongen_add_module_folders(): add_subdirectory() for every folder of the current source
# directory, so a new module's tests/<module>/, examples/<module>/ or benchmarks/<module>/ is built
# without a hand-kept list. Folders named in IGNORE hold shared files, not a module. A module
# folder without a CMakeLists.txt, or one whose CMakeLists.txt builds nothing and says no reason
# (motiongen_skip_module), fails configuration: nothing is left out silently.
function(motiongen_add_module_folders)
  cmake_parse_arguments(ARG "" "KIND" "IGNORE" ${ARGN})
  file(GLOB _entries LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _entries)
  foreach(_module IN LISTS _entries)
    if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_module} OR _module IN_LIST ARG_IGNORE)
      continue()
    endif()
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_module}/CMakeLists.txt)
      message(FATAL_ERROR "${ARG_KIND}/${_module}/ has no CMakeLists.txt: every module folder must say how it "
                          "is built (or be added to the IGNORE list in ${ARG_KIND}/CMakeLists.txt)")
    endif()
    get_property(_before GLOBAL PROPERTY MOTIONGEN_${ARG_KIND}_TARGETS)
    set_property(GLOBAL PROPERTY MOTIONGEN_MODULE_SKIPPED "")
    add_subdirectory(${_module})
    get_property(_after GLOBAL PROPERTY MOTIONGEN_${ARG_KIND}_TARGETS)
    get_property(_skipped GLOBAL PROPERTY MOTIONGEN_MODULE_SKIPPED)
    if("${_before}" STREQUAL "${_after}" AND NOT _skipped)
      message(FATAL_ERROR "${ARG_KIND}/${_module}/CMakeLists.txt builds no target and names no reason "
                          "(call motiongen_skip_module(\"why\") when a dependency is missing)")
    endif()
  endforeach()
endfunction()

# motiongen_skip_module(REASON): the current module folder builds nothing in this configuration.
function(motiongen_skip_module REASON)
  set_property(GLOBAL PROPERTY MOTIONGEN_MODULE_SKIPPED "${REASON}")
  get_filename_component(_name ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  message(STATUS "motiongen: skipping ${_name} in ${CMAKE_CURRENT_SOURCE_DIR}: ${REASON}")
endfunction()

# motiongen_register_target(KIND TARGET): records a target built by a module folder.
function(motiongen_register_target KIND TARGET)
  set_property(GLOBAL APPEND PROPERTY MOTIONGEN_${KIND}_TARGETS ${TARGET})
endfunction()
