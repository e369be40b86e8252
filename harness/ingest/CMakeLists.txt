# Generators' outputs and prompt sets into suites: threestudio's output folders, DreamFusion's
# prompt library drawn into a seeded prompt set.
atlas_library(atlas_ingest prompt_exclusions.cpp prompt_selection.cpp prompt_set.cpp prompt_slug.cpp threestudio_ingest.cpp
              threestudio_trial.cpp)
target_link_libraries(atlas_ingest PUBLIC atlas_run atlas_random PRIVATE yaml-cpp)
