# The process's one scheduler.
atlas_library(atlas_parallel task_pool.cpp)
target_link_libraries(atlas_parallel PUBLIC Threads::Threads)
atlas_sanitized(atlas_parallel)
