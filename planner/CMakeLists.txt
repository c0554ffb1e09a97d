# carepath::planner: path finding, validation through carepath::mdp, human model, missions, and the CLI.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/carepath/version.hpp @ONLY)
# The commit, read at every build (not only at configure time) so results name the code that produced them.
set(CAREPATH_SOURCE_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/source_commit.cpp)
add_custom_target(carepath_source_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${CAREPATH_SOURCE_COMMIT_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/source-commit.cmake
  BYPRODUCTS ${CAREPATH_SOURCE_COMMIT_CPP}
  COMMENT "Recording the source commit" VERBATIM)

add_library(carepath_planner
  src/campaign.cpp
  src/comparison.cpp
  src/executive.cpp
  src/heat_map.cpp
  src/human.cpp
  src/mission.cpp
  src/mission_generator.cpp
  src/path_finding.cpp
  src/planner.cpp
  src/prism_export.cpp
  src/render.cpp
  src/summary.cpp
  src/synthesis.cpp
  src/validation.cpp
  ${CAREPATH_SOURCE_COMMIT_CPP})
add_dependencies(carepath_planner carepath_source_commit)
add_library(carepath::planner ALIAS carepath_planner)
set_target_properties(carepath_planner PROPERTIES EXPORT_NAME planner OUTPUT_NAME carepath_planner POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(carepath_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(carepath_planner PUBLIC carepath::core carepath::mdp Random123::Random123 PRIVATE fmt::fmt nlohmann_json::nlohmann_json $<BUILD_INTERFACE:carepath_warnings>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/carepath/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/carepath)

# The executables' allocator setup (cli/allocator_setup.cpp: large blocks marked for transparent huge
# pages), linked into carepath, carepath-prism and carepath-bench. Not part of any library, so programs
# embedding the engine keep their own allocator.
add_library(carepath_allocator_setup OBJECT cli/allocator_setup.cpp)
target_link_libraries(carepath_allocator_setup PRIVATE $<BUILD_INTERFACE:carepath_warnings>)

if(CAREPATH_BUILD_CLI)
  add_executable(carepath_cli $<TARGET_OBJECTS:carepath_allocator_setup> cli/main.cpp cli/common.cpp cli/commands_info.cpp cli/commands_check.cpp cli/prism_runner.cpp cli/prism_cli.cpp cli/commands_prism.cpp cli/commands_test.cpp cli/commands_convert.cpp cli/commands_plan.cpp cli/commands_mission.cpp cli/commands_export.cpp cli/commands_render.cpp cli/commands_simulate.cpp cli/commands_generate.cpp)
  set_target_properties(carepath_cli PROPERTIES OUTPUT_NAME carepath)
  target_link_libraries(carepath_cli PRIVATE carepath::planner CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                                             $<BUILD_INTERFACE:carepath_warnings>)
  # carepath-prism: PRISM's command line alone (the engine and the PRISM-language front end, no planner).
  add_executable(carepath_prism $<TARGET_OBJECTS:carepath_allocator_setup> cli/prism_main.cpp cli/prism_cli.cpp cli/prism_runner.cpp)
  set_target_properties(carepath_prism PROPERTIES OUTPUT_NAME carepath-prism)
  target_include_directories(carepath_prism PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(carepath_prism PRIVATE carepath::mdp carepath::core fmt::fmt-header-only $<BUILD_INTERFACE:carepath_warnings>)
  # A script may start it once per model (the seed framework does): libstdc++ linked in, so that starting
  # resolves a few hundred symbols fewer (fmt header-only for the same reason).
  target_link_options(carepath_prism PRIVATE -static-libstdc++ -static-libgcc -no-pie)
endif()
