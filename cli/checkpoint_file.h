// DIR/checkpoint.lgck: what `lightguide run` needs to continue an interrupted run. A header
// (JSON: the spec's path and fingerprint, the solver, the overrides given on the command line
// and how far the run got) and the solver state as bytes (core/checkpoint.h). Written under a
// temporary name and renamed, so a kill leaves the previous checkpoint or the new one.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace lg {

struct checkpoint_file {
  nlohmann::json meta;
  std::string state;
};

std::string checkpoint_path(const std::string& dir);
void write_checkpoint(const std::string& dir, const checkpoint_file& c);
// Throws checkpoint_error naming the file when it is missing, truncated or not a checkpoint.
checkpoint_file read_checkpoint(const std::string& dir);
void remove_checkpoint(const std::string& dir);
// The file's bytes: magic line, "CHECKSUM LENGTH" line (FNV-1a 64 of the body, in hex, and
// its size), then the body (header JSON and state, length-prefixed). parse_checkpoint refuses
// any other bytes with a checkpoint_error naming path.
std::string checkpoint_bytes(const checkpoint_file& c);
checkpoint_file parse_checkpoint(const std::string& bytes, const std::string& path);
// FNV-1a over the file's bytes, as 16 hex digits: resuming refuses a spec that changed.
std::string file_fingerprint(const std::string& path);
// The same over bytes in memory.
std::string text_fingerprint(const std::string& bytes);

}  // namespace lg
