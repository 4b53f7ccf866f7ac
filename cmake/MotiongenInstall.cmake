# Install rules: headers, the exported targets and a relocatable package configuration with an
# architecture-independent version file (header-only: any pointer size may consume it).
# Each component has its own export set, loaded only when it is requested, so a consumer that asks
# for motiongen::motiongen alone never needs urdfdom (or FCL, MuJoCo) installed.
include(CMakePackageConfigHelpers)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/motiongen DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.md")
set(MOTIONGEN_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/motiongen)
install(TARGETS motiongen EXPORT motiongenTargets)
install(EXPORT motiongenTargets NAMESPACE motiongen:: DESTINATION ${MOTIONGEN_CMAKE_DIR})
foreach(_comp IN LISTS MOTIONGEN_AVAILABLE_COMPONENTS)
  install(TARGETS motiongen_${_comp} EXPORT motiongen_${_comp}Targets)
  install(EXPORT motiongen_${_comp}Targets NAMESPACE motiongen:: DESTINATION ${MOTIONGEN_CMAKE_DIR})
endforeach()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/motiongenConfig.cmake.in
  ${PROJECT_BINARY_DIR}/motiongenConfig.cmake INSTALL_DESTINATION ${MOTIONGEN_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/motiongenConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/motiongenConfig.cmake ${PROJECT_BINARY_DIR}/motiongenConfigVersion.cmake
        DESTINATION ${MOTIONGEN_CMAKE_DIR})
