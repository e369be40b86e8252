# The Embree scene of a mesh: closest points and ray hits (every Embree call is in embree_scene.cpp).
atlas_library(atlas_query embree_scene.cpp)
target_link_libraries(atlas_query PUBLIC Eigen3::Eigen PRIVATE embree)
