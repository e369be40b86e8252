// Hostile and odd mesh files, generated here: each is refused fast with a message that names the
// file and the real cause, or (a BOM, CGAL's inline comments) read as the format's own readers do.
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include "engine/mesh/load_mesh.h"
#include "engine/mesh/load_obj.h"
#include "engine/mesh/load_upright.h"
#include "engine/mesh/mass_properties.h"
#include "engine/mesh/mesh_error.h"
#include "engine/mesh/validate_mesh.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

class HostileInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("atlas-hostile-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
  /// load_mesh's error for `path`, which must come within a second.
  std::string error_of(const std::string& path) {
    const auto t0 = std::chrono::steady_clock::now();
    std::string what;
    try {
      load_mesh(path);
    } catch (const MeshError& e) {
      what = e.what();
      EXPECT_EQ(e.file(), path);
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0) << path;
    EXPECT_FALSE(what.empty()) << "no error for " << path;
    return what;
  }
  fs::path dir_;
};

const char* kTetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

TEST_F(HostileInput, OffCountsBehindCommentsAreChecked) {
  EXPECT_HAS(error_of(write("a.off", "OFF\n# c\n1000000000 1 0\n0 0 0\n")), "declares 1000000000 vertices");
  EXPECT_HAS(error_of(write("b.off", "# lead\nOFF\n1000000000 1 0\n")), "declares 1000000000 vertices");
  EXPECT_HAS(error_of(write("c.off", "OFF 1000000000 1 0\n0 0 0\n")), "declares 1000000000 vertices");
  EXPECT_HAS(error_of(write("d.off", "OFF\n\n4 1000000000 0\n0 0 0\n")), "1000000000 faces");
  // Found by the OFF fuzz target: a keyword with digits glued on, which Assimp still reads as OFF
  // before allocating for the next line's counts (56 GB here).
  EXPECT_HAS(error_of((fs::path(ATLAS_SOURCE_DIR) / "tests/fuzz/findings/off-keyword-with-digits.off").string()),
             "declares 3535235358 vertices");
  // And counts with a fraction glued on, whose digits Assimp reads as the count.
  EXPECT_HAS(error_of((fs::path(ATLAS_SOURCE_DIR) / "tests/fuzz/findings/off-count-with-fraction.off").string()),
             "declares 353535235358 vertices");
  // Counts the data lines could hold only if the header's own lines counted (found by fuzzing: the
  // comment rewrite read a vertex past the end of its lines).
  EXPECT_HAS(error_of((fs::path(ATLAS_SOURCE_DIR) / "tests/fuzz/findings/off-counts-past-the-data.off").string()),
             "declares 3 vertices and 1 faces but the file has 2 lines of data");
}

TEST_F(HostileInput, AGltfSkinWithoutInverseBindMatricesIsRefusedBeforeAssimp) {
  // Found by the glTF fuzz target: Assimp 5.2 dereferences a skin's missing inverseBindMatrices
  // (SIGSEGV in evaluate). The same file with the key spelt right loads.
  const fs::path finding =
      fs::path(ATLAS_SOURCE_DIR) / "tests/fuzz/findings/gltf-skin-without-inverse-bind-matrices.gltf";
  EXPECT_HAS(error_of(finding.string()), "skin 0 has no inverseBindMatrices");
  std::ifstream in(finding, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find("inverseMiBndatrices"), 19, "inverseBindMatrices");
  EXPECT_NO_THROW(load_mesh(write("spelt.gltf", text)));
}

TEST_F(HostileInput, PlyListLengthsAreCheckedAgainstTheFile) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uint uint vertex_indices\nend_header\n";
  s.append(36, '\0');
  const uint32_t count = 0xFFFFFFF0u;
  s.append(reinterpret_cast<const char*>(&count), 4);
  s.append(12, '\0');
  EXPECT_HAS(error_of(write("list.ply", s)), "declares a list of 4294967280 items");
  EXPECT_HAS(error_of(write("ascii.ply",
                            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                            "end_header\n0 0 0\n1 0 0\n0 1 0\n99999999 0 1 2\n")),
             "declares a list of 99999999 items");
  EXPECT_HAS(error_of(write("count.ply",
                            "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                            "property float x\nend_header\n")),
             "declares 4000000000 'vertex' elements");
}

TEST_F(HostileInput, PlyHeadersAreReadStrictly) {
  // Found by the PLY fuzz target (tests/fuzz/findings/ply-element-without-count.ply): a header
  // without end_header, whose element line lacks its count, made Assimp's reader loop forever.
  EXPECT_HAS(error_of(write("nocount.ply", "ply\nformat ascii 1.0\nelement vertex0\n1 2 3\nend_header\n1 2 3\n")),
             "PLY header line 3: 'element vertex0' is not 'element NAME COUNT'");
  EXPECT_HAS(error_of(write("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\nend_header\n1\n")),
             "unknown type 'flot'");
  EXPECT_HAS(error_of(write("format.ply", "ply\nformat utf8 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n")),
             "is not 'format ascii|binary_little_endian|binary_big_endian VERSION'");
  const fs::path findings = fs::path(ATLAS_SOURCE_DIR) / "tests/fuzz/findings";
  EXPECT_HAS(error_of((findings / "ply-element-without-count.ply").string()), "PLY header has no end_header line");
  // And an end_header line with more on it, on which Assimp's reader loops too.
  EXPECT_HAS(error_of((findings / "ply-end-header-with-more.ply").string()),
             "ends in 'end_headeralp', not 'end_header'");
  EXPECT_HAS(error_of((findings / "ply-magic-in-capitals.ply").string()),
             "is not a PLY file: it does not start with 'ply'");
  EXPECT_HAS(error_of((findings / "ply-magic-twice.ply").string()), "its first line is not 'ply'");
  // Also found by it: a face of one corner, on which Assimp's triangulation asserts and aborts.
  EXPECT_HAS(error_of((findings / "ply-face-of-one-corner.ply").string()), "corners; a face needs at least 3");
  EXPECT_HAS(error_of((findings / "ply-face-line-of-garbage.ply").string()), "corners; a face needs at least 3");
  // And a header of lines with unknown keywords, no format and bytes that are not text, after
  // which Assimp corrupted its heap (seen under ASan as "CHECK failed").
  EXPECT_HAS(error_of((findings / "ply-unknown-header-lines.ply").string()),
             "PLY header line 2: 'fo flop ' comes before the format line");
  EXPECT_HAS(error_of(write("nul.ply", std::string("ply\nformat ascii 1.0\ncomment a\0b\nelement vertex 1\n", 50) +
                                           "property float x\nend_header\n1\n")),
             "PLY header line 3: has the control byte 0x00");
  EXPECT_HAS(error_of(write("noformat.ply", "ply\nelement vertex 1\nproperty float x\nend_header\n1\n")),
             "'element vertex 1' comes before the format line");
  EXPECT_HAS(error_of(write("novertex.ply",
                            "ply\nformat ascii 1.0\nelement face 0\n"
                            "property list uchar int vertex_indices\nend_header\n")),
             "PLY header declares no 'vertex' element");
  // A control byte in an ASCII body, after which Assimp's triangulation asserted and aborted.
  EXPECT_HAS(error_of((findings / "ply-ascii-body-with-control-bytes.ply").string()),
             "ASCII PLY body line 7 has the control byte 0x04");
  // A second 'vertex' element, after which Assimp corrupted its heap and the process aborted.
  EXPECT_HAS(error_of((findings / "ply-vertex-element-twice.ply").string()),
             "PLY header line 16: element 'vertex' is declared again (first on line 3)");
  EXPECT_HAS(error_of(write("twice.ply",
                            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                            "element vertex 1\nproperty float x\nend_header\n1\n1\n")),
             "PLY header line 5: element 'vertex' is declared again (first on line 3)");
  // A line of text without its comment keyword after the format line, as Blender 2.47 wrote, is read.
  EXPECT_HAS(error_of(write("blender.ply",
                            "ply\nformat ascii 1.0\nCreated by Blender3D 247\nelement vertex 3\n"
                            "property float x\nproperty float y\nproperty float z\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n")),
             "point cloud: no faces");
}

TEST_F(HostileInput, ObjFacesHaveACornerLimit) {
  std::string s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
  for (size_t i = 0; i < kMaxFaceCorners + 1; ++i) s += " 1";
  EXPECT_HAS(error_of(write("long.obj", s + "\n")), "more than 65536 corners, the limit");
}

TEST_F(HostileInput, ObjNumbersThatAreNotFiniteOrNotWholeWords) {
  EXPECT_HAS(error_of(write("nan.obj", std::string("v 0 0 0\nv 1 nan 0\n") + kTetra)),
             "line 2, column 5: coordinate 2 ('nan') is not a finite number");
  EXPECT_HAS(error_of(write("inf.obj", std::string("v inf 0 0\n") + kTetra)),
             "coordinate 1 ('inf') is not a finite number");
  EXPECT_HAS(error_of(write("big.obj", std::string("v 0 0 1e400\n") + kTetra)),
             "coordinate 3 ('1e400') is not a finite number");
  EXPECT_HAS(error_of(write("xyz.obj", std::string("v 0 0 0xyz\n") + kTetra)),
             "line 1, column 7: '0xyz' is not a number");
  EXPECT_HAS(error_of(write("exp.obj", std::string("v 0 0 3.1+e2\n") + kTetra)), "'3.1+e2' is not a number");
  EXPECT_HAS(error_of(write("idx.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1abc 2 3\n")),
             "line 4, column 3: face corner '1abc' is not an index");
}

TEST_F(HostileInput, EncodingsAreNamed) {
  const Mesh bom = load_mesh(write("bom.obj", std::string("\xEF\xBB\xBF") + kTetra));
  EXPECT_EQ(bom.V.rows(), 4);  // the first vertex is kept
  std::string utf16 = "\xFF\xFE";
  for (char c : std::string(kTetra)) utf16 += c, utf16 += '\0';
  EXPECT_HAS(error_of(write("utf16.obj", utf16)), "UTF-16");
  EXPECT_HAS(error_of(write("utf16.off", "\xFE\xFF\0O\0F\0F")), "UTF-16");
  std::string nul = "v\0 0 0 0\n";
  EXPECT_HAS(error_of(write("nul.obj", std::string(nul.data(), 9))), "NUL bytes");
}

TEST_F(HostileInput, PointCloudsAreNamed) {
  const char* ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_HAS(error_of(write("cloud.ply", ply)), ": point cloud: no faces");
  EXPECT_HAS(error_of(write("cloud.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n")), ": point cloud: no faces");
}

TEST_F(HostileInput, CgalInlineCommentsAreRead) {
  const Mesh m = load_mesh(write("colours.off",
                                 "# lead\nCOFF\n4 4 0\n\n0 0 0 0.9 0 0 #red\n1 0 0 0 0 0.9\n0 1 0 1 0 0# x\n"
                                 "0 0 1 0 1 0\n3 0 2 1 0.9 0 0 #f\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"));
  EXPECT_EQ(m.V.rows(), 4);
  EXPECT_EQ(m.F.rows(), 4);
}

TEST_F(HostileInput, NoVolumeSaysWhy) {
  const Mesh flat = test::unit_triangle();
  EXPECT_HAS(no_volume_reason(flat), "flat");
  Mesh cloud = flat;
  cloud.F.resize(0, 3);
  EXPECT_HAS(no_volume_reason(cloud), "point cloud");
  Mesh open = load_mesh(write("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\n"));
  EXPECT_HAS(no_volume_reason(open), "is open (");
}

TEST_F(HostileInput, ABowtieVertexIsCounted) {
  Mesh bowtie;  // two triangles that share only vertex 0
  bowtie.V.resize(5, 3);
  bowtie.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0;
  bowtie.F.resize(2, 3);
  bowtie.F << 0, 1, 2, 0, 3, 4;
  EXPECT_EQ(validate_mesh(bowtie).non_manifold_vertices, 1);
  Mesh fan = bowtie;  // the same vertex with one connected fan
  fan.F << 0, 1, 2, 0, 2, 3;
  EXPECT_EQ(validate_mesh(fan).non_manifold_vertices, 0);
  const Mesh tetra = load_mesh(write("tetra.obj", kTetra));
  EXPECT_EQ(validate_mesh(tetra).non_manifold_vertices, 0);
  EXPECT_TRUE(validate_mesh(tetra).closed);
}

TEST_F(HostileInput, ExtentScalesHugeAndTinyMeshesWithoutCollapse) {
  for (double scale : {1e30, 1e-12}) {
    std::ostringstream obj;
    obj.precision(17);
    for (int i = 0; i < 8; ++i)  // a cube of side `scale`, one side away from the origin
      obj << "v " << scale * (1 + (i & 1)) << " " << scale * (1 + ((i >> 1) & 1)) << " " << scale * (1 + ((i >> 2) & 1))
          << "\n";
    obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    const Mesh m = load_upright(write("cube.obj", obj.str()), "+z", MassConvention::kExact, 1.0);
    const Eigen::Vector3d size = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).transpose();
    EXPECT_NEAR(size.x(), 1.0, 1e-12) << scale;
    EXPECT_NEAR(size.y(), 1.0, 1e-12) << scale;
    EXPECT_NEAR(size.z(), 1.0, 1e-12) << scale;
    EXPECT_NEAR(mass_properties(m, MassConvention::kExact, 1.0).volume, 1.0, 1e-9) << scale;
  }
}

// Issue 31 §2-§5: glTF and GLB, STL and OFF declarations, and references, before Assimp.

/// 48 bytes of float32 positions (a tetrahedron) and 24 of uint16 indices (its 4 faces).
std::string tetra_buffer(uint16_t first_index = 0) {
  const float p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint16_t f[12] = {first_index, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return std::string(reinterpret_cast<const char*>(p), 48) + std::string(reinterpret_cast<const char*>(f), 24);
}

/// The tetrahedron's glTF document with its one buffer at `buffer` (a JSON object's text).
std::string tetra_gltf(const std::string& buffer, const std::string& images = "[]") {
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "buffers": [)" +
         buffer + R"(],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 1]},
                  {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}],
    "images": )" +
         images + "}";
}

/// A GLB of `json` and `bin`, with its JSON chunk's length given as `json_length` (0: the truth).
std::string glb(std::string json, const std::string& bin, uint32_t json_length = 0) {
  json.append((4 - json.size() % 4) % 4, ' ');
  auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string body = u32(json_length ? json_length : uint32_t(json.size())) + "JSON" + json +
                           u32(uint32_t(bin.size())) + std::string("BIN\0", 4) + bin;
  return "glTF" + u32(2) + u32(uint32_t(12 + body.size())) + body;
}

TEST_F(HostileInput, GlbAndGltfSizesAreCheckedBeforeAssimp) {
  const std::string ok = tetra_gltf(R"({"byteLength": 72})");
  EXPECT_EQ(load_mesh(write("ok.glb", glb(ok, tetra_buffer()))).F.rows(), 4);
  EXPECT_HAS(error_of(write("json.glb", glb(ok, tetra_buffer(), 0xFFFFFFF0u))),
             "its JSON chunk declares 4294967280 bytes");
  EXPECT_HAS(error_of(write("bin.glb", glb(tetra_gltf(R"({"byteLength": 1000000000})"), tetra_buffer()))),
             "buffer 0 declares 1000000000 bytes but the BIN chunk holds 72");
  std::string counted = ok;
  counted.replace(counted.find("\"count\": 4"), 10, "\"count\": 400000000");
  EXPECT_HAS(error_of(write("count.glb", glb(counted, tetra_buffer()))), "accessor 0 declares 400000000 elements");
  EXPECT_HAS(error_of(write("index.glb", glb(ok, tetra_buffer(9)))),
             "face 1 (index 0) refers to vertex 9 but 4 are defined");
  EXPECT_HAS(error_of(write("short.glb", "glTF")), "too short for a GLB");
}

TEST_F(HostileInput, GltfReferencesStayInTheMeshsFolder) {
  fs::create_directories(dir_ / "mesh");
  write("secret.bin", tetra_buffer());
  write("mesh/own.bin", tetra_buffer());
  fs::create_symlink(dir_ / "secret.bin", dir_ / "mesh" / "link.bin");
  auto gltf = [&](const std::string& uri) {
    return write("mesh/m.gltf", tetra_gltf(R"({"byteLength": 72, "uri": ")" + uri + "\"}"));
  };
  EXPECT_EQ(load_mesh(gltf("own.bin")).F.rows(), 4);
  for (const std::string uri : {"/etc/passwd", "../secret.bin", "../../../../../etc/passwd", "link.bin", "/dev/zero"})
    EXPECT_HAS(error_of(gltf(uri)), "points outside the mesh's folder");
  ASSERT_EQ(::mkfifo((dir_ / "mesh" / "fifo.bin").c_str(), 0600), 0);
  EXPECT_HAS(error_of(gltf("fifo.bin")), "buffer 0's uri 'fifo.bin': is a FIFO");
  const std::string inline_buffer =
      "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/"
      "AAACAAEAAAABAAMAAAADAAIAAQACAAMA";
  EXPECT_EQ(load_mesh(gltf(inline_buffer)).F.rows(), 4);  // a data URI is no reference
  EXPECT_HAS(error_of(write("mesh/img.gltf",
                            tetra_gltf(R"({"byteLength": 72, "uri": "own.bin"})", R"([{"uri": "../x.png"}])"))),
             "image 0's uri '../x.png' points outside");
}

TEST_F(HostileInput, ObjMaterialLibrariesStayInTheFolder) {
  fs::create_directories(dir_ / "mesh");
  write("outside.mtl", "newmtl a\nmap_Kd t.png\n");
  EXPECT_HAS(error_of(write("mesh/a.obj", std::string("mtllib ../outside.mtl\n") + kTetra)),
             "mtllib '../outside.mtl' points outside");
  ASSERT_EQ(::mkfifo((dir_ / "mesh" / "fifo.mtl").c_str(), 0600), 0);
  EXPECT_HAS(error_of(write("mesh/b.obj", std::string("mtllib fifo.mtl\n") + kTetra)), "is a FIFO");
  write("mesh/own.mtl", "newmtl a\nmap_Kd /etc/passwd\n");
  EXPECT_HAS(error_of(write("mesh/c.obj", std::string("mtllib own.mtl\n") + kTetra)),
             "map_Kd '/etc/passwd' points outside");
  EXPECT_EQ(load_mesh(write("mesh/d.obj", std::string("mtllib missing.mtl\n") + kTetra)).F.rows(), 4);  // renders grey
}

TEST_F(HostileInput, StlAndOffDeclarationsAreChecked) {
  std::string stl(80, '\0');
  const uint32_t count = 1000000000u;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  stl.append(50, '\0');
  EXPECT_HAS(error_of(write("count.stl", stl)), "binary STL declares 1000000000 triangles");
  EXPECT_HAS(error_of(write("short.stl", "abc")), "is neither ASCII STL");
  EXPECT_HAS(error_of(write("empty-solid.stl", "solid x\nendsolid x\n")), "holds no facet");
  const std::string off = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 ";
  EXPECT_EQ(load_mesh(write("ok.off", off + "3\n")).F.rows(), 4);
  EXPECT_HAS(error_of(write("i99.off", off + "99\n")), "face 4 refers to vertex 99 but 4 are defined");
  EXPECT_HAS(error_of(write("neg.off", off + "-1\n")), "face 4: corner 3 ('-1') is not a vertex index");
  EXPECT_HAS(
      error_of(write("commented.off",
                     "# CGAL\nOFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 7 # c\n")),
      "refers to vertex 7");
  std::string decagon = "OFF\n12 1 0\n";
  for (int i = 0; i < 12; ++i)
    decagon += std::to_string(i % 3) + " " + std::to_string(i / 3) + " " + std::to_string(i % 2) + "\n";
  EXPECT_HAS(error_of(write("many.off", decagon + "10 0 1 2 3 4 5 6 7 8 9\n")),
             "has 10 corners; the OFF reader takes 1 to 9");
}

}  // namespace
}  // namespace atlas
