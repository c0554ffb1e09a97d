# carepath-bench: Google Benchmark programs (figures in docs/benchmarks.md).
add_executable(carepath_bench $<TARGET_OBJECTS:carepath_huge_pages> bench_main.cpp bench_machine.cpp bench_core.cpp bench_mdp.cpp bench_simulation.cpp)
set_target_properties(carepath_bench PROPERTIES OUTPUT_NAME carepath-bench)
target_link_libraries(carepath_bench PRIVATE carepath::planner benchmark::benchmark nlohmann_json::nlohmann_json $<BUILD_INTERFACE:carepath_warnings>)
target_compile_definitions(carepath_bench PRIVATE CAREPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
