# The installed package consumed as a user would: install into a temporary prefix, then configure,
# build and run tests/consumer/project with find_package(carepath CONFIG REQUIRED).
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DENVIRONMENT=${PROJECT_SOURCE_DIR}/examples/environments/bungalow.json
    -DCONFIG=$<CONFIG>
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run-consumer.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 600 RUN_SERIAL ON)
