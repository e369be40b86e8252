cmake_minimum_required(VERSION 3.22)
project(atlas_bench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ATLAS_BUILD_TESTS "Build the tests" ON)
option(ATLAS_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
# The Python extension (python/, what `pip install .` builds): needs nanobind in the Python found.
option(ATLAS_BUILD_PYTHON "Build the Python extension _atlas_bench" OFF)
# Every library is position-independent, so that the same archives link into the command line and
# into the Python extension (a shared object); a build for pip reuses the release tree's objects.
# Without semantic interposition GCC still inlines and calls them directly, as in an executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()
# ccache (scripts/setup.sh installs it): the package's build (pip install ., its own tree) compiles
# the same sources with the same flags as the release build, and takes its objects from the cache.
find_program(ATLAS_CCACHE ccache)
if(ATLAS_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${ATLAS_CCACHE})
endif()
# The sanitizer build (preset asan, scripts/sanitize.sh): ASan and UBSan compiled into the layers
# that read files and step the simulator (engine/io, parallel, mesh, sim) and into the command line,
# and with clang the libFuzzer targets of the mesh readers. With ATLAS_PLAIN_LAYERS_FROM (the preset
# names build/), atlas-bench links the release build's archives of the libraries above those,
# without the checks, which keeps the job within CI's time; the sanitizer runtimes are still
# linked, so their heap blocks are ASan's too (double and mismatched frees are caught everywhere).
option(ATLAS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(ATLAS_PLAIN_LAYERS_FROM "" CACHE PATH "sanitizer build: the release build whose archives atlas-bench links for the libraries above the simulator")
if(ATLAS_SANITIZE)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/atlas_library.cmake)
include(cmake/embed_text.cmake)
include(cmake/dependencies.cmake)

# The layers, bottom to top; a folder is one library and links only what its CMakeLists.txt names:
#   engine/   io parallel random mesh sim query image render clip
#   metrics/  the physical metrics; metrics/image/ the render and CLIP metrics
#   methods/  the Method interface; one folder per method (engine and physical metrics only)
#   harness/  run/ (suites, store, run loop, registries), ingest/ (generators' outputs), cli/
#   reports/  documents from a results store only; reports/judging/
#   python/   the Python extension over harness/run and reports (ATLAS_BUILD_PYTHON)
add_subdirectory(engine)
add_subdirectory(metrics)
add_subdirectory(methods)
add_subdirectory(reports)
add_subdirectory(harness)
if(ATLAS_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ATLAS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
