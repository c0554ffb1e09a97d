# carepath-bench: Google Benchmark programs (figures in docs/benchmarks.md).
add_executable(carepath_bench $<TARGET_OBJECTS:carepath_allocator_setup> bench_main.cpp bench_machine.cpp bench_core.cpp bench_mdp.cpp bench_prism.cpp bench_readers.cpp bench_simulation.cpp bench_scaling.cpp)
set_target_properties(carepath_bench PROPERTIES OUTPUT_NAME carepath-bench)
target_link_libraries(carepath_bench PRIVATE carepath::planner benchmark::benchmark nlohmann_json::nlohmann_json ZLIB::ZLIB $<BUILD_INTERFACE:carepath_warnings>)
target_compile_definitions(carepath_bench PRIVATE CAREPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# BM_CarepathPrismProcess times the carepath-prism executable: built only with the CLI (skipped without it).
if(TARGET carepath_prism)
  target_compile_definitions(carepath_bench PRIVATE CAREPATH_PRISM_EXE="$<TARGET_FILE:carepath_prism>")
  add_dependencies(carepath_bench carepath_prism)
else()
  target_compile_definitions(carepath_bench PRIVATE CAREPATH_PRISM_EXE="")
endif()

# carepath-bench-report: the corpus table and its targets from carepath-bench's JSON (docs/benchmarks.md).
add_library(carepath_bench_report STATIC corpus_report.cpp)
target_include_directories(carepath_bench_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(carepath_bench_report PRIVATE fmt::fmt nlohmann_json::nlohmann_json $<BUILD_INTERFACE:carepath_warnings>)
if(TARGET CLI11::CLI11)
  add_executable(carepath_bench_report_cli corpus_report_main.cpp)
  set_target_properties(carepath_bench_report_cli PROPERTIES OUTPUT_NAME carepath-bench-report)
  target_link_libraries(carepath_bench_report_cli PRIVATE carepath_bench_report CLI11::CLI11 $<BUILD_INTERFACE:carepath_warnings>)
endif()

# carepath-solver-gate: fingerprints of the solver's answers on the corpora, for checking that moved code
# answers bit for bit as before (docs/benchmarks.md, "Gates").
if(TARGET CLI11::CLI11)
  add_executable(carepath_solver_gate solver_gate.cpp)
  set_target_properties(carepath_solver_gate PROPERTIES OUTPUT_NAME carepath-solver-gate)
  target_link_libraries(carepath_solver_gate PRIVATE carepath::mdp CLI11::CLI11 $<BUILD_INTERFACE:carepath_warnings>)
endif()

# carepath-prob1e-routes: Prob1E's algorithms side by side on a corpus model (docs/semantics.md).
add_executable(carepath_prob1e_routes prob1e_routes.cpp)
set_target_properties(carepath_prob1e_routes PROPERTIES OUTPUT_NAME carepath-prob1e-routes)
target_link_libraries(carepath_prob1e_routes PRIVATE carepath::mdp $<BUILD_INTERFACE:carepath_warnings>)

# carepath-parallel-sweeps: one thread's Gauss–Seidel against two threads' block-Jacobi (docs/benchmarks.md).
find_package(Threads REQUIRED)
add_executable(carepath_parallel_sweeps parallel_sweeps.cpp)
set_target_properties(carepath_parallel_sweeps PROPERTIES OUTPUT_NAME carepath-parallel-sweeps)
target_link_libraries(carepath_parallel_sweeps PRIVATE carepath::mdp Threads::Threads $<BUILD_INTERFACE:carepath_warnings>)

# carepath-first-touch: the cost of faulting in fresh memory on this machine (docs/benchmarks.md).
add_executable(carepath_first_touch first_touch.cpp)
set_target_properties(carepath_first_touch PROPERTIES OUTPUT_NAME carepath-first-touch)
target_link_libraries(carepath_first_touch PRIVATE $<BUILD_INTERFACE:carepath_warnings>)

# carepath-warm-solves: one query solved repeatedly by one Solver, the first solve's fresh memory apart
# (docs/benchmarks.md).
add_executable(carepath_warm_solves warm_solves.cpp)
set_target_properties(carepath_warm_solves PROPERTIES OUTPUT_NAME carepath-warm-solves)
target_link_libraries(carepath_warm_solves PRIVATE carepath::mdp $<BUILD_INTERFACE:carepath_warnings>)
