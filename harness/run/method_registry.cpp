#include "harness/run/method_registry.h"

#include <stdexcept>

#include "methods/atlas3d/atlas3d_method.h"
#include "methods/baseline/baseline_method.h"
#include "methods/cut_plane/cut_plane_method.h"
#include "methods/make_it_stand/make_it_stand_method.h"

namespace atlas {

std::vector<std::string> method_names() { return {"baseline", "atlas3d", "cut-plane", "make-it-stand"}; }

std::unique_ptr<Method> make_method(const std::string& name) {
  if (name == "baseline") return std::make_unique<BaselineMethod>();
  if (name == "atlas3d") return std::make_unique<Atlas3dMethod>();
  if (name == "cut-plane") return std::make_unique<CutPlaneMethod>();
  if (name == "make-it-stand") return std::make_unique<MakeItStandMethod>();
  std::string known;
  for (const std::string& n : method_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown method '" + name + "' (known: " + known + ")");
}

}  // namespace atlas
