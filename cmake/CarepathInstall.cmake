# install(): exported targets carepath::core|mdp|planner, carepathConfig.cmake + version file,
# carepath.pc, and the FindSuiteSparse module the exported targets' link interface needs.
include(CMakePackageConfigHelpers)

set(CAREPATH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/carepath)

install(TARGETS carepath_core carepath_mdp carepath_planner
  EXPORT carepathTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(module core mdp planner)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
if(CAREPATH_BUILD_CLI)
  install(TARGETS carepath_cli carepath_prism RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

install(EXPORT carepathTargets NAMESPACE carepath:: DESTINATION ${CAREPATH_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/carepathConfig.cmake.in
  ${PROJECT_BINARY_DIR}/carepathConfig.cmake INSTALL_DESTINATION ${CAREPATH_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/carepathConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/carepathConfig.cmake ${PROJECT_BINARY_DIR}/carepathConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindSuiteSparse.cmake ${PROJECT_SOURCE_DIR}/cmake/FindRandom123.cmake ${PROJECT_SOURCE_DIR}/cmake/FindGMP.cmake DESTINATION ${CAREPATH_CMAKE_DIR})

configure_file(${PROJECT_SOURCE_DIR}/cmake/carepath.pc.in ${PROJECT_BINARY_DIR}/carepath.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/carepath.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
