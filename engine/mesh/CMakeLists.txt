# Meshes: load (our OBJ reader; Assimp behind checks of what a file declares and a file system
# confined to the mesh's folder), orient, validate, mass properties, hulls, placement, cuts, writers.
atlas_library(atlas_mesh
  load_mesh.cpp confined_io_system.cpp declared_sizes.cpp gltf_sizes.cpp off_text.cpp load_obj.cpp load_upright.cpp
  edge_graph.cpp boundary_loops.cpp up_axis.cpp validate_mesh.cpp mass_properties.cpp convention_mass_properties.cpp
  convex_hull.cpp point_clusters.cpp place_upright.cpp cap_polygon.cpp plane_cut.cpp solid_voxels.cpp
  subdivide_midpoint.cpp surface_samples.cpp flatten_below.cpp save_obj.cpp save_ply.cpp save_glb.cpp save_mesh.cpp)
target_link_libraries(atlas_mesh PUBLIC atlas_io Eigen3::Eigen nlohmann_json::nlohmann_json
                                 PRIVATE atlas_parallel assimp::assimp Qhull::qhull_r CGAL::CGAL)
atlas_sanitized(atlas_mesh)
