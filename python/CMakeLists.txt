# carepath's Python module (`import carepath`): pybind11 bindings of carepath::core, ::planner and ::mdp, built
# for Debian's python3 by default, importable from the build tree (build/python) and installed into site-packages.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter, whose packages (python3-numpy, python3-pytest) the setup installs: a pyenv or venv
  # python3 earlier on PATH would otherwise be found first, without them.
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
if(CAREPATH_BUILD_PYTHON STREQUAL "ON")
  set(required REQUIRED)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module ${required})
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG ${required})
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "carepath: the Python module is not built (needs python3-dev and pybind11-dev: cmake/install-deps.sh)")
  set(CAREPATH_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()

pybind11_add_module(carepath_python MODULE NO_EXTRAS
  src/module.cpp
  src/bind_core.cpp
  src/bind_planner.cpp
  src/bind_mdp.cpp
  src/arrays.cpp)
set(CAREPATH_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set_target_properties(carepath_python PROPERTIES OUTPUT_NAME _carepath
  LIBRARY_OUTPUT_DIRECTORY ${CAREPATH_PYTHON_DIR}/carepath)
target_link_libraries(carepath_python PRIVATE carepath::planner carepath::mdp carepath::core fmt::fmt
  nlohmann_json::nlohmann_json $<BUILD_INTERFACE:carepath_warnings>)

# The package's Python files beside the extension, so that PYTHONPATH=build/python imports the build.
set(package_files __init__.py __init__.pyi core.pyi planner.pyi mdp.pyi py.typed)
foreach(f IN LISTS package_files)
  configure_file(carepath/${f} ${CAREPATH_PYTHON_DIR}/carepath/${f} COPYONLY)
endforeach()

# Where `cmake --install` puts the package, relative to the prefix: Debian's python3 reads
# PREFIX/lib/python3.X/dist-packages (/usr/local by default), other builds site-packages.
if(NOT DEFINED CAREPATH_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c
    "import sys; d = 'dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages'; print(f'lib/python{sys.version_info[0]}.{sys.version_info[1]}/{d}', end='')"
    OUTPUT_VARIABLE python_install_dir RESULT_VARIABLE python_rc)
  if(NOT python_rc EQUAL 0)
    set(python_install_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
  endif()
  set(CAREPATH_PYTHON_INSTALL_DIR ${python_install_dir} CACHE STRING "Install folder of the Python package, relative to the prefix")
endif()
install(TARGETS carepath_python LIBRARY DESTINATION ${CAREPATH_PYTHON_INSTALL_DIR}/carepath COMPONENT python)
list(TRANSFORM package_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/carepath/)
install(FILES ${package_files} DESTINATION ${CAREPATH_PYTHON_INSTALL_DIR}/carepath COMPONENT python)

set(CAREPATH_PYTHON_BUILT ON PARENT_SCOPE)
set(CAREPATH_PYTHON_DIR ${CAREPATH_PYTHON_DIR} PARENT_SCOPE)
set(CAREPATH_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
