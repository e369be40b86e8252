#include "mesh/load_mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <system_error>
#include <vector>

#include "mesh/mesh_error.h"

namespace atlas {

Mesh load_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MeshError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw MeshError(path, "is a directory, not a mesh");
  if (std::filesystem::file_size(path, ec) == 0) throw MeshError(path, "empty file");

  Assimp::Importer importer;
  // Points and lines are dropped: only surfaces carry volume. Identical vertices are joined so that
  // topology (closedness, manifoldness) can be read off the index buffer; node transforms are
  // baked in so a glTF scene arrives in its own world frame.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_SortByPType | aiProcess_PreTransformVertices |
                         aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    throw MeshError(path, "unreadable: " + (why.empty() ? std::string("unknown format") : why));
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 && scene->mNumMeshes == 0)
    throw MeshError(path, "incomplete scene with no meshes");

  size_t nv = 0, nf = 0;
  bool any_uv = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if ((mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    nv += mesh->mNumVertices;
    nf += mesh->mNumFaces;
    any_uv = any_uv || mesh->HasTextureCoords(0);
  }
  if (nf == 0) throw MeshError(path, "contains no triangles");

  Mesh out;
  out.source = path;
  out.V.resize(static_cast<Eigen::Index>(nv), 3);
  out.F.resize(static_cast<Eigen::Index>(nf), 3);
  if (any_uv) out.UV = Eigen::MatrixX2d::Zero(static_cast<Eigen::Index>(nv), 2);
  Eigen::Index vbase = 0, fcount = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if ((mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& p = mesh->mVertices[i];
      out.V.row(vbase + i) << p.x, p.y, p.z;
      if (any_uv && mesh->HasTextureCoords(0))
        out.UV.row(vbase + i) << mesh->mTextureCoords[0][i].x, mesh->mTextureCoords[0][i].y;
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.F.row(fcount++) << static_cast<int>(vbase + face.mIndices[0]),
          static_cast<int>(vbase + face.mIndices[1]), static_cast<int>(vbase + face.mIndices[2]);
    }
    vbase += mesh->mNumVertices;
  }
  out.F.conservativeResize(fcount, 3);
  if (fcount == 0) throw MeshError(path, "contains no triangles");
  if (!out.V.allFinite()) throw MeshError(path, "has non-finite (NaN or infinite) vertex coordinates");
  return out;
}

}  // namespace atlas
