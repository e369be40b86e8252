# The paper's second baseline: Make-It-Stand's inner carving (Prévost et al. 2013).
atlas_library(atlas_method_make_it_stand make_it_stand_method.cpp)
target_link_libraries(atlas_method_make_it_stand PUBLIC atlas_method atlas_metrics)
