// libFuzzer target: bytes as a mesh file of one format (ATLAS_FUZZ_EXTENSION: .obj, .off, .ply,
// .stl, .gltf or .glb), through our own checks and readers and then Assimp, as `atlas-bench
// evaluate` reads a file. Any exception is a refused file; a crash, a sanitizer report or a leak is
// a finding. The input lives in a folder of its own, beside one 4 kB buffer.bin, so that a glTF's
// references resolve (or are refused) the same way on every run.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <sys/stat.h>

#include "engine/mesh/load_mesh.h"
#include "engine/mesh/validate_mesh.h"

#ifndef ATLAS_FUZZ_EXTENSION
#error "define ATLAS_FUZZ_EXTENSION"
#endif

namespace {

/// The fuzzer's folder and the file every input is written to (the readers take paths).
std::string folder, input_path;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  folder = "/tmp/atlas-fuzz-" + std::to_string(::getpid());
  std::filesystem::create_directories(folder);
  input_path = folder + "/input" ATLAS_FUZZ_EXTENSION;
  if (std::FILE* f = std::fopen((folder + "/buffer.bin").c_str(), "wb")) {
    const std::string zeros(4096, '\0');
    std::fwrite(zeros.data(), 1, zeros.size(), f);
    std::fclose(f);
  }
  std::atexit([] {
    std::error_code ignored;
    std::filesystem::remove_all(folder, ignored);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::FILE* f = std::fopen(input_path.c_str(), "wb");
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
