#include "engine/mesh/load_mesh.h"

#include <memory>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "engine/io/file_error.h"
#include "engine/io/regular_file.h"
#include "engine/mesh/confined_io_system.h"
#include "engine/mesh/declared_sizes.h"
#include "engine/mesh/file_extension.h"
#include "engine/mesh/gltf_sizes.h"
#include "engine/mesh/load_obj.h"
#include "engine/mesh/mesh_error.h"
#include "engine/mesh/off_text.h"

namespace atlas {
namespace {

/// Assimp's reason, in our words where its own misleads.
std::string assimp_reason(const std::string& why) {
  if (why.empty()) return "unknown format";
  if (why.find("contains no faces") != std::string::npos || why.find("has no faces") != std::string::npos ||
      why.find("no valid faces") != std::string::npos)
    return "point cloud: no faces (" + why + ")";
  return why;
}

/// The file's bytes, read once: every check and reader sees the same bytes.
std::string file_bytes(const std::string& path) {
  try {
    std::string bytes = open_regular_file(path).read_all();
    if (bytes.empty()) throw MeshError(path, "empty file");
    return bytes;
  } catch (const MeshError&) {
    throw;
  } catch (const FileError& e) {
    throw MeshError(path, e.problem());
  }
}

/// The checks a format gets before Assimp reads it; returns the text Assimp is to read instead of
/// the file's bytes (an OFF's geometry without its comments), or "" for the bytes as they are.
std::string check_before_assimp(const std::string& path, const std::string& ext, const std::string& bytes) {
  if (ext == ".ply") check_ply_sizes(path, bytes);
  if (ext == ".stl") check_stl_sizes(path, bytes);
  if (ext == ".gltf" || ext == ".glb") check_gltf_sizes(path, bytes, ext == ".glb");
  if (ext != ".off") return "";
  // OFF declares its sizes up front; a file that declares more than it can hold would make
  // Assimp allocate for the declared counts (gigabytes from a few bytes) before failing. An OFF
  // with comments (anywhere, as CGAL writes them; Assimp's reader stops at one after a value) is
  // given to Assimp as its plain geometry.
  const std::string geometry = bytes.find('#') != std::string::npos ? off_geometry(path, bytes) : "";
  check_off_counts(path, geometry.empty() ? bytes : geometry, bytes.size());
  check_off_faces(path, geometry.empty() ? bytes : geometry);
  return geometry;
}

Mesh load_checked(const std::string& path, const std::string& bytes) {
  const std::string ext = lowercase_extension(path);
  check_text_encoding(path, bytes.substr(0, 512), ext == ".obj" || ext == ".off");
  // OBJ is read by our own reader, which keeps the file's vertex order and double precision.
  if (ext == ".obj") return load_obj(path, bytes);
  const std::string rewritten = check_before_assimp(path, ext, bytes);
  const std::string& served = rewritten.empty() ? bytes : rewritten;

  Assimp::Importer importer;
  // Points and lines are dropped: only surfaces carry volume. Identical vertices are joined so that
  // topology (closedness, manifoldness) can be read off the index buffer; node transforms are
  // baked in so a glTF scene arrives in its own world frame.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                         aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure;
  // Every file Assimp opens goes through the confined system (the importer owns and deletes it).
  auto io = std::make_unique<ConfinedIOSystem>(path, served);
  const ConfinedIOSystem& files = *io;
  importer.SetIOHandler(io.release());
  const aiScene* scene = importer.ReadFile(path, flags);
  if (const std::string* refused = files.first_refusal(scene == nullptr))
    throw MeshError(path, "refers to " + *refused);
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
      out.F.row(fcount++) << static_cast<int>(vbase + face.mIndices[0]), static_cast<int>(vbase + face.mIndices[1]),
          static_cast<int>(vbase + face.mIndices[2]);
    }
    vbase += mesh->mNumVertices;
  }
  out.F.conservativeResize(fcount, 3);
  if (fcount == 0) throw MeshError(path, "contains no triangles");
  if (!out.V.allFinite()) throw MeshError(path, "has non-finite (NaN or infinite) vertex coordinates");
  return out;
}

}  // namespace

Mesh load_mesh(const std::string& path) {
  const std::string bytes = file_bytes(path);
  try {
    return load_checked(path, bytes);
  } catch (const MeshError&) {
    throw;
  } catch (const FileError& e) {  // a reference's check, which names the mesh as its owner
    throw MeshError(path, e.file() == path ? e.problem() : e.what());
  }
}

}  // namespace atlas
