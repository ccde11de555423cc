# cspm: stabilized Corrective Smoothed Particle Method for shock waves and wall reflection.
# Top-level build: core library, run-time plugins, the cspm program, tests, micro-benchmarks.
cmake_minimum_required(VERSION 3.25)
project(cspm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CSPM_WERROR "Treat warnings as errors" OFF)
if(DEFINED ENV{CI})
  set(CSPM_WERROR ON CACHE BOOL "Treat warnings as errors" FORCE)
endif()
set(CSPM_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address;undefined' or 'thread'")
option(CSPM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CSPM_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks (cspm_microbench)" ON)
# The libFuzzer target of the deck readers and validation (tests/fuzz, docs/developer/fuzzing.md):
# clang only; builds the core, the plugins and the fuzzer, nothing else.
# Distributed runs on MPI (docs/developer/distributed.md): `mpirun -np N cspm run DECK`. The core
# holds every MPI call; a build without it runs in one process as always.
option(CSPM_MPI "Build distributed runs on MPI (OpenMPI: libopenmpi-dev)" OFF)
option(CSPM_FUZZ "Build only the libFuzzer deck target (clang, with ASan and UBSan)" OFF)
if(CSPM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CSPM_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  set(CSPM_SANITIZE "address;undefined" CACHE STRING "" FORCE)
  set(CSPM_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(CSPM_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
  # Coverage for the fuzzer in the core and the plugins; the runtime is linked into the target.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
# The build tree mirrors the install tree, so the core finds its plugins the same way in both:
# <libdir>/libcspm_core.so and <libdir>/cspm/plugins/*.so
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(CSPM_PLUGIN_SUBDIR cspm/plugins)
set(CSPM_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${CSPM_PLUGIN_SUBDIR})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(spdlog REQUIRED)
# JSON (summary.json written and read with its types); the core's and the program's own, not
# the installed headers': a plugin needs no nlohmann-json.
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
if(CSPM_MPI)
  enable_language(C)  # FindMPI's C component: the plain C API, no C++ bindings
  find_package(MPI REQUIRED COMPONENTS C)
endif()

# No code here reads errno after a math call; without it GCC inlines sqrt and vectorises the
# loops that call it (every output byte-identical; docs/performance.md).
add_compile_options(-fno-math-errno)

# Code for the machine that builds it (AVX2/AVX-512 and FMA where it has them): the kernel,
# pair and gradient loops run on wider vectors. Off for a binary that must run on other CPUs.
option(CSPM_NATIVE "Compile for the building machine's CPU (-march=native)" ON)

add_library(cspm_warnings INTERFACE)
target_compile_options(cspm_warnings INTERFACE -Wall -Wextra $<$<BOOL:${CSPM_WERROR}>:-Werror>
  # GCC 12 reports false -Wrestrict positives on "literal" + std::string (GCC bug 105329).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>
  # ... and -Wmaybe-uninitialized ones inside its own AVX-512 intrinsics, which Eigen's
  # reductions use under -march=native (GCC bug 105593, fixed in GCC 13).
  $<$<AND:$<BOOL:${CSPM_NATIVE}>,$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-maybe-uninitialized>
  # Clang (the fuzzer's build): the monitor's '&' of booleans is deliberate (no branches), and
  # the sanitizers' instrumentation keeps some '#pragma omp simd' loops scalar.
  $<$<CXX_COMPILER_ID:Clang>:-Wno-bitwise-instead-of-logical -Wno-pass-failed>)
if(CSPM_SANITIZE)
  string(REPLACE ";" "," _san "${CSPM_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -g)
  if("undefined" IN_LIST CSPM_SANITIZE)  # a finding ends the process: the test or fuzzer fails
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${_san})
  set(CSPM_BUILD_FLAVOUR "sanitize:${_san}")
else()
  set(CSPM_BUILD_FLAVOUR "plain")
endif()

add_subdirectory(core)
add_subdirectory(plugins)
if(CSPM_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(apps)
endif()
if(CSPM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CSPM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

install(DIRECTORY share/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cspm PATTERN "build*" EXCLUDE)
# The docs a user of the installed cspm needs: the plugin guide, the reference, the method.
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
