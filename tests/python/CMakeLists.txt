# The Python module's tests (pytest, one CTest per file) and its examples, run against the build tree's package.
execute_process(COMMAND ${CAREPATH_PYTHON_EXECUTABLE} -c "import numpy, pytest" RESULT_VARIABLE python_test_deps
                OUTPUT_QUIET ERROR_QUIET)
set(python_env "PYTHONPATH=${CAREPATH_PYTHON_DIR}" "CAREPATH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "CAREPATH_CLI=$<TARGET_FILE:carepath_cli>" "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")
# Under AddressSanitizer/UBSan (the asan preset) the extension needs the sanitizer runtimes loaded first, into a
# python3 that was not built with them: preload them, and leave out leak detection (CPython's own allocations
# at exit would be reported).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  set(preload "")
  foreach(runtime asan ubsan)
    if(runtime STREQUAL "asan" OR CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${runtime}.so
                      OUTPUT_VARIABLE library OUTPUT_STRIP_TRAILING_WHITESPACE)
      string(APPEND preload " ${library}")
    endif()
  endforeach()
  string(STRIP "${preload}" preload)
  list(APPEND python_env "LD_PRELOAD=${preload}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
foreach(name core planner mdp stubs examples side_by_side)
  if(python_test_deps EQUAL 0)
    add_test(NAME python_${name}
             COMMAND ${CAREPATH_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  else()
    # Built but not testable: fail, saying what is missing, rather than skip the module's tests unseen.
    add_test(NAME python_${name} COMMAND sh -c
             "echo '${CAREPATH_PYTHON_EXECUTABLE} lacks numpy or pytest: run cmake/install-deps.sh' >&2; exit 1")
  endif()
  set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 600)
endforeach()
