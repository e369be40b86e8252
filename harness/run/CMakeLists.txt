# The benchmark run: suites, rows and shards, evaluation records, the results store and its claim,
# provenance, the registries of methods and metrics, and the store's rows as a GPTEval3D tournament.
atlas_library(atlas_run
  manifest.cpp record.cpp shared_records.cpp provenance.cpp store_claim.cpp refine_cost.cpp suite.cpp
  results_store.cpp benchmark_rows.cpp benchmark_run.cpp run_request.cpp evaluate_mesh.cpp refine_mesh.cpp run_progress.cpp replay_trial.cpp
  method_registry.cpp metric_registry.cpp tournament_export.cpp)
add_dependencies(atlas_run atlas_version_header)
target_include_directories(atlas_run PUBLIC ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(atlas_run PUBLIC atlas_method_baseline atlas_method_atlas3d atlas_method_cut_plane
                                       atlas_method_make_it_stand atlas_image_metrics
                              PRIVATE atlas_reports)
