# libFuzzer targets (issue 23): every reader and a structured solver target. Built by the `fuzz` preset
# (clang, -fsanitize=fuzzer-no-link,address,undefined on everything, -fsanitize=fuzzer on these links);
# run by tests/fuzz/run.sh (CI: .ci/run), seed corpora in tests/data/fuzz/<target>/.
foreach(target explicit drn properties environment prism_language solver)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE carepath::planner $<BUILD_INTERFACE:carepath_warnings>)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
