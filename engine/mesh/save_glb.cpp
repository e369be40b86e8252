#include "engine/mesh/save_glb.h"

#include <stdexcept>

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include "engine/io/write_atomic.h"

namespace atlas {

std::string glb_bytes(const Mesh& mesh) {
  const bool uv = mesh.UV.rows() == mesh.V.rows() && mesh.UV.rows() > 0;
  // aiScene owns and deletes (with delete / delete[]) every array and object it points to, so the
  // scene graph is built with new, as Assimp requires; nothing here is freed by hand.
  aiScene scene;
  scene.mRootNode = new aiNode("atlas-bench");
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMeshes = 1;
  scene.mMeshes = new aiMesh* [1] { new aiMesh() };
  aiMesh& m = *scene.mMeshes[0];
  m.mMaterialIndex = 0;
  m.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m.mNumVertices = static_cast<unsigned>(mesh.V.rows());
  m.mVertices = new aiVector3D[m.mNumVertices];
  for (unsigned i = 0; i < m.mNumVertices; ++i)
    m.mVertices[i] = aiVector3D(static_cast<ai_real>(mesh.V(i, 0)), static_cast<ai_real>(mesh.V(i, 1)),
                                static_cast<ai_real>(mesh.V(i, 2)));
  if (uv) {
    m.mNumUVComponents[0] = 2;
    m.mTextureCoords[0] = new aiVector3D[m.mNumVertices];
    for (unsigned i = 0; i < m.mNumVertices; ++i)
      m.mTextureCoords[0][i] = aiVector3D(static_cast<ai_real>(mesh.UV(i, 0)), static_cast<ai_real>(mesh.UV(i, 1)), 0);
  }
  m.mNumFaces = static_cast<unsigned>(mesh.F.rows());
  m.mFaces = new aiFace[m.mNumFaces];
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    m.mFaces[f].mNumIndices = 3;
    m.mFaces[f].mIndices = new unsigned[3]{static_cast<unsigned>(mesh.F(f, 0)), static_cast<unsigned>(mesh.F(f, 1)),
                                           static_cast<unsigned>(mesh.F(f, 2))};
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(&scene, "glb2");
  if (blob == nullptr) throw std::runtime_error(std::string("GLB export failed: ") + exporter.GetErrorString());
  return std::string(static_cast<const char*>(blob->data), blob->size);
}

void save_glb(const Mesh& mesh, const std::string& path) {
  try {
    write_file_atomic(path, glb_bytes(mesh));
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    throw std::runtime_error(what.rfind(path, 0) == 0 ? what : path + ": " + what);
  }
}

}  // namespace atlas
