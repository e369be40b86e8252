# The paper's first baseline: cut with a horizontal plane a little above the lowest vertex, cap it.
atlas_library(atlas_method_cut_plane cut_plane_method.cpp)
target_link_libraries(atlas_method_cut_plane PUBLIC atlas_method atlas_metrics)
