# The harness: the run loop and its store, the ingestion of generators' outputs, the command line.
add_subdirectory(run)
add_subdirectory(ingest)
add_subdirectory(cli)
