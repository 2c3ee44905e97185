#include "cli/checkpoint_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/results.h"
#include "core/checkpoint.h"

namespace lg {

namespace {
constexpr const char* magic = "lightguide checkpoint 1\n";

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw checkpoint_error(path + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

std::string checkpoint_path(const std::string& dir) {
  return (std::filesystem::path(dir) / "checkpoint.lgck").string();
}

void write_checkpoint(const std::string& dir, const checkpoint_file& c) {
  std::filesystem::create_directories(dir);
  byte_writer w;
  w.text(c.meta.dump());
  w.text(c.state);
  write_file_atomic(checkpoint_path(dir), magic + w.bytes());
}

checkpoint_file read_checkpoint(const std::string& dir) {
  const std::string path = checkpoint_path(dir);
  if (!std::filesystem::exists(path))
    throw checkpoint_error(path + ": no checkpoint (runs write one when interrupted or with "
                                  "--checkpoint-every)");
  const std::string bytes = read_bytes(path);
  const std::string m = magic;
  if (bytes.compare(0, m.size(), m) != 0) throw checkpoint_error(path + ": not a lightguide checkpoint");
  const std::string body = bytes.substr(m.size());
  byte_reader r(body);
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

std::string file_fingerprint(const std::string& path) {
  const std::string bytes = read_bytes(path);
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char ch : bytes) h = (h ^ ch) * 0x100000001b3ull;
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace lg
