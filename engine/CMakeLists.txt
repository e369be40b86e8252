# The engine: everything below the metrics, one library per folder.
foreach(part io parallel random mesh sim query image render clip)
  add_subdirectory(${part})
endforeach()
