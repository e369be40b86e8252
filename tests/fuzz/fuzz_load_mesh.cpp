// libFuzzer target: bytes as a mesh file of one format (ATLAS_FUZZ_EXTENSION: .obj, .off, .ply or
// .stl), through our own checks and readers and then Assimp, as `atlas-bench evaluate` reads a file.
// Any exception is a refused file; a crash, a sanitizer report or a leak is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "mesh/load_mesh.h"
#include "mesh/validate_mesh.h"

#ifndef ATLAS_FUZZ_EXTENSION
#error "define ATLAS_FUZZ_EXTENSION"
#endif

namespace {

/// The file every input is written to (the readers take paths), removed when the fuzzer exits.
char input_path[64];

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::snprintf(input_path, sizeof input_path, "/tmp/atlas-fuzz-%d%s", int(::getpid()), ATLAS_FUZZ_EXTENSION);
  std::atexit([] { std::remove(input_path); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::FILE* f = std::fopen(input_path, "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    const atlas::Mesh m = atlas::load_mesh(input_path);
    (void)atlas::validate_mesh(m);
  } catch (const std::exception&) {
  }
  return 0;
}
