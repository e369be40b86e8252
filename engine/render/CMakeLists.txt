# The renderer: threestudio's test cameras, the passes (rgb, normal, depth, mask, albedo), contact
# sheets and the fall filmstrip (which reads the simulator's poses), rays through engine/query.
atlas_library(atlas_render orbit_cameras.cpp surface_look.cpp render_view.cpp image_outline.cpp render_views.cpp
              fall_strip.cpp)
target_link_libraries(atlas_render PUBLIC atlas_sim atlas_query atlas_image atlas_parallel)
