# carepath::core: the home graph, risk levels, heat overlay and environment files. Knows nothing of MDPs.
add_library(carepath_core
  src/environment.cpp
  src/content_hash.cpp
  src/environment_io.cpp
  src/error.cpp
  src/heat_overlay.cpp
  src/home_generator.cpp)
add_library(carepath::core ALIAS carepath_core)
set_target_properties(carepath_core PROPERTIES EXPORT_NAME core OUTPUT_NAME carepath_core POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(carepath_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(carepath_core PUBLIC cxx_std_20)
target_link_libraries(carepath_core PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:carepath_warnings>)
