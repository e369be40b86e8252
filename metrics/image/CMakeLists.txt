# The metrics that look at the mesh: the render metric (views, sheets, the fall filmstrip into the
# store) and the CLIP score over the rendered views.
atlas_library(atlas_image_metrics render_metric.cpp clip_metric.cpp)
target_link_libraries(atlas_image_metrics PUBLIC atlas_metrics atlas_render atlas_clip)
