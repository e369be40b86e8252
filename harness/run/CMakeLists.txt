# The benchmark run (floor above the methods): work items, evaluation records, suites, the results
# store, provenance.
atlas_floor(atlas_run
  manifest.cpp
  record.cpp
  shared_measures.cpp
  provenance.cpp
  store_claim.cpp
  refine_measures.cpp
  suite.cpp
  results_store.cpp
  benchmark_rows.cpp
  benchmark_run.cpp
  prompt_set.cpp
  prompt_slug.cpp
  prompt_exclusions.cpp
  prompt_selection.cpp
  threestudio_trial.cpp
  threestudio_ingest.cpp
  evaluate_mesh.cpp
)
add_dependencies(atlas_run atlas_version_header)
target_include_directories(atlas_run PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(atlas_run PUBLIC atlas_methods PRIVATE yaml-cpp)
