# The Python module's tests (pytest, one CTest per file) and its examples, run against the build tree's package.
execute_process(COMMAND ${CAREPATH_PYTHON_EXECUTABLE} -c "import numpy, pytest" RESULT_VARIABLE python_test_deps
                OUTPUT_QUIET ERROR_QUIET)
set(python_env "PYTHONPATH=${CAREPATH_PYTHON_DIR}" "CAREPATH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "CAREPATH_CLI=$<TARGET_FILE:carepath_cli>" "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")
foreach(name core planner mdp stubs examples)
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
