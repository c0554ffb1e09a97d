# Test suite: unit tests mirroring the modules, CLI smoke tests, and the installed-package consumer test.
include(GoogleTest)

function(carepath_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE carepath::planner nlohmann_json::nlohmann_json Eigen3::Eigen ZLIB::ZLIB GTest::gtest_main
                                        $<BUILD_INTERFACE:carepath_warnings>)
  target_compile_definitions(${name} PRIVATE CAREPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             CAREPATH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

carepath_add_test(test_core
  core/test_environment.cpp
  core/test_environment_io.cpp
  core/test_heat_overlay.cpp)
carepath_add_test(test_mdp
  mdp/test_model_builder.cpp
  mdp/test_york_corpus.cpp
  mdp/test_solver.cpp
  mdp/test_graph.cpp
  mdp/test_explicit_io.cpp
  mdp/test_linear.cpp
  mdp/test_tarjan.cpp
  mdp/test_benchmark_corpus.cpp)
carepath_add_test(test_planner
  planner/test_summary.cpp
  planner/test_path_finding.cpp
  planner/test_validation.cpp
  planner/test_heat_map.cpp
  planner/test_planner.cpp
  planner/test_mission.cpp
  planner/test_prism_export.cpp
  planner/test_render.cpp
  planner/test_human.cpp
  planner/test_executive.cpp
  planner/test_campaign.cpp)

add_subdirectory(cli)
add_subdirectory(consumer)

# Counts global allocations, so it is a program of its own.
carepath_add_test(test_mdp_allocation mdp/test_allocation.cpp)
carepath_add_test(test_planner_allocation planner/test_allocation.cpp)
