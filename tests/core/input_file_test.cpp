// read_input_file reads only regular files within a size limit, and says why not: a FIFO
// blocked the loaders forever, /dev/urandom filled memory, a symlink loop gave a raw error.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "core/input_file.h"

namespace lg {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("lightguide_input_file_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string error_of(const std::string& path, uint64_t max_bytes = max_spec_bytes,
                     const std::string& what = "a spec file") {
  try {
    read_input_file(path, max_bytes, what);
  } catch (const input_file_error& e) {
    return e.what();
  }
  return "";
}

TEST(input_file, reads_a_regular_file_whole) {
  const std::string p = (scratch() / "a.json").string();
  std::ofstream(p, std::ios::binary) << std::string("{\"a\": 1}\n\0x", 11);
  EXPECT_EQ(read_input_file(p, 100, "a spec file"), std::string("{\"a\": 1}\n\0x", 11));
  EXPECT_EQ(read_input_file(p, 11, "a spec file").size(), 11u);  // exactly at the limit
}

TEST(input_file, a_fifo_is_refused_at_once) {
  const std::string p = (scratch() / "fifo.json").string();
  fs::remove(p);
  ASSERT_EQ(mkfifo(p.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(error_of(p), p + ": is not a regular file (a FIFO)");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  fs::remove(p);
}

TEST(input_file, devices_and_directories_are_refused) {
  EXPECT_EQ(error_of("/dev/urandom"), "/dev/urandom: is not a regular file (a character device)");
  const std::string d = scratch().string();
  EXPECT_EQ(error_of(d), d + ": is not a regular file (a directory)");
}

TEST(input_file, missing_files_and_symlink_loops_are_named) {
  const fs::path dir = scratch();
  EXPECT_EQ(error_of((dir / "missing.json").string()), (dir / "missing.json").string() + ": no such file");
  const fs::path a = dir / "loop_a.json", b = dir / "loop_b.json";
  fs::remove(a), fs::remove(b);
  fs::create_symlink(b, a);
  fs::create_symlink(a, b);
  const std::string e = error_of(a.string());
  EXPECT_EQ(e.rfind(a.string() + ": too many levels of symbolic links", 0), 0u) << e;
}

TEST(input_file, a_file_over_the_limit_is_refused_before_reading) {
  // Sparse: 2 GiB on paper and nothing on disk; reading it would take 2 GiB of memory.
  const std::string p = (scratch() / "huge.stl").string();
  { std::ofstream(p, std::ios::binary); }
  fs::resize_file(p, 2ull << 30);
  EXPECT_EQ(error_of(p, max_mesh_bytes, "a mesh file"),
            p + ": is 2147483648 bytes (2 GiB); a mesh file may be at most 1 GiB");
  fs::remove(p);
  const std::string small = (scratch() / "small.json").string();
  std::ofstream(small) << std::string(100, ' ');
  EXPECT_EQ(error_of(small, max_spec_bytes / (1 << 20), "a spec file"),
            small + ": is 100 bytes (100 bytes); a spec file may be at most 64 bytes");
}

TEST(input_file, limits_print_in_binary_units) {
  EXPECT_EQ(byte_size_text(max_spec_bytes), "64 MiB");
  EXPECT_EQ(byte_size_text(max_mesh_bytes), "1 GiB");
  EXPECT_EQ(byte_size_text(1500), "1.5 kB");
}

}  // namespace
}  // namespace lg
