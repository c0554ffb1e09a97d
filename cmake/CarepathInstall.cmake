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

# carepath.pc. Static libraries carry their dependencies in Libs and Requires (a plain `pkg-config --libs`
# must link); shared ones need them only when linking statically (Libs.private, Requires.private). The public
# headers include only carepath's own and Random123's (a system header directory), so Cflags names only the
# installed include directory. The prefix is relative to the .pc file's directory: relocatable.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(CAREPATH_PC_PREFIX_FROM_PCFILEDIR "")
  message(WARNING "CMAKE_INSTALL_LIBDIR is absolute: carepath.pc will not be relocatable")
else()
  set(_pc_up "..")
  string(REPLACE "/" ";" _pc_parts "${CMAKE_INSTALL_LIBDIR}")
  foreach(_part IN LISTS _pc_parts)
    string(APPEND _pc_up "/..")
  endforeach()
  set(CAREPATH_PC_PREFIX_FROM_PCFILEDIR "${_pc_up}")
endif()
set(_pc_dependency_libs "-lklu -lbtf -lamd -lcolamd -lsuitesparseconfig -pthread")
if(BUILD_SHARED_LIBS)
  set(CAREPATH_PC_KIND "shared")
  set(CAREPATH_PC_REQUIRES "Requires.private: fmt zlib gmpxx")
  set(CAREPATH_PC_LIBS " -pthread")
  set(CAREPATH_PC_LIBS_PRIVATE "Libs.private: ${_pc_dependency_libs}")
else()
  set(CAREPATH_PC_KIND "static")
  set(CAREPATH_PC_REQUIRES "Requires: fmt zlib gmpxx")
  set(CAREPATH_PC_LIBS " ${_pc_dependency_libs}")
  set(CAREPATH_PC_LIBS_PRIVATE "")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/carepath.pc.in ${PROJECT_BINARY_DIR}/carepath.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/carepath.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
