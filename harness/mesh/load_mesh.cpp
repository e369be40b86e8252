#include "mesh/load_mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "mesh/file_extension.h"
#include "mesh/load_obj.h"
#include "mesh/mesh_error.h"

namespace atlas {
namespace {

// OFF and PLY headers declare element counts up front; a file that declares more vertices or
// faces than its size could hold is corrupt, and handing it to Assimp would make it try to
// allocate for the declared count (seconds of work, or memory exhaustion) before failing.
void check_declared_counts(const std::string& path, uintmax_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string first;
  if (!(in >> first)) return;
  auto too_many = [&](const std::string& what, long double count, long double min_bytes_each) {
    if (count < 0 || count * min_bytes_each > static_cast<long double>(bytes))
      throw MeshError(path, "header declares " + std::to_string(static_cast<long long>(count)) + " " + what +
                                " but the file has only " + std::to_string(bytes) + " bytes (truncated or corrupt)");
  };
  if (first == "OFF" || first == "COFF" || first == "NOFF" || first == "CNOFF") {
    long double nv = 0, nf = 0;
    if (in >> nv >> nf) {
      too_many("vertices", nv, 6);  // "0 0 0\n"
      too_many("faces", nf, 8);     // "3 0 1 2\n"
    }
  } else if (first == "ply") {
    std::string line;
    bool binary = false;
    while (std::getline(in, line) && line.rfind("end_header", 0) != 0) {
      std::istringstream ls(line);
      std::string word, name;
      ls >> word;
      if (word == "format") {
        ls >> name;
        binary = name != "ascii";
      } else if (word == "element") {
        long double n = 0;
        ls >> name >> n;
        too_many(name + " elements", n, binary ? 1 : 2);
      }
    }
  }
}

}  // namespace

Mesh load_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MeshError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw MeshError(path, "is a directory, not a mesh");
  const uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) throw MeshError(path, "cannot read its size: " + ec.message());
  if (bytes == 0) throw MeshError(path, "empty file");
  check_declared_counts(path, bytes);
  // OBJ is read by our own reader, which keeps the file's vertex order and double precision.
  if (lowercase_extension(path) == ".obj") return load_obj(path);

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
  bool any_uv = false, any_colour = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if ((mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    nv += mesh->mNumVertices;
    nf += mesh->mNumFaces;
    any_uv = any_uv || mesh->HasTextureCoords(0);
    any_colour = any_colour || mesh->HasVertexColors(0);
  }
  if (nf == 0) throw MeshError(path, "contains no triangles");

  Mesh out;
  out.source = path;
  out.V.resize(static_cast<Eigen::Index>(nv), 3);
  out.F.resize(static_cast<Eigen::Index>(nf), 3);
  if (any_uv) out.UV = Eigen::MatrixX2d::Zero(static_cast<Eigen::Index>(nv), 2);
  if (any_colour) out.C = Eigen::MatrixX3d::Constant(static_cast<Eigen::Index>(nv), 3, 0.5);
  Eigen::Index vbase = 0, fcount = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if ((mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& p = mesh->mVertices[i];
      out.V.row(vbase + i) << p.x, p.y, p.z;
      if (any_uv && mesh->HasTextureCoords(0))
        out.UV.row(vbase + i) << mesh->mTextureCoords[0][i].x, mesh->mTextureCoords[0][i].y;
      if (any_colour && mesh->HasVertexColors(0)) {
        const aiColor4D& c = mesh->mColors[0][i];
        out.C.row(vbase + i) = Eigen::Vector3d(c.r, c.g, c.b).cwiseMax(0.0).cwiseMin(1.0).transpose();
      }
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
