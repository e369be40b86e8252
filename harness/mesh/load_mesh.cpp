#include "mesh/load_mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>
#include <vector>

#include "mesh/declared_sizes.h"
#include "mesh/file_extension.h"
#include "mesh/load_obj.h"
#include "mesh/mesh_error.h"
#include "mesh/off_text.h"

namespace atlas {
namespace {

/// The whole file.
std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(path, "cannot be opened");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The first bytes of a file (to recognise its encoding).
std::string head_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(512, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  return head;
}

/// Assimp's reason, in our words where its own misleads.
std::string assimp_reason(const std::string& why) {
  if (why.empty()) return "unknown format";
  if (why.find("contains no faces") != std::string::npos || why.find("has no faces") != std::string::npos ||
      why.find("no valid faces") != std::string::npos)
    return "point cloud: no faces (" + why + ")";
  return why;
}

}  // namespace

Mesh load_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MeshError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw MeshError(path, "is a directory, not a mesh");
  if (!std::filesystem::is_regular_file(path, ec))
    throw MeshError(path, "is not a regular file (a FIFO, device or socket), not a mesh");
  const uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) throw MeshError(path, "cannot read its size: " + ec.message());
  if (bytes == 0) throw MeshError(path, "empty file");
  const std::string ext = lowercase_extension(path);
  check_text_encoding(path, head_of(path), ext == ".obj" || ext == ".off");
  // OBJ is read by our own reader, which keeps the file's vertex order and double precision.
  if (ext == ".obj") return load_obj(path);
  // OFF and PLY declare their sizes up front; a file that declares more than it can hold would make
  // Assimp allocate for the declared counts (gigabytes from a few bytes) before failing. An OFF
  // with comments (anywhere, as CGAL writes them; Assimp's reader stops at one after a value) is
  // given to Assimp as its plain geometry.
  std::string off_text;
  if (ext == ".ply") check_ply_sizes(path, read_bytes(path));
  if (ext == ".off") {
    const std::string text = read_bytes(path);
    if (text.find('#') != std::string::npos) off_text = off_geometry(path, text);
    check_off_counts(path, off_text.empty() ? text : off_text, bytes);
  }

  Assimp::Importer importer;
  // Points and lines are dropped: only surfaces carry volume. Identical vertices are joined so that
  // topology (closedness, manifoldness) can be read off the index buffer; node transforms are
  // baked in so a glTF scene arrives in its own world frame.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_SortByPType | aiProcess_PreTransformVertices |
                         aiProcess_ValidateDataStructure;
  const aiScene* scene = off_text.empty() ? importer.ReadFile(path, flags)
                                          : importer.ReadFileFromMemory(off_text.data(), off_text.size(), flags, "off");
  if (scene == nullptr) {
    const std::string why = assimp_reason(importer.GetErrorString());
    throw MeshError(path, why.rfind("point cloud", 0) == 0 ? why : "unreadable: " + why);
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
