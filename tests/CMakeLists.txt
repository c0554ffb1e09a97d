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
  core/test_content_hash.cpp
  core/test_environment.cpp
  core/test_environment_io.cpp
  core/test_home_generator.cpp
  core/test_heat_overlay.cpp
  core/test_mutated_environment.cpp)
file(SHA256 ${PROJECT_SOURCE_DIR}/examples/environments/bungalow.json CAREPATH_BUNGALOW_SHA256)
target_compile_definitions(test_core PRIVATE CAREPATH_BUNGALOW_SHA256="${CAREPATH_BUNGALOW_SHA256}"
  CAREPATH_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
carepath_add_test(test_mdp
  mdp/test_model_builder.cpp
  mdp/test_york_corpus.cpp
  mdp/test_solver.cpp
  mdp/test_graph.cpp
  mdp/test_explicit_io.cpp
  mdp/test_linear.cpp
  mdp/test_tarjan.cpp
  mdp/test_benchmark_corpus.cpp
  mdp/test_mutated_input.cpp
  mdp/test_prism_corpora.cpp
  mdp/test_prism_language.cpp
  mdp/test_prism_properties.cpp
  mdp/test_exact.cpp
  mdp/test_hostile_input.cpp)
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
  planner/test_phases.cpp
  planner/test_mission_generator.cpp
  planner/test_campaign.cpp)

add_subdirectory(cli)
if(CAREPATH_PYTHON_BUILT AND CAREPATH_BUILD_CLI)
  add_subdirectory(python)
endif()
# carepath-prism's command line, in process.
if(CAREPATH_BUILD_CLI)
  carepath_add_test(test_prism_cli cli/test_prism_cli.cpp ${PROJECT_SOURCE_DIR}/planner/cli/prism_cli.cpp
                    ${PROJECT_SOURCE_DIR}/planner/cli/prism_runner.cpp)
  target_include_directories(test_prism_cli PRIVATE ${PROJECT_SOURCE_DIR}/planner/cli ${PROJECT_BINARY_DIR}/planner/generated)
  target_link_libraries(test_prism_cli PRIVATE fmt::fmt)
endif()
add_subdirectory(consumer)

# Counts global allocations, so it is a program of its own. Not under ThreadSanitizer, whose runtime
# defines operator new and delete itself (the tsan preset).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=thread")
  carepath_add_test(test_mdp_allocation mdp/test_allocation.cpp)
  carepath_add_test(test_planner_allocation planner/test_allocation.cpp)
endif()

# The executables' heap warming, with their allocator setup linked in; not under a sanitizer, whose runtime
# brings its own malloc (and ThreadSanitizer its own operator new).
if(CAREPATH_BUILD_CLI AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize=(thread|address)")
  carepath_add_test(test_heap_warmer $<TARGET_OBJECTS:carepath_allocator_setup> cli/test_heap_warmer.cpp)
  target_include_directories(test_heap_warmer PRIVATE ${PROJECT_SOURCE_DIR}/planner/cli)
endif()

# carepath-bench-report's summary (built with the benchmarks).
if(TARGET carepath_bench_report)
  carepath_add_test(test_bench bench/test_corpus_report.cpp)
  target_link_libraries(test_bench PRIVATE carepath_bench_report)
endif()
if(TARGET carepath_bench_report_cli)
  set(REPORT $<TARGET_FILE:carepath_bench_report_cli>)
  set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
  set(BENCH_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data/bench)
  add_test(NAME bench_report_targets_met COMMAND ${CMAKE_COMMAND} -DCOMMAND=${REPORT}
           "-DARGS=--check;${BENCH_DATA}/corpus_runs.json" -DEXIT=0 "-DSTDOUT_REGEX=\n0 missed, 0 without" -P ${EXPECT})
  add_test(NAME bench_report_target_missed COMMAND ${CMAKE_COMMAND} -DCOMMAND=${REPORT}
           "-DARGS=--check;--sweep-target;1.25;${BENCH_DATA}/corpus_runs.json" -DEXIT=1
           "-DSTDOUT_REGEX=big/default: 1.30 ns per nonzero per sweep \\(highest 1.60\\), target 1.25: MISSED" -P ${EXPECT})
  add_test(NAME bench_report_bad_field COMMAND ${CMAKE_COMMAND} -DCOMMAND=${REPORT}
           "-DARGS=${BENCH_DATA}/corpus_missing_field.json" -DEXIT=2 -DONE_LINE_STDERR=ON
           "-DSTDERR_REGEX=corpus_missing_field.json: benchmarks\\[0\\] \\(big/default\\): field 'ns_per_nnz_sweep' is missing"
           -P ${EXPECT})
endif()
