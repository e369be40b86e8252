# The physical metrics, each a function of (mesh, physics profile, settings) behind the Metric
# interface: static stability, TRD and tilt, perturbation success, the DSO protocol (native and in
# MuJoCo), surface distances. No renderer, no ONNX Runtime: methods link this.
atlas_library(atlas_metrics trd.cpp static_stability.cpp dso_protocol.cpp perturbation_success.cpp mujoco_dso.cpp
              surface_distance.cpp dso_geometry.cpp metric_params.cpp standard_metrics.cpp
              placed_verdict.cpp)
target_link_libraries(atlas_metrics PUBLIC atlas_sim atlas_query atlas_parallel atlas_random PRIVATE PkgConfig::nanoflann)
if(TARGET atlas_mujoco)
  target_link_libraries(atlas_metrics PRIVATE atlas_mujoco)
  target_compile_definitions(atlas_metrics PRIVATE ATLAS_WITH_MUJOCO)
endif()

add_subdirectory(image)
