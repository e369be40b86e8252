// One mesh to evaluate: where it is, how it is oriented, and what it is meant to be.
#pragma once

#include <string>

namespace atlas {

/// A mesh named on the command line or by a manifest entry.
struct MeshItem {
  std::string id;    ///< short name (file stem, or the manifest's id)
  std::string path;  ///< file to load
  std::string up = "+z";
  std::string prompt;  ///< text prompt the mesh stands for, if any
  double extent = 0;   ///< scale so the largest bounding-box side is this many metres (0: keep units)
  std::string error;   ///< set when the manifest entry itself is unusable
};

}  // namespace atlas
