# The Method interface: a method refines a mesh under a config and logs what it did. Each method is
# a folder of its own; the registry that names them is harness/run's.
atlas_library(atlas_method method.cpp method_config.cpp refine_log.cpp)
target_link_libraries(atlas_method PUBLIC atlas_mesh atlas_io)

# ceres::Jet is header-only: take Ceres's include directory for it, not the solver library with
# its glog, gflags and SuiteSparse link closure.
find_package(Ceres 2.1 REQUIRED QUIET)
add_library(atlas_jet INTERFACE)
target_include_directories(atlas_jet SYSTEM INTERFACE $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(atlas_jet INTERFACE Eigen3::Eigen)

foreach(method baseline atlas3d cut_plane make_it_stand)
  add_subdirectory(${method})
endforeach()
