# The installed package consumed as a user would, with CMake (find_package) and with pkg-config, after the
# installed tree has been moved (both must be relocatable). Two modes:
#  - BUILD_DIR: install that (already built) carepath tree — the build under test, static by default;
#  - SOURCE_DIR with SHARED=ON: configure and build carepath's libraries with BUILD_SHARED_LIBS=ON first.
# Then build tests/consumer/project both ways and run each program on ENVIRONMENT.
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "failed (${code}): ${ARGN}\n${out}\n${err}")
  endif()
  set(LAST_OUTPUT "${out}" PARENT_SCOPE)
endfunction()
if(NOT CONFIG)
  set(CONFIG Release)
endif()
if(SHARED)
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/carepath -DCMAKE_BUILD_TYPE=${CONFIG} -DBUILD_SHARED_LIBS=ON
      -DCAREPATH_BUILD_TESTS=OFF -DCAREPATH_BUILD_BENCH=OFF -DCAREPATH_BUILD_CLI=OFF -DCAREPATH_BUILD_PYTHON=OFF
      -DCMAKE_CXX_COMPILER=${CXX_COMPILER} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
      "-DCMAKE_SHARED_LINKER_FLAGS=${LINKER_FLAGS}")
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/carepath --config ${CONFIG} --parallel 2)
  set(BUILD_DIR ${WORK_DIR}/carepath)
endif()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/staging --config ${CONFIG})
# Relocation: the tree is used from another place than the one it was installed to.
file(RENAME ${WORK_DIR}/staging ${WORK_DIR}/prefix)
set(prefix ${WORK_DIR}/prefix)
file(GLOB_RECURSE pc_files ${prefix}/*/carepath.pc)
list(LENGTH pc_files n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one installed carepath.pc, found: ${pc_files}")
endif()
get_filename_component(pc_dir ${pc_files} DIRECTORY)
get_filename_component(lib_dir ${pc_dir} DIRECTORY)

function(check_output what)
  if(NOT LAST_OUTPUT MATCHES "nodes=30 moves=120 version=[0-9.]+ commit=([0-9a-f]+(-dirty)?|unknown) ")
    message(FATAL_ERROR "${what}: unexpected output: ${LAST_OUTPUT}")
  endif()
  if(NOT LAST_OUTPUT MATCHES "plan=25,10,11,14,17 p=1 refused=not-a-walk states=1")
    message(FATAL_ERROR "${what}: unexpected output: ${LAST_OUTPUT}")
  endif()
  message(STATUS "${what}: ${LAST_OUTPUT}")
endfunction()

# 1. CMake: find_package(carepath CONFIG REQUIRED).
run(${CMAKE_COMMAND} -S ${PROJECT_DIR} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=${CONFIG} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build --config ${CONFIG})
run(${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${lib_dir} ${WORK_DIR}/build/consumer ${ENVIRONMENT})
check_output("CMake consumer")

# 2. pkg-config: g++ main.cpp $(pkg-config --cflags --libs carepath), nothing else.
find_program(PKG_CONFIG pkg-config REQUIRED)
run(${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${pc_dir} ${PKG_CONFIG} --cflags --libs carepath)
string(STRIP "${LAST_OUTPUT}" pc_flags)
separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
separate_arguments(cxx_flags UNIX_COMMAND "${CXX_FLAGS}")
separate_arguments(linker_flags UNIX_COMMAND "${LINKER_FLAGS}")
run(${CXX_COMPILER} -std=c++20 ${cxx_flags} ${PROJECT_DIR}/main.cpp -o ${WORK_DIR}/pc_consumer ${pc_flags} ${linker_flags})
run(${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=${lib_dir} ${WORK_DIR}/pc_consumer ${ENVIRONMENT})
check_output("pkg-config consumer (${pc_flags})")

# 3. Python (when this build has the module): the installed package, moved, imported from its site-packages.
if(PYTHON)
  file(GLOB_RECURSE python_init ${prefix}/*__init__.py)
  list(FILTER python_init INCLUDE REGEX "/carepath/__init__.py$")
  list(LENGTH python_init n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "expected one installed carepath Python package, found: ${python_init}")
  endif()
  get_filename_component(package_dir ${python_init} DIRECTORY)
  get_filename_component(site_dir ${package_dir} DIRECTORY)
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${site_dir} ${PYTHON} ${PROJECT_DIR}/consumer.py ${ENVIRONMENT})
  if(NOT LAST_OUTPUT MATCHES "python plan=25,10,11,14,17 version=[0-9.]+")
    message(FATAL_ERROR "Python consumer: unexpected output: ${LAST_OUTPUT}")
  endif()
  message(STATUS "Python consumer (${site_dir}): ${LAST_OUTPUT}")
endif()
