# Generators' outputs and prompt sets into suites: threestudio's output folders, any generator's
# folders of mesh files, DreamFusion's prompt library drawn into a seeded prompt set.
atlas_library(atlas_ingest folder_ingest.cpp generator_axes.cpp prompt_exclusions.cpp prompt_map.cpp prompt_selection.cpp
              prompt_set.cpp prompt_slug.cpp suite_paths.cpp threestudio_ingest.cpp threestudio_trial.cpp)
target_link_libraries(atlas_ingest PUBLIC atlas_run atlas_random PRIVATE yaml-cpp csv)
