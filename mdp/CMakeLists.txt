# carepath::mdp: a generic sparse MDP engine (model, builder, precomputation, solvers, explicit-file I/O).
add_library(carepath_mdp
  src/drn.cpp
  src/explicit_io.cpp
  src/graph.cpp
  src/linear.cpp
  src/model.cpp
  src/property.cpp
  src/solver/bounded.cpp
  src/solver/end_components.cpp
  src/solver/iteration.cpp
  src/solver/local_systems.cpp
  src/solver/model_analysis.cpp
  src/solver/normalize.cpp
  src/solver/policy_iteration.cpp
  src/solver/precomputation.cpp
  src/solver/scc_driver.cpp
  src/solver/scc_plan.cpp
  src/solver/solver.cpp
  src/solver/sound_bounds.cpp
  src/solver/sweeps.cpp
  src/solver/topological_pass.cpp
  src/prism/compiled_model.cpp
  src/prism/expression.cpp
  src/prism/expression_evaluation.cpp
  src/prism/explorer.cpp
  src/prism/lexer.cpp
  src/prism/model_definition.cpp
  src/prism/parser.cpp
  src/prism/parser_expressions.cpp
  src/prism/prism_language.cpp
  src/prism/program.cpp
  src/prism/properties.cpp
  src/prism/property_parser.cpp
  src/prism/regression.cpp
  src/prism/checker.cpp
  src/analysis/stepwise.cpp
  src/analysis/steady_state.cpp
  src/analysis/transient.cpp
  src/exact/exact.cpp
  src/prism/state_function.cpp
  src/prism/state_store.cpp
  src/prism/successors.cpp)
add_library(carepath::mdp ALIAS carepath_mdp)
# GCC 12 warns -Wrestrict on `"literal" + std::string(...)` after inlining (a false positive, GCC bug 105329);
# the front end builds its messages that way throughout.
set_source_files_properties(src/prism/compiled_model.cpp src/prism/expression.cpp src/prism/explorer.cpp src/prism/lexer.cpp
                            src/prism/model_definition.cpp src/prism/parser.cpp src/prism/prism_language.cpp src/prism/program.cpp src/prism/properties.cpp src/prism/property_parser.cpp src/prism/checker.cpp src/prism/regression.cpp
                            src/prism/state_function.cpp src/prism/state_store.cpp src/prism/successors.cpp
                            PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>")
set_target_properties(carepath_mdp PROPERTIES EXPORT_NAME mdp OUTPUT_NAME carepath_mdp POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(carepath_mdp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(carepath_mdp PUBLIC cxx_std_20)
# Every function starts on a cache line, so that a change elsewhere in the library cannot move a hot loop
# across a line or fetch-block boundary: the validation solve measured 17–33% slower when one did.
target_compile_options(carepath_mdp PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-falign-functions=64>)
target_link_libraries(carepath_mdp
  PUBLIC Threads::Threads
  PRIVATE Eigen3::Eigen SuiteSparse::KLU ZLIB::ZLIB GMP::gmpxx $<BUILD_INTERFACE:carepath_warnings>)

