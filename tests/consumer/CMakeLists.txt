# The installed package consumed as a user would (tests/consumer/run-consumer.cmake): this build's (static)
# libraries, and a shared-library build of the same sources, each through find_package and pkg-config after
# the installed tree is moved.
foreach(kind static shared)
  if(kind STREQUAL "shared")
    set(mode -DSHARED=ON -DSOURCE_DIR=${PROJECT_SOURCE_DIR})
  else()
    set(mode -DBUILD_DIR=${PROJECT_BINARY_DIR})
    if(CAREPATH_PYTHON_BUILT AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")  # a sanitized module needs preloads
      list(APPEND mode -DPYTHON=${CAREPATH_PYTHON_EXECUTABLE})  # the static build's module, installed and moved
    endif()
  endif()
  add_test(NAME consumer_${kind}
    COMMAND ${CMAKE_COMMAND} ${mode}
      -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work_${kind}
      -DENVIRONMENT=${PROJECT_SOURCE_DIR}/examples/environments/bungalow.json
      -DCONFIG=$<CONFIG>
      "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
      "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run-consumer.cmake)
  set_tests_properties(consumer_${kind} PROPERTIES TIMEOUT 1200 RUN_SERIAL ON)
endforeach()
