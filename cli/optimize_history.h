// What `lightguide optimize --resume DIR` reads back, checked before it is trusted (every
// mode: pattern, scalar, combined).
//
// history.csv: read as an input file (a regular file up to 64 MiB: no FIFO, device or
// folder), its header compared with the mode's, every row with the header's number of
// fields, each cell read whole (numbers finite or empty for undefined, counts in digits,
// "true"/"false"), and the runs numbered 0, 1, 2, ... in order: a duplicated, missing,
// reordered or garbled row is an error naming the file, the line and the column (never a bare
// "stod").
//
// optimize.json: the spec the optimisation started with, its folder, the photons, the
// fingerprints of every file the spec reads (meshes, photometric and ray files: a changed
// file would mix old and new runs) and a checksum over all of it, so an edited or damaged
// state is refused; a malformed file is an error naming it, not a raw JSON exception.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lightguide/design.h"

namespace lg {

class history_rows {
 public:
  // Throws spec_error "FILE: ..." (missing, not a regular file, another header, a bad row).
  history_rows(const std::string& file, const std::string& header);
  size_t size() const { return rows_.size(); }
  // Column 0: the run number, which must be the row's index.
  int run(size_t row) const;
  double number(size_t row, size_t col) const;  // empty: NaN
  uint64_t count(size_t row, size_t col) const;  // digits only, >= 1
  int integer(size_t row, size_t col, int lo, int hi) const;
  bool flag(size_t row, size_t col) const;  // "true" or "false"

 private:
  [[noreturn]] void fail(size_t row, size_t col, const std::string& what) const;
  std::string file_;
  std::vector<std::string> names_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<int> lines_;
};

// optimize.json's content: spec, spec_file, base_dir, photons (0: the spec's), the inputs of
// the base design with their fingerprints, and its checksum.
nlohmann::json optimize_state(const nlohmann::json& spec, const std::string& file, const std::string& base_dir,
                              uint64_t photons, const design& base);
// DIR/optimize.json read back: throws spec_error naming the file when it is missing,
// malformed, edited (checksum), or when a file the spec reads changed since.
nlohmann::json read_optimize_state(const std::string& dir);
// After the base design is loaded again on resume: the files it reads are those recorded.
void check_optimize_inputs(const nlohmann::json& state, const design& base, const std::string& dir);

}  // namespace lg
