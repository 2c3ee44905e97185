// Solver state as bytes, so a run can stop and continue (`lightguide run --resume`). Values
// are stored bit for bit (doubles included): a resumed run reproduces the uninterrupted one
// exactly. The layout is little-endian with length-prefixed arrays; every read checks bounds,
// so a truncated or foreign file is an error, never a crash.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/photon_tracer.h"

namespace lg {

struct checkpoint_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class byte_writer {
 public:
  void u64(uint64_t v);
  void f64(double v);
  void text(const std::string& s);
  void u64s(const std::vector<uint64_t>& v);
  void f64s(const std::vector<double>& v);
  const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

class byte_reader {
 public:
  explicit byte_reader(const std::string& bytes) : buf_(bytes) {}
  uint64_t u64();
  double f64();
  std::string text();
  std::vector<uint64_t> u64s();
  std::vector<double> f64s();
  bool at_end() const { return pos_ == buf_.size(); }

 private:
  uint64_t count(size_t element_size);  // an array length that fits in what is left
  const std::string& buf_;
  size_t pos_ = 0;
};

// The photon tallies of a (partial) run: ledger, detector counts, batches, segments.
void write_tallies(byte_writer& w, const trace_result& r);
// Reads what write_tallies wrote; the shapes must match `like` (a result of the same scene).
trace_result read_tallies(byte_reader& r, const trace_result& like);

}  // namespace lg
