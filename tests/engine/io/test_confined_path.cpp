// A mesh's references resolve only inside its folder: absolute paths, "..", and links that point
// out are refused, naming the reference; a missing texture is allowed where the caller says so.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/io/confined_path.h"
#include "engine/io/file_error.h"
#include "tests/support/scratch_dir.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

std::string refusal(const std::string& owner, const std::string& reference, IfMissing missing = IfMissing::kRefuse) {
  try {
    (void)resolve_reference(owner, reference, "buffer 0's uri", missing);
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), owner);
    return e.problem();
  }
  return "";
}

TEST(ConfinedPath, ReferencesStayInTheMeshsFolder) {
  const test::ScratchDir dir("confined");
  fs::create_directories(dir.path() / "mesh" / "sub");
  std::ofstream(dir.file("secret.bin")) << "s";
  std::ofstream(dir.file("mesh/a.bin")) << "a";
  std::ofstream(dir.file("mesh/sub/b.bin")) << "b";
  fs::create_symlink(dir.file("secret.bin"), dir.file("mesh/out.bin"));
  fs::create_symlink(dir.file("mesh/a.bin"), dir.file("mesh/in.bin"));
  const std::string owner = dir.file("mesh/m.gltf");
  EXPECT_EQ(resolve_reference(owner, "a.bin", "uri"), dir.file("mesh/a.bin"));
  EXPECT_EQ(resolve_reference(owner, "sub/../sub/b.bin", "uri"), dir.file("mesh/sub/b.bin"));
  EXPECT_EQ(resolve_reference(owner, "in.bin", "uri"), dir.file("mesh/in.bin"));  // a link that stays inside
  for (const std::string bad : {"/etc/passwd", "../secret.bin", "../../../../etc/passwd", "out.bin", "/dev/zero"})
    EXPECT_NE(refusal(owner, bad).find("points outside the mesh's folder"), std::string::npos) << bad;
  EXPECT_NE(refusal(owner, "../secret.bin").find("buffer 0's uri '../secret.bin'"), std::string::npos);
  EXPECT_NE(refusal(owner, "missing.bin").find("no such file"), std::string::npos);
  EXPECT_EQ(resolve_reference(owner, "missing.png", "map_Kd", IfMissing::kAllow), "");
  EXPECT_NE(refusal(owner, "sub").find("is a directory"), std::string::npos);
  EXPECT_NE(refusal(owner, std::string("a.bin\0../x", 10)).find("NUL"), std::string::npos);
  EXPECT_TRUE(lies_within(dir.file("mesh/sub/b.bin"), dir.file("mesh")));
  EXPECT_FALSE(lies_within(dir.file("mesh2/x"), dir.file("mesh")));  // a sibling whose name starts the same
}

}  // namespace
}  // namespace atlas
