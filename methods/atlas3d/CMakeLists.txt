# Atlas3D's refinement in post-processing mode: its losses with their vertex gradients (L_stand
# through the recorded simulation, L_stable, L_normal, L_b-lap; L_margin and the fidelity term are
# ours), Adam, the restarts, the check and the pull-back.
atlas_library(atlas_method_atlas3d
  l_stable.cpp l_margin.cpp l_normal.cpp l_b_lap.cpp l_stand.cpp step_vjp.cpp mass_properties_vjp.cpp adam.cpp point_grid.cpp
  l_fidelity.cpp refine_config.cpp atlas3d_loop.cpp stand_check.cpp pull_back.cpp atlas3d_method.cpp)
target_link_libraries(atlas_method_atlas3d PUBLIC atlas_method atlas_metrics PRIVATE atlas_jet atlas_parallel)
