// The registry of refinement methods: a name in, a Method out.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "methods/method.h"

namespace atlas {

/// The method called `name`. Throws std::invalid_argument listing the known names otherwise.
std::unique_ptr<Method> make_method(const std::string& name);

/// The names make_method accepts.
std::vector<std::string> method_names();

}  // namespace atlas
