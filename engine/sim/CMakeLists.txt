# The simulator: physics profiles, the one body model, contacts, the one stepping loop, platforms.
atlas_library(atlas_sim physics_profile.cpp build_sim_model.cpp simulate.cpp placed_body.cpp platform.cpp
              place_on_platform.cpp tilt.cpp)
target_link_libraries(atlas_sim PUBLIC atlas_mesh)
atlas_sanitized(atlas_sim)
