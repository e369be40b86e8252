# The baseline: the mesh as given.
atlas_library(atlas_method_baseline baseline_method.cpp)
target_link_libraries(atlas_method_baseline PUBLIC atlas_method)
