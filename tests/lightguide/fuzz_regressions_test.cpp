// Every input in fuzz_regressions/ (inputs the loader or the readers once mishandled; see its
// README.md) loads to a valid result or fails with a clean error carrying a message: spec_error
// naming the spec for specs, mesh_io_error naming the file for meshes. A crash fails the binary.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "lightguide/design.h"
#include "lightguide/mesh_cgal.h"
#include "lightguide/mesh_io.h"

namespace lg {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs(const char* kind) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(LIGHTGUIDE_FUZZ_REGRESSIONS) / kind))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(fuzz_regressions, specs_load_or_fail_cleanly) {
  const auto files = inputs("spec");
  ASSERT_GE(files.size(), 5u) << "the spec regression inputs are missing";
  for (const fs::path& p : files) {
    SCOPED_TRACE(p.filename().string());
    std::ifstream in(p, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    try {
      // The fuzzer's mesh directory, so that mesh entries resolve as they did when found.
      load_design_from_text(text.str(), p.filename().string(), LIGHTGUIDE_FUZZ_MESH_DIR);
    } catch (const spec_error& e) {
      EXPECT_NE(std::string(e.what()).find(p.filename().string() + ":"), std::string::npos)
          << e.what();
    }
  }
}

void check_meshes(const char* kind) {
  const auto files = inputs(kind);
  ASSERT_GE(files.size(), 2u) << "the " << kind << " regression inputs are missing";
  for (const fs::path& p : files) {
    SCOPED_TRACE(p.filename().string());
    try {
      const triangle_mesh m = read_mesh_file(p.string());
      EXPECT_FALSE(m.triangles.empty());
      for (const auto& t : m.triangles)
        for (uint32_t v : t) ASSERT_LT(v, m.positions.size());
      for (const vec3& x : m.positions) ASSERT_TRUE(x.allFinite());
      (void)check_solid_mesh(m);
    } catch (const mesh_io_error& e) {
      // "FILE: reason" or, for text formats, "FILE:LINE: reason".
      const std::string what = e.what();
      ASSERT_EQ(what.rfind(p.string() + ":", 0), 0u) << what;
      const std::string rest = what.substr(p.string().size() + 1);
      const size_t digits = rest.find_first_not_of("0123456789");
      EXPECT_TRUE(rest.rfind(" ", 0) == 0 ||
                  (digits > 0 && digits != std::string::npos && rest.compare(digits, 2, ": ") == 0))
          << what;
    }
  }
}

TEST(fuzz_regressions, stl_files_read_or_fail_cleanly) {
  check_meshes("stl");
}
TEST(fuzz_regressions, obj_files_read_or_fail_cleanly) {
  check_meshes("obj");
}
TEST(fuzz_regressions, off_files_read_or_fail_cleanly) {
  check_meshes("off");
}

TEST(fuzz_regressions, nan_in_binary_stl_is_reported_not_merged) {
  // CGAL's reader merged the NaN vertex into another one through its point map.
  const fs::path p = fs::path(LIGHTGUIDE_FUZZ_REGRESSIONS) / "stl/nan_vertex_binary.stl";
  try {
    read_mesh_file(p.string());
    FAIL() << "NaN vertex accepted";
  } catch (const mesh_io_error& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lg
