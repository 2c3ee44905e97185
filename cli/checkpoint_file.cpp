#include "cli/checkpoint_file.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/results.h"
#include "core/checkpoint.h"
#include "core/input_file.h"
#include "core/ray_file.h"
#include "lightguide/design.h"

namespace lg {

namespace {
// Version 2 adds the checksum line: FNV-1a 64 over everything after it, so any damaged byte
// (a flipped bit, a truncated copy) is refused instead of resumed into nonsense.
constexpr const char* magic = "lightguide checkpoint 2\n";
constexpr const char* magic_v1 = "lightguide checkpoint 1\n";

uint64_t fnv1a(const std::string& bytes, size_t from = 0) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = from; i < bytes.size(); ++i) h = (h ^ static_cast<unsigned char>(bytes[i])) * 0x100000001b3ull;
  return h;
}

std::string hex16(uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

// Checkpoints hold photon tallies and eye segments: large, but a file beyond this is not one.
constexpr uint64_t max_checkpoint_bytes = 16ull << 30;

std::string read_bytes(const std::string& path, uint64_t limit, const std::string& what) {
  try {
    return read_input_file(path, limit, what);
  } catch (const input_file_error& e) {
    throw checkpoint_error(e.what());
  }
}
}  // namespace

std::string checkpoint_path(const std::string& dir) {
  return (std::filesystem::path(dir) / "checkpoint.lgck").string();
}

void write_checkpoint(const std::string& dir, const checkpoint_file& c) {
  std::filesystem::create_directories(dir);
  write_file_atomic(checkpoint_path(dir), checkpoint_bytes(c));
}

checkpoint_file read_checkpoint(const std::string& dir) {
  const std::string path = checkpoint_path(dir);
  if (!std::filesystem::exists(path))
    throw checkpoint_error(path + ": no checkpoint (runs write one when interrupted or with "
                                  "--checkpoint-every)");
  return parse_checkpoint(read_bytes(path, max_checkpoint_bytes, "a checkpoint"), path);
}

std::string checkpoint_bytes(const checkpoint_file& c) {
  byte_writer w;
  w.text(c.meta.dump());
  w.text(c.state);
  const std::string body = w.bytes();
  return magic + hex16(fnv1a(body)) + " " + std::to_string(body.size()) + "\n" + body;
}

checkpoint_file parse_checkpoint(const std::string& bytes, const std::string& path) {
  const std::string m = magic;
  if (bytes.compare(0, m.size(), magic_v1) == 0)
    throw checkpoint_error(path + ": written by an older lightguide (no checksum); run it afresh");
  if (bytes.compare(0, m.size(), m) != 0) throw checkpoint_error(path + ": not a lightguide checkpoint");
  // The checksum line: 16 hex digits, a space, the body's length in bytes.
  const size_t line_end = bytes.find('\n', m.size());
  unsigned long long length = 0;
  char sum[17] = {};
  if (line_end == std::string::npos || line_end - m.size() > 40 ||
      std::sscanf(bytes.c_str() + m.size(), "%16[0-9a-f] %llu", sum, &length) != 2)
    throw checkpoint_error(path + ": damaged (no checksum line); run it afresh");
  const size_t body_size = bytes.size() - line_end - 1;
  if (body_size < length)
    throw checkpoint_error(path + ": damaged (truncated: " + std::to_string(body_size) + " of " +
                           std::to_string(length) + " bytes); run it afresh");
  if (body_size != length || bytes.compare(m.size(), line_end - m.size(),
                                           hex16(fnv1a(bytes, line_end + 1)) + " " + std::to_string(length)) != 0)
    throw checkpoint_error(path + ": damaged (checksum mismatch: the file changed after it was "
                                  "written); run it afresh");
  const std::string body = bytes.substr(line_end + 1);
  byte_reader r(body);  // holds a reference: body must outlive it
  checkpoint_file c;
  try {
    c.meta = nlohmann::json::parse(r.text());
    c.state = r.text();
  } catch (const std::exception& e) {
    throw checkpoint_error(path + ": " + e.what());
  }
  if (!r.at_end()) throw checkpoint_error(path + ": trailing bytes after the state");
  return c;
}

void remove_checkpoint(const std::string& dir) {
  std::error_code ec;
  std::filesystem::remove(checkpoint_path(dir), ec);
}

std::string text_fingerprint(const std::string& bytes) { return hex16(fnv1a(bytes)); }

std::string file_fingerprint(const std::string& path) {
  try {
    // The largest input a spec reads: ray files (2 GiB), meshes (1 GiB), specs.
    return hex16(fnv1a(read_input_file(path, std::max(max_ray_file_bytes, max_mesh_bytes), "an input file")));
  } catch (const input_file_error& e) {
    throw spec_error(e.what());
  }
}

}  // namespace lg
