cmake_minimum_required(VERSION 3.25)
project(granmd VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O3 without -ffast-math: the physics tests and the bit-for-bit reproducibility rely on
# IEEE semantics (no reassociation, no FMA contraction across thread layouts).
# -fno-trapping-math changes no value (we never test floating-point exception flags); it lets
# the compiler compute both arms of a select, which the vectorised drift loop needs.
#
# The instruction set: GRANMD_ARCH = "portable" (default) builds for any machine of this
# architecture (x86-64-v2 on x86-64, every x86 node since 2009; the compiler's own default on
# aarch64, POWER and others), "native" for the building machine (-march=native, or -mcpu=native
# where the compiler has no -march=native), anything else is given to -march as it is
# (e.g. x86-64-v3). The results are the same bits whatever the choice: -ffp-contract=off forbids
# fusing a*b+c into an FMA (the one way an ISA with FMA changes a rounding), and nothing is
# reassociated (tests/python/test_portable_build.py compares a portable and a native build).
set(GRANMD_ARCH "portable" CACHE STRING "instruction set: portable, native, or a -march value")
include(CheckCXXCompilerFlag)
if(GRANMD_ARCH STREQUAL "portable")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    set(GRANMD_ARCH_FLAGS "-march=x86-64-v2")
  else()
    set(GRANMD_ARCH_FLAGS "")
  endif()
elseif(GRANMD_ARCH STREQUAL "native")
  check_cxx_compiler_flag("-march=native" GRANMD_HAS_MARCH_NATIVE)
  if(GRANMD_HAS_MARCH_NATIVE)
    set(GRANMD_ARCH_FLAGS "-march=native")
  else()
    set(GRANMD_ARCH_FLAGS "-mcpu=native")
  endif()
else()
  set(GRANMD_ARCH_FLAGS "-march=${GRANMD_ARCH}")
endif()
message(STATUS "granmd: GRANMD_ARCH=${GRANMD_ARCH} (${GRANMD_ARCH_FLAGS})")
set(CMAKE_CXX_FLAGS_RELEASE "-O3 ${GRANMD_ARCH_FLAGS} -ffp-contract=off -fno-trapping-math")
add_compile_options(-Wall -Wextra -Wpedantic)
# make's builds (make run, make test, so CI) turn warnings into errors; a build by hand with
# another compiler, whose new warnings are not errors here, does not.
option(GRANMD_WERROR "treat compiler warnings as errors" OFF)
if(GRANMD_WERROR)
  add_compile_options(-Werror)
endif()
# The static libraries also go into the Python extension (a shared object), so they are compiled
# position-independent; -fno-semantic-interposition keeps the optimiser free to inline and
# specialise as it does for the executable (-fPIE, Debian's default), docs/benchmarks.md.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
include(cmake/sanitize.cmake)

# The Python that runs the figures and the report, and that the extension is built for:
# Debian's, which has numpy, matplotlib and h5py (scripts/install_deps.sh). GRANMD_PYTHON in the
# environment overrides it at run time.
set(GRANMD_PYTHON "/usr/bin/python3" CACHE FILEPATH "python3 for granmd plot/reproduce and the extension")

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(HDF5 REQUIRED COMPONENTS C)
# The program needs only the libraries above. GoogleTest is for the tests, pybind11 for the
# Python extension (granmd._granmd: `import granmd`'s analysis and Simulation; granmd plot and
# reproduce run without it). A cluster build of the program alone:
#   cmake -S . -B build -DGRANMD_BUILD_TESTS=OFF -DGRANMD_BUILD_PYTHON=OFF
option(GRANMD_BUILD_TESTS "build the tests (needs GoogleTest)" ON)
option(GRANMD_BUILD_PYTHON "build the Python extension granmd._granmd (needs pybind11)" ON)
if(GRANMD_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GRANMD_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  set(Python_EXECUTABLE ${GRANMD_PYTHON})
  find_package(pybind11 CONFIG REQUIRED)
endif()

# Git revision and version, recorded in every run directory: written at configure time and
# refreshed at every build (cmake/write_version.cmake), so it names the sources that were built.
set(GRANMD_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/granmd/version.hpp)
set(GRANMD_VERSION_COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}
  -DOUT=${GRANMD_VERSION_HEADER} -DPROJECT_VERSION=${PROJECT_VERSION}
  -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake)
execute_process(COMMAND ${GRANMD_VERSION_COMMAND})
add_custom_target(granmd_version COMMAND ${GRANMD_VERSION_COMMAND}
  BYPRODUCTS ${GRANMD_VERSION_HEADER} COMMENT "git revision -> version.hpp")

# One static library per module; folders are the architecture (ARCHITECTURE.md).
# granmd_module(NAME FOLDERS f1 f2 ... DEPS m1 m2 ...)
function(granmd_module name)
  cmake_parse_arguments(M "" "" "FOLDERS;DEPS" ${ARGN})
  set(srcs "")
  foreach(f ${M_FOLDERS})
    file(GLOB s CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/granmd/${f}/*.cpp)
    list(APPEND srcs ${s})
  endforeach()
  set(deps "")
  foreach(d ${M_DEPS})
    list(APPEND deps granmd_${d})
  endforeach()
  if(srcs)
    add_library(granmd_${name} STATIC ${srcs})
    add_dependencies(granmd_${name} granmd_version)
    target_include_directories(granmd_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src
      ${CMAKE_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
    target_compile_definitions(granmd_${name} PUBLIC ${HDF5_DEFINITIONS})
    target_link_libraries(granmd_${name} PUBLIC ${deps} OpenMP::OpenMP_CXX fmt::fmt
      CLI11::CLI11 nlohmann_json::nlohmann_json PkgConfig::TOMLPP PkgConfig::FFTW3 ${HDF5_C_LIBRARIES})
  else()
    add_library(granmd_${name} INTERFACE)
    target_include_directories(granmd_${name} INTERFACE ${CMAKE_SOURCE_DIR}/src
      ${CMAKE_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
    target_link_libraries(granmd_${name} INTERFACE ${deps} OpenMP::OpenMP_CXX fmt::fmt
      CLI11::CLI11 nlohmann_json::nlohmann_json PkgConfig::TOMLPP PkgConfig::FFTW3 ${HDF5_C_LIBRARIES})
  endif()
endfunction()

granmd_module(core FOLDERS core)
# The force laws (header-only): below config, which walks their declarations (ARCHITECTURE.md).
granmd_module(model FOLDERS model DEPS core)
granmd_module(config FOLDERS config DEPS core model)
granmd_module(io FOLDERS io DEPS core config)
granmd_module(analysis FOLDERS analysis DEPS core io config)
granmd_module(engine FOLDERS neighbor force integrate init observe run
  DEPS core model config io analysis)
granmd_module(cli FOLDERS cli DEPS engine)
# Where `granmd plot` / `granmd reproduce` find the granmd Python package: an installed package
# next to the binary first, else this source tree (GRANMD_PYTHON_DIR overrides both).
target_compile_definitions(granmd_cli PRIVATE GRANMD_PYTHON_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/python"
  GRANMD_PYTHON_DEFAULT="${GRANMD_PYTHON}")
add_library(granmd_lib INTERFACE)
target_link_libraries(granmd_lib INTERFACE granmd_cli granmd_engine)

add_executable(granmd apps/granmd.cpp)
target_link_libraries(granmd PRIVATE granmd_lib)

# The Python extension granmd._granmd (pybind11), built into the package's own folder so that
# `import granmd` works from the source tree (python/, or the repository root through the
# `granmd` link) right after the build.
if(GRANMD_BUILD_PYTHON)
  pybind11_add_module(granmd_python MODULE NO_EXTRAS src/granmd/bindings/python_module.cpp
    src/granmd/bindings/frame_bindings.cpp src/granmd/bindings/simulation_bindings.cpp)
  set_target_properties(granmd_python PROPERTIES OUTPUT_NAME _granmd
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_SOURCE_DIR}/python/granmd)
  target_link_libraries(granmd_python PRIVATE granmd_engine)
endif()

include(cmake/install.cmake)
include(cmake/fuzz.cmake)

# Tests: one executable per folder under tests/. A folder named like a module (config, io,
# analysis) links only that module, physics/ and unit/ the engine, cli/ the whole program.
if(GRANMD_BUILD_TESTS)
enable_testing()
include(GoogleTest)
file(GLOB GRANMD_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/tests/*)
foreach(dir ${GRANMD_TEST_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(name ${dir} NAME)
    file(GLOB test_sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(test_sources)
      add_executable(test_${name} ${test_sources})
      if(name STREQUAL "physics" OR name STREQUAL "unit")
        target_link_libraries(test_${name} PRIVATE granmd_engine GTest::gtest_main)
      elseif(TARGET granmd_${name})
        target_link_libraries(test_${name} PRIVATE granmd_${name} GTest::gtest_main)
      else()
        target_link_libraries(test_${name} PRIVATE granmd_lib GTest::gtest_main)
        add_dependencies(test_${name} granmd)
      endif()
      target_compile_definitions(test_${name} PRIVATE
        GRANMD_BINARY="${CMAKE_BINARY_DIR}/granmd"
        GRANMD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        GRANMD_PYTHON="${GRANMD_PYTHON}")
      # ctest runs tests side by side (-j): one thread each, passive waiting, so OpenMP threads
      # never spin against each other. Tests of thread-count independence set threads themselves.
      gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name}
        ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
    endif()
  endif()
endforeach()

# The Python package's tests (python3-pytest), one ctest entry per test file.
file(GLOB GRANMD_PYTESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/python/test_*.py)
foreach(t ${GRANMD_PYTESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME python.${name} COMMAND ${GRANMD_PYTHON} -m pytest -q -p no:cacheprovider ${t})
  set_tests_properties(python.${name} PROPERTIES LABELS python
    ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE;PYTHONPATH=${CMAKE_SOURCE_DIR}/python;GRANMD_BINARY=${CMAKE_BINARY_DIR}/granmd;GRANMD_BUILD_DIR=${CMAKE_BINARY_DIR}")
endforeach()
# It builds the program a second time (the native ISA, without tests or the extension): minutes.
set_tests_properties(python.test_portable_build PROPERTIES TIMEOUT 1800)
# The longest tests first (ctest -j starts tests in descending COST where it has no timings of
# its own, as on a fresh clone): numbered last, the gates ran alone at the end of a CI run for
# ~10 minutes (25 min in all on 2 cores); started first, they run beside the short tests.
set_tests_properties(python.test_portable_build PROPERTIES COST 300)
set_tests_properties(python.test_slurm PROPERTIES COST 150)

# The gates (label gate): the formatting of every C++ file, clang-tidy's checks (.clang-tidy) on
# the sources with this build's compile_commands.json (scripts/check_tidy.sh: minutes), and the
# sanitizer + fuzzing build of scripts/sanitize_and_fuzz.sh (clang, its own build tree under this
# one: minutes). Not inside a sanitizer build itself.
if(NOT GRANMD_SANITIZE AND NOT GRANMD_FUZZ)
  add_test(NAME gate.format COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_format.sh)
  add_test(NAME gate.tidy COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_tidy.sh ${CMAKE_BINARY_DIR})
  add_test(NAME gate.sanitize_and_fuzz
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/sanitize_and_fuzz.sh ${CMAKE_BINARY_DIR}/sanitize)
  set_tests_properties(gate.format gate.tidy gate.sanitize_and_fuzz PROPERTIES LABELS gate)
  set_tests_properties(gate.tidy PROPERTIES TIMEOUT 1200)
  set_tests_properties(gate.sanitize_and_fuzz PROPERTIES TIMEOUT 2400 COST 1000)
  set_tests_properties(gate.tidy PROPERTIES COST 500)
endif()
# The interop tests: granmd's files opened by OVITO, freud, MDAnalysis, gsd and ASE from PyPI, in
# the virtual environment of `scripts/install_deps.sh --test-venv` (make test makes it); one ctest
# entry per file, failing with that command's name when the environment is missing.
set(GRANMD_TEST_VENV "${CMAKE_SOURCE_DIR}/.venv-tests" CACHE PATH "virtual environment of tests/interop")
file(GLOB GRANMD_INTEROP_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/interop/test_*.py)
foreach(t ${GRANMD_INTEROP_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME interop.${name}
    COMMAND ${GRANMD_PYTHON} ${CMAKE_SOURCE_DIR}/tests/interop/venv_pytest.py ${GRANMD_TEST_VENV} ${t})
  set_tests_properties(interop.${name} PROPERTIES LABELS interop
    ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE;GRANMD_BINARY=${CMAKE_BINARY_DIR}/granmd;GRANMD_BUILD_DIR=${CMAKE_BINARY_DIR};QT_QPA_PLATFORM=offscreen")
endforeach()
# The Python lint gate (ruff.toml), with the ruff that the same environment pins.
add_test(NAME gate.ruff COMMAND sh -c "test -x '${GRANMD_TEST_VENV}/bin/ruff' || { echo 'no ruff: run scripts/install_deps.sh --test-venv'; exit 1; }; exec '${GRANMD_TEST_VENV}/bin/ruff' check --no-cache python tests scripts bench fuzz"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(gate.ruff PROPERTIES LABELS gate)
endif()

# Benchmarks (Google Benchmark) are built on request: cmake -DGRANMD_BENCH=ON
option(GRANMD_BENCH "build micro-benchmarks in bench/" OFF)
if(GRANMD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS bench/*.cpp)
  foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE granmd_lib benchmark::benchmark)
  endforeach()
endif()
