# Counter-based random numbers (header-only): a draw is a function of its key, so results do not
# depend on threads or order.
atlas_library(atlas_random INTERFACE)
