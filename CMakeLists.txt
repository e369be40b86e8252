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
# The sanitizer build (preset asan, scripts/sanitize.sh): ASan and UBSan compiled into the floors
# that read files and step the simulator and into the command line (atlas_sanitized below), and
# with clang the libFuzzer targets of the mesh readers. With ATLAS_PLAIN_FLOORS_FROM (the preset
# names build/), atlas-bench links the release build's archives of the floors from the metrics up,
# without the checks, which keeps the job within CI's time; the sanitizer runtimes are still
# linked, so their heap blocks are ASan's too (double and mismatched frees are caught everywhere).
option(ATLAS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(ATLAS_PLAIN_FLOORS_FROM "" CACHE PATH "sanitizer build: the release build whose archives atlas-bench links for the floors from the metrics up")
if(ATLAS_SANITIZE)
  add_link_options(-fsanitize=address,undefined)
endif()

# Compiles `target` with ASan and UBSan checks in the sanitizer build (no-op otherwise).
function(atlas_sanitized target)
  if(ATLAS_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all
                                             -fno-omit-frame-pointer)
  endif()
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Qhull REQUIRED)
# CGAL (header-only here): the constrained Delaunay triangulation that caps a plane cut.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(yaml-cpp REQUIRED)
# valijson (header-only): the report's check of every item record against results/schema/.
find_package(valijson REQUIRED)
include(cmake/embed_text.cmake)
find_package(embree 3.13 REQUIRED)
# OpenImageIO through pkg-config: Debian's CMake config of 2.4 names /usr/include/opencv4 in its
# include path, which does not exist unless OpenCV's headers are installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)

# Unicode (CLIP's text cleaning and pre-tokenisation) and zlib (its gzip-compressed vocabulary).
find_package(ICU REQUIRED COMPONENTS uc)
find_package(ZLIB REQUIRED)

# The setup script's cache, where the pinned wheels' libraries and headers are found.
if(DEFINED ENV{ATLAS_BENCH_CACHE})
  set(_atlas_cache $ENV{ATLAS_BENCH_CACHE})
else()
  set(_atlas_cache $ENV{HOME}/.cache/atlas-bench)
endif()

# ONNX Runtime's C++ API for the CLIP metric: the library of the pinned PyPI wheel and the headers
# of Debian trixie's libonnxruntime-dev of the same version, both put into the cache by
# scripts/setup_onnxruntime.sh. Without it the build goes on and the CLIP metric says "not built".
set(ATLAS_ORT_VERSION 1.21.0)
if(NOT ATLAS_ORT_ROOT)
  set(ATLAS_ORT_ROOT "${_atlas_cache}/onnxruntime-${ATLAS_ORT_VERSION}" CACHE PATH "ONNX Runtime (lib/, include/)")
endif()
set(ATLAS_ORT_LIBRARY ${ATLAS_ORT_ROOT}/lib/libonnxruntime.so.${ATLAS_ORT_VERSION})
if(EXISTS ${ATLAS_ORT_LIBRARY} AND EXISTS ${ATLAS_ORT_ROOT}/lib/libonnxruntime.so.1
   AND EXISTS ${ATLAS_ORT_ROOT}/include/onnxruntime_cxx_api.h)
  add_library(atlas_onnxruntime SHARED IMPORTED)
  set_target_properties(atlas_onnxruntime PROPERTIES IMPORTED_LOCATION ${ATLAS_ORT_LIBRARY}
                        IMPORTED_SONAME libonnxruntime.so.1
                        INTERFACE_INCLUDE_DIRECTORIES ${ATLAS_ORT_ROOT}/include)
  message(STATUS "ONNX Runtime ${ATLAS_ORT_VERSION}: ${ATLAS_ORT_LIBRARY}")
else()
  message(WARNING "ONNX Runtime ${ATLAS_ORT_VERSION} not found under '${ATLAS_ORT_ROOT}' (run scripts/setup.sh): "
                  "building without the CLIP metric")
endif()

# MuJoCo's C API for the DSO protocol, from the pinned PyPI wheel that scripts/setup.sh installs
# into the reference venv (the wheel ships include/mujoco/*.h and libmujoco.so.<version>).
set(ATLAS_MUJOCO_VERSION 4.1.0)
if(NOT ATLAS_MUJOCO_ROOT)
  file(GLOB _atlas_mujoco_dirs ${_atlas_cache}/venv-ref/lib/python3*/site-packages/mujoco)
  list(SORT _atlas_mujoco_dirs)
  if(_atlas_mujoco_dirs)
    list(GET _atlas_mujoco_dirs -1 _atlas_mujoco_dir)
  endif()
  set(ATLAS_MUJOCO_ROOT "${_atlas_mujoco_dir}" CACHE PATH "the mujoco wheel's package directory (include/, libmujoco.so.*)")
endif()
set(ATLAS_MUJOCO_LIBRARY ${ATLAS_MUJOCO_ROOT}/libmujoco.so.${ATLAS_MUJOCO_VERSION})
if(ATLAS_MUJOCO_ROOT AND EXISTS ${ATLAS_MUJOCO_LIBRARY} AND EXISTS ${ATLAS_MUJOCO_ROOT}/include/mujoco/mujoco.h)
  add_library(atlas_mujoco SHARED IMPORTED)
  set_target_properties(atlas_mujoco PROPERTIES IMPORTED_LOCATION ${ATLAS_MUJOCO_LIBRARY}
                        INTERFACE_INCLUDE_DIRECTORIES ${ATLAS_MUJOCO_ROOT}/include)
  message(STATUS "MuJoCo ${ATLAS_MUJOCO_VERSION}: ${ATLAS_MUJOCO_LIBRARY}")
else()
  message(WARNING "MuJoCo ${ATLAS_MUJOCO_VERSION} not found under '${ATLAS_MUJOCO_ROOT}' (run scripts/setup.sh): "
                  "building without it; the DSO protocol then needs --dso-engine native")
endif()

# The version header, rewritten at every build when the commit changes (cmake/write_version.cmake).
set(ATLAS_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/run/version.h)
add_custom_target(atlas_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${ATLAS_VERSION_HEADER}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${ATLAS_VERSION_HEADER}
  COMMENT "version header")

# The floors, each a library that links only the floors below it, so the linker keeps the layering:
#   atlas_io, atlas_parallel, atlas_image  <-  atlas_mesh  <-  atlas_sim  <-  atlas_render  <-  atlas_clip  <-  atlas_metrics  <-  atlas_methods
#   <-  atlas_run  <-  atlas-bench (cli);  atlas_reports reads only result documents (JSON).
function(atlas_floor name)
  add_library(${name} ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/harness ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

# Files: read only when regular and only inside their mesh's folder, written whole (temporary
# name, then rename), content hashes, base64, and text made safe for messages.
atlas_floor(atlas_io harness/io/write_atomic.cpp harness/io/append_lines.cpp harness/io/sha256.cpp harness/io/read_json.cpp
            harness/io/regular_file.cpp harness/io/confined_path.cpp harness/io/text_excerpt.cpp harness/io/base64.cpp harness/io/json_text.cpp)
target_link_libraries(atlas_io PUBLIC nlohmann_json::nlohmann_json)
target_link_libraries(atlas_io PRIVATE OpenSSL::Crypto)
atlas_sanitized(atlas_io)

# The process's one scheduler.
atlas_floor(atlas_parallel harness/parallel/task_pool.cpp)
target_link_libraries(atlas_parallel PUBLIC Threads::Threads)
atlas_sanitized(atlas_parallel)

# Meshes: load, orient, validate, mass properties, hulls, placement, writers.
atlas_floor(atlas_mesh
  harness/mesh/load_mesh.cpp
  harness/mesh/confined_io_system.cpp
  harness/mesh/declared_sizes.cpp
  harness/mesh/gltf_sizes.cpp
  harness/mesh/off_text.cpp
  harness/mesh/load_obj.cpp
  harness/mesh/load_upright.cpp
  harness/mesh/edge_graph.cpp
  harness/mesh/boundary_loops.cpp
  harness/mesh/up_axis.cpp
  harness/mesh/validate_mesh.cpp
  harness/mesh/mass_properties.cpp
  harness/mesh/convention_mass_properties.cpp
  harness/mesh/convex_hull.cpp
  harness/mesh/point_clusters.cpp
  harness/mesh/place_upright.cpp
  harness/mesh/cap_polygon.cpp
  harness/mesh/plane_cut.cpp
  harness/mesh/solid_voxels.cpp
  harness/mesh/subdivide_midpoint.cpp
  harness/mesh/save_obj.cpp
  harness/mesh/save_ply.cpp
  harness/mesh/save_glb.cpp
  harness/mesh/save_mesh.cpp
)
target_link_libraries(atlas_mesh PUBLIC atlas_io Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE atlas_parallel assimp::assimp
                                        Qhull::qhull_r CGAL::CGAL)
atlas_sanitized(atlas_mesh)

# The simulator: profiles, models, contacts, the one stepping loop, platforms.
atlas_floor(atlas_sim
  harness/sim/physics_profile.cpp
  harness/sim/build_sim_model.cpp
  harness/sim/simulate.cpp
  harness/sim/placed_body.cpp
  harness/sim/platform.cpp
  harness/sim/place_on_platform.cpp
)
target_link_libraries(atlas_sim PUBLIC atlas_mesh)
atlas_sanitized(atlas_sim)

# Images: OpenImageIO in a module loaded on first use (render/oiio_module.cpp says why), files
# written whole and read back as 8-bit RGB, and images laid out on a grid. The renderer writes through it; the judging
# bundles (reports) read the stored renders through it.
atlas_floor(atlas_image harness/render/oiio_library.cpp harness/render/write_image.cpp harness/render/contact_sheet.cpp)
target_link_libraries(atlas_image PUBLIC atlas_io PRIVATE ${CMAKE_DL_LIBS})
add_library(atlas_oiio MODULE harness/render/oiio_module.cpp)
target_include_directories(atlas_oiio PRIVATE ${CMAKE_SOURCE_DIR}/harness)
target_link_libraries(atlas_oiio PRIVATE PkgConfig::OpenImageIO)
target_compile_options(atlas_oiio PRIVATE -Wall -Wextra)
add_dependencies(atlas_image atlas_oiio)
target_compile_definitions(atlas_image PRIVATE ATLAS_OIIO_MODULE_PATH="$<TARGET_FILE:atlas_oiio>")

# The renderer: Embree (every call in render/embree_scene.cpp) and OpenImageIO; the test cameras,
# the passes, contact sheets and the fall filmstrip (which reads the simulator's poses).
atlas_floor(atlas_render
  harness/render/embree_scene.cpp
  harness/render/orbit_cameras.cpp
  harness/render/surface_look.cpp
  harness/render/render_view.cpp
  harness/render/image_outline.cpp
  harness/render/render_views.cpp
  harness/render/fall_strip.cpp
)
target_link_libraries(atlas_render PUBLIC atlas_sim atlas_image atlas_parallel PRIVATE embree)

# CLIP: tokenizer, preprocessing, a user's ONNX export through ONNX Runtime, scores over views.
atlas_floor(atlas_clip
  harness/clip/clip_vocabulary.cpp
  harness/clip/clip_text.cpp
  harness/clip/clip_tokenizer.cpp
  harness/clip/clip_preprocess.cpp
  harness/clip/clip_score.cpp
)
target_link_libraries(atlas_clip PUBLIC atlas_render atlas_parallel PRIVATE ICU::uc ZLIB::ZLIB)
if(TARGET atlas_onnxruntime)
  target_sources(atlas_clip PRIVATE harness/clip/clip_model_ort.cpp)
  target_link_libraries(atlas_clip PRIVATE atlas_onnxruntime)
else()
  target_sources(atlas_clip PRIVATE harness/clip/clip_model_none.cpp)
endif()

# Metrics: each a function of (mesh, physics profile, settings), and the metric registry.
atlas_floor(atlas_metrics
  metrics/trd.cpp
  metrics/tilt.cpp
  metrics/static_stability.cpp
  metrics/dso_protocol.cpp
  metrics/perturbation_success.cpp
  metrics/mujoco_dso.cpp
  metrics/surface_distance.cpp
  metrics/metric_params.cpp
  metrics/standard_metrics.cpp
  metrics/make_metric.cpp
  metrics/render_metric.cpp
  metrics/clip_metric.cpp
)
target_link_libraries(atlas_metrics PUBLIC atlas_sim atlas_render atlas_clip atlas_parallel)
if(TARGET atlas_mujoco)
  target_link_libraries(atlas_metrics PRIVATE atlas_mujoco)
  target_compile_definitions(atlas_metrics PRIVATE ATLAS_WITH_MUJOCO)
endif()

add_subdirectory(methods)

# Report writers: they read result documents only, and link nothing of the engine.
atlas_floor(atlas_reports
  reports/evaluate_table.cpp
  reports/store_rows.cpp
  reports/item_check.cpp
  reports/bootstrap.cpp
  reports/report_data.cpp
  reports/report_tables.cpp
  reports/report_html.cpp
  reports/write_report.cpp
  reports/compare_runs.cpp
  reports/table_text.cpp
  reports/tally.cpp
  reports/judging/criteria.cpp
  reports/judging/judgments.cpp
  reports/judging/elo_fit.cpp
  reports/judging/elo_board.cpp
)
target_link_libraries(atlas_reports PUBLIC atlas_io nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen valijson)
# The store's schemas, carried by the binary (reports/item_check.cpp).
atlas_embed_text(${CMAKE_BINARY_DIR}/generated/reports/store_schemas.h
  kItemSchemaText ${CMAKE_SOURCE_DIR}/results/schema/item.schema.json
  kRecordSchemaText ${CMAKE_SOURCE_DIR}/results/schema/record.schema.json)
target_include_directories(atlas_reports PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(atlas_reports PRIVATE ATLAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Judging: pairings and bundles from the store's renders, external and automatic judges (reads the
# store and its images only, like the reports).
atlas_floor(atlas_judging
  reports/judging/judge_plan.cpp
  reports/judging/external_judge.cpp
  reports/judging/judge_run.cpp
  reports/judging/judge_page.cpp
)
target_link_libraries(atlas_judging PUBLIC atlas_reports atlas_image atlas_parallel)

# The benchmark run: work items, suites, the results store, provenance, sharding.
add_subdirectory(harness/run)

add_executable(atlas-bench
  harness/cli/main.cpp
  harness/cli/argument_checks.cpp
  harness/cli/evaluate_command.cpp
  harness/cli/place_command.cpp
  harness/cli/replay_command.cpp
  harness/cli/refine_command.cpp
  harness/cli/run_command.cpp
  harness/cli/ingest_command.cpp
  harness/cli/prompts_command.cpp
  harness/cli/report_command.cpp
  harness/cli/compare_command.cpp
  harness/cli/tally_command.cpp
  harness/cli/render_command.cpp
  harness/cli/clip_command.cpp
  harness/cli/judge_command.cpp
  harness/cli/elo_command.cpp
)
target_compile_options(atlas-bench PRIVATE -Wall -Wextra)
atlas_sanitized(atlas-bench)
if(ATLAS_SANITIZE AND ATLAS_PLAIN_FLOORS_FROM)
  # The sanitizer build's command line: its own code and the floors below the metrics (io, parallel,
  # mesh, sim) are compiled here with the checks; the floors from the metrics up are the release
  # build's archives as they are (built plain, so compiling them again here would only cost CI
  # time). Their private dependencies are named here, in link order.
  set(_plain harness/run/libatlas_run.a methods/libatlas_methods.a libatlas_judging.a libatlas_reports.a
             libatlas_metrics.a libatlas_clip.a libatlas_render.a libatlas_image.a)
  list(TRANSFORM _plain PREPEND ${ATLAS_PLAIN_FLOORS_FROM}/)
  foreach(_archive ${_plain})
    if(NOT EXISTS ${_archive})
      message(FATAL_ERROR "${_archive} is missing: build the release tree first (scripts/build.sh)")
    endif()
  endforeach()
  target_link_libraries(atlas-bench PRIVATE ${_plain} atlas_sim atlas_parallel yaml-cpp embree ICU::uc ZLIB::ZLIB
                                            ${CMAKE_DL_LIBS} CLI11::CLI11)
  foreach(_lib atlas_onnxruntime atlas_mujoco)
    if(TARGET ${_lib})
      target_link_libraries(atlas-bench PRIVATE ${_lib})
    endif()
  endforeach()
else()
  target_link_libraries(atlas-bench PRIVATE atlas_run atlas_reports atlas_judging CLI11::CLI11)
endif()
# The commands compile as two unity sources: each command file spends most of its time in CLI11's
# and nlohmann-json's headers, so sixteen separate files cost about four times as much to build.
set_target_properties(atlas-bench PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)

if(ATLAS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
