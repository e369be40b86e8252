// Writing refined meshes: OBJ, PLY and GLB by extension. The files hold the vertices in order
// (OBJ and PLY at full double precision); read back through the loader they give the same
// vertices, faces and UVs to float32 precision (Assimp's), and no temporary file is left.
#include <cmath>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/mesh/load_mesh.h"
#include "engine/mesh/save_mesh.h"
#include "engine/mesh/save_obj.h"
#include "engine/mesh/save_ply.h"
#include "tests/support/generic_shapes.h"
#include "tests/support/scratch_dir.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

/// A generic closed mesh with distinct UVs per vertex (no two vertices the loader could join).
Mesh textured() {
  Mesh m = test::perturbed(test::sphere(0.5, 2), 0.01, 4);
  m.UV.resize(m.V.rows(), 2);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) m.UV.row(i) << 0.5 + 0.9 * m.V(i, 0), 0.5 + 0.9 * m.V(i, 1);
  return m;
}

class MeshExport : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshExport, RoundTripKeepsVerticesFacesAndUVs) {
  const Mesh m = textured();
  // One folder per format: ctest runs the formats as parallel processes, and each empties its own.
  const test::ScratchDir scratch(std::string("mesh-export") + GetParam());
  const std::filesystem::path& dir = scratch.path();
  const std::string path = scratch.file(std::string("m") + GetParam());
  save_mesh(m, path);
  const Mesh back = load_mesh(path);
  // PLY and GLB come back through Assimp, which reads float32 (ai_real) and emits vertices in the
  // order faces first reference them: match each read vertex to its written one. (OBJ is exact.)
  const double tol = 1e-6;
  ASSERT_EQ(back.V.rows(), m.V.rows());
  ASSERT_EQ(back.UV.rows(), m.UV.rows());
  ASSERT_EQ(back.F.rows(), m.F.rows());
  std::vector<Eigen::Index> to_written(back.V.rows());
  for (Eigen::Index i = 0; i < back.V.rows(); ++i) {
    const double d = (m.V.rowwise() - back.V.row(i)).rowwise().squaredNorm().minCoeff(&to_written[i]);
    EXPECT_LE(std::sqrt(d), tol);
    EXPECT_LE((back.UV.row(i) - m.UV.row(to_written[i])).cwiseAbs().maxCoeff(), tol);
  }
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(to_written[back.F(f, k)], m.F(f, k)) << "face " << f;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(MeshExportObj, ReadsBackBitwiseInTheSameOrder) {
  // OBJ goes through our own reader: the round trip is exact, vertex by vertex, UVs and faces too.
  const Mesh m = textured();
  const test::ScratchDir scratch("mesh-export-obj");
  const std::string path = scratch.file("m.obj");
  save_mesh(m, path);
  const Mesh back = load_mesh(path);
  EXPECT_EQ(back.V, m.V);
  EXPECT_EQ(back.UV, m.UV);
  EXPECT_EQ(back.F, m.F);
}

TEST(MeshExportText, ObjAndPlyWriteVerticesInOrderAtFullPrecision) {
  const Mesh m = textured();
  for (const std::string& text : {obj_text(m), ply_text(m)}) {
    std::istringstream in(text);
    std::string line;
    const bool obj = text.rfind("# written", 0) == 0;
    if (obj)
      std::getline(in, line);  // the comment line
    else
      while (std::getline(in, line) && line != "end_header") {
      }
    for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
      ASSERT_TRUE(std::getline(in, line));
      std::istringstream ls(line);
      std::string tag;
      if (obj) ls >> tag;
      double x, y, z;
      ls >> x >> y >> z;
      EXPECT_EQ(Eigen::RowVector3d(x, y, z), m.V.row(i)) << "vertex " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshExport, ::testing::Values(".obj", ".ply", ".glb", ".OBJ"));

TEST(MeshExportErrors, UnknownExtensionNamesTheFile) {
  try {
    save_mesh(textured(), "/tmp/out.stl");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp/out.stl"), std::string::npos);
  }
}

}  // namespace
}  // namespace atlas
