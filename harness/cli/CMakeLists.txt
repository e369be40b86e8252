# The command line: each command parses its options, calls one library function and prints.
add_executable(atlas-bench main.cpp argument_checks.cpp evaluate_command.cpp place_command.cpp fidelity_command.cpp replay_command.cpp
               refine_command.cpp run_command.cpp ingest_command.cpp prompts_command.cpp report_command.cpp
               compare_command.cpp tally_command.cpp render_command.cpp clip_command.cpp judge_command.cpp elo_command.cpp)
target_include_directories(atlas-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(atlas-bench PRIVATE -Wall -Wextra)
atlas_sanitized(atlas-bench)
if(ATLAS_SANITIZE AND ATLAS_PLAIN_LAYERS_FROM)
  # The sanitizer build's command line: its own code and the libraries up to the simulator (io,
  # parallel, mesh, sim) are compiled here with the checks; the libraries above are the release
  # build's archives as they are (built plain, so compiling them again here would only cost CI
  # time). Their private dependencies are named here, in link order.
  set(_plain harness/ingest/libatlas_ingest.a harness/run/libatlas_run.a methods/atlas3d/libatlas_method_atlas3d.a
             methods/cut_plane/libatlas_method_cut_plane.a methods/make_it_stand/libatlas_method_make_it_stand.a
             methods/baseline/libatlas_method_baseline.a methods/libatlas_method.a reports/judging/libatlas_judging.a
             reports/libatlas_reports.a metrics/image/libatlas_image_metrics.a metrics/libatlas_metrics.a
             engine/clip/libatlas_clip.a engine/render/libatlas_render.a engine/query/libatlas_query.a
             engine/image/libatlas_image.a)
  list(TRANSFORM _plain PREPEND ${ATLAS_PLAIN_LAYERS_FROM}/)
  foreach(_archive ${_plain})
    if(NOT EXISTS ${_archive})
      message(FATAL_ERROR "${_archive} is missing: build the release tree first (scripts/build.sh)")
    endif()
  endforeach()
  target_include_directories(atlas-bench PRIVATE ${ATLAS_PLAIN_LAYERS_FROM}/generated)
  target_link_libraries(atlas-bench PRIVATE ${_plain} atlas_sim atlas_parallel yaml-cpp csv embree ICU::uc ZLIB::ZLIB
                                            ${CMAKE_DL_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json)
  foreach(_lib atlas_onnxruntime atlas_mujoco)
    if(TARGET ${_lib})
      target_link_libraries(atlas-bench PRIVATE ${_lib})
    endif()
  endforeach()
else()
  target_link_libraries(atlas-bench PRIVATE atlas_ingest atlas_run atlas_judging CLI11::CLI11)
endif()
# The commands compile as two unity sources: each command file spends most of its time in CLI11's
# and nlohmann-json's headers, so sixteen separate files cost about four times as much to build.
set_target_properties(atlas-bench PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# The binary stays where the docs, the scripts and the tests call it: build/atlas-bench.
set_target_properties(atlas-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
