# Install rules and the package config that makes find_package(forcenet) work.
include(CMakePackageConfigHelpers)

set(FORCENET_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/forcenet")

install(DIRECTORY core/include/ "${PROJECT_BINARY_DIR}/core/include/" topology/include/ io/include/ ensemble/include/
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        FILES_MATCHING PATTERN "*.hpp")
set(_forcenet_export_targets forcenet_core forcenet_topology forcenet_io forcenet_ensemble)
if(TARGET forcenet_dem)
  install(DIRECTORY dem/include/ DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
          FILES_MATCHING PATTERN "*.hpp")
  list(APPEND _forcenet_export_targets forcenet_dem)
endif()

install(TARGETS ${_forcenet_export_targets}
        EXPORT forcenetTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}"
        INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(EXPORT forcenetTargets
        NAMESPACE forcenet::
        DESTINATION "${FORCENET_INSTALL_CMAKEDIR}")

configure_package_config_file(
  "${PROJECT_SOURCE_DIR}/cmake/forcenet-config.cmake.in"
  "${PROJECT_BINARY_DIR}/forcenet-config.cmake"
  INSTALL_DESTINATION "${FORCENET_INSTALL_CMAKEDIR}")
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/forcenet-config-version.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/forcenet-config.cmake"
              "${PROJECT_BINARY_DIR}/forcenet-config-version.cmake"
        DESTINATION "${FORCENET_INSTALL_CMAKEDIR}")
