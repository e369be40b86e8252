# atlas_library(NAME [INTERFACE] SOURCES...): one folder's library. Every library includes from the
# repository's root ("engine/mesh/mesh.h", "metrics/trd.h"), so an include names the folder, and so
# the layer, it comes from; tests/docs/test_layering.py checks those names against the links.
function(atlas_library name)
  if(ARGV1 STREQUAL "INTERFACE")
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    return()
  endif()
  add_library(${name} ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

# Compiles `target` with ASan and UBSan checks in the sanitizer build (no-op otherwise).
function(atlas_sanitized target)
  if(ATLAS_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all
                                             -fno-omit-frame-pointer)
  endif()
endfunction()
