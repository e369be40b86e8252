# Meshes: load (our OBJ reader; Assimp behind checks of what a file declares and a file system
# confined to the mesh's folder), orient, validate, mass properties, hulls, placement, cuts, writers.
atlas_library(atlas_mesh
  load_mesh.cpp confined_io_system.cpp declared_sizes.cpp gltf_sizes.cpp off_text.cpp load_obj.cpp load_upright.cpp
  edge_graph.cpp boundary_loops.cpp up_axis.cpp validate_mesh.cpp mass_properties.cpp face_sums_avx2.cpp convention_mass_properties.cpp
  convex_hull.cpp point_clusters.cpp place_upright.cpp cap_polygon.cpp plane_cut.cpp solid_voxels.cpp
  subdivide_midpoint.cpp surface_samples.cpp flatten_below.cpp save_obj.cpp save_ply.cpp save_glb.cpp save_mesh.cpp)
target_link_libraries(atlas_mesh PUBLIC atlas_io Eigen3::Eigen nlohmann_json::nlohmann_json
                                 PRIVATE atlas_parallel assimp::assimp Qhull::qhull_r CGAL::CGAL)
# The 4-lane face sums: AVX2 without FMA (so no multiply-add is fused; every lane rounds as the
# 2-lane build does), called only on CPUs that report AVX2.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(face_sums_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
endif()
atlas_sanitized(atlas_mesh)
