// What each major text- or image-to-3D generator's exported meshes use as up, read from its own
// code (docs/ingest.md cites the lines): `ingest folder --generator` sets a source's up axis by it.
#pragma once

#include <string>
#include <vector>

namespace atlas {

/// One generator's export convention.
struct GeneratorAxes {
  std::string name;  ///< as --generator takes it
  std::string up;    ///< the exported file's up axis
  std::string note;  ///< where that comes from, in a few words
};

/// The generators known: trellis, sf3d, shap-e, triposr, threestudio.
const std::vector<GeneratorAxes>& known_generators();

/// The generator called `name`; throws std::invalid_argument listing the known ones.
const GeneratorAxes& generator_axes(const std::string& name);

}  // namespace atlas
