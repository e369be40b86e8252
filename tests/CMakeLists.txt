find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(atlas_tests
  mesh/shapes.cpp
  mesh/test_mass_properties.cpp
  mesh/test_load_mesh.cpp
  mesh/test_validate_mesh.cpp
  sim/test_free_fall.cpp
  sim/test_rigid_rotation.cpp
  sim/test_contacts.cpp
  metrics/test_box_stability.cpp
)
target_include_directories(atlas_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atlas_tests PRIVATE atlas_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(atlas_tests DISCOVERY_TIMEOUT 60)
