// Test helper: writes CLIP's preprocessing of image files (clip_preprocess at side S) as raw
// float32, CHW per image, one file per image, for the Python checks against the reference.
// Usage: atlas_clip_dump_preprocessed S OUT_DIR IMAGE...
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <vector>

#include "engine/clip/clip_preprocess.h"
#include "engine/image/oiio_library.h"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s S OUT_DIR IMAGE...\n", argv[0]);
    return 2;
  }
  const int side = std::atoi(argv[1]);
  try {
    for (int i = 3; i < argc; ++i) {
      const atlas::Image8 image = atlas::oiio_read_rgb8(argv[i]);
      std::vector<float> out(size_t(3) * side * side);
      atlas::clip_preprocess(image, side, out.data());
      const std::filesystem::path file =
          std::filesystem::path(argv[2]) / (std::filesystem::path(argv[i]).stem().string() + ".f32");
      std::ofstream(file, std::ios::binary)
          .write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size() * 4));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
