// The error every mesh stage throws: it always names the file and what is wrong with it.
#pragma once

#include "engine/io/file_error.h"

namespace atlas {

/// A mesh that cannot be used; what() reads "<file>: <problem>".
class MeshError : public FileError {
 public:
  using FileError::FileError;
};

}  // namespace atlas
