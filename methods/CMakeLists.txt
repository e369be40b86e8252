# Methods the benchmark runs (floor above the metrics): Atlas3D's losses and refinement, the baseline.

# ceres::Jet is header-only: take Ceres's include directory for it, not the solver library with
# its glog, gflags and SuiteSparse link closure.
find_package(Ceres 2.1 REQUIRED QUIET)
add_library(atlas_jet INTERFACE)
target_include_directories(atlas_jet SYSTEM INTERFACE
                           $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(atlas_jet INTERFACE Eigen3::Eigen)

atlas_floor(atlas_methods
  atlas3d/l_stable.cpp
  atlas3d/l_margin.cpp
  atlas3d/l_normal.cpp
  atlas3d/l_b_lap.cpp
  atlas3d/l_stand.cpp
  atlas3d/mass_properties_vjp.cpp
)
target_link_libraries(atlas_methods PUBLIC atlas_metrics PRIVATE atlas_jet)

# The Method interface and the refinement methods behind it (baseline; Atlas3D's loop in
# post-processing mode: Adam, the fidelity term standing in for SDS, the Guidance seam).
target_sources(atlas_methods PRIVATE
  method_config.cpp
  make_method.cpp
  refine_log.cpp
  baseline/baseline_method.cpp
  atlas3d/adam.cpp
  atlas3d/point_grid.cpp
  atlas3d/l_fidelity.cpp
  atlas3d/refine_config.cpp
  atlas3d/refine_atlas3d.cpp
  atlas3d/stand_check.cpp
  atlas3d/pull_back.cpp
  atlas3d/atlas3d_method.cpp
  cut_plane/cut_plane_method.cpp
  make_it_stand/make_it_stand_method.cpp
)
