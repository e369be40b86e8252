#include "harness/ingest/generator_axes.h"

#include <stdexcept>

namespace atlas {

const std::vector<GeneratorAxes>& known_generators() {
  static const std::vector<GeneratorAxes> all = {
      {"trellis", "+y", "to_glb turns its z-up mesh y-up (postprocessing_utils.py)"},
      {"sf3d", "+y", "the GLB is rotated from its z-up frame to y-up before export (system.py)"},
      {"shap-e", "+z", "decoded meshes are written as decoded, in its z-up frame (rendering/mesh.py)"},
      {"triposr", "+z", "run.py exports the marching-cubes mesh unrotated, in its z-up frame (tsr/utils.py)"},
      {"threestudio", "+z", "the exporter writes v_pos as is, in its z-up world (utils/saving.py)"},
  };
  return all;
}

const GeneratorAxes& generator_axes(const std::string& name) {
  std::string names;
  for (const GeneratorAxes& g : known_generators()) {
    if (g.name == name) return g;
    names += (names.empty() ? "" : ", ") + g.name;
  }
  throw std::invalid_argument("unknown generator '" + name + "' (known: " + names + ")");
}

}  // namespace atlas
