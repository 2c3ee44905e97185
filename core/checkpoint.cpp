#include "core/checkpoint.h"

#include <cstring>

namespace lg {

void byte_writer::u64(uint64_t v) {
  for (int i = 0; i < 8; ++i) buf_.push_back(char((v >> (8 * i)) & 0xff));
}

void byte_writer::f64(double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  u64(bits);
}

void byte_writer::text(const std::string& s) {
  u64(s.size());
  buf_ += s;
}

void byte_writer::u64s(const std::vector<uint64_t>& v) {
  u64(v.size());
  for (uint64_t x : v) u64(x);
}

void byte_writer::f64s(const std::vector<double>& v) {
  u64(v.size());
  for (double x : v) f64(x);
}

uint64_t byte_reader::u64() {
  if (buf_.size() - pos_ < 8) throw checkpoint_error("checkpoint is truncated");
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= uint64_t(uint8_t(buf_[pos_ + size_t(i)])) << (8 * i);
  pos_ += 8;
  return v;
}

double byte_reader::f64() {
  const uint64_t bits = u64();
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

uint64_t byte_reader::count(size_t element_size) {
  const uint64_t n = u64();
  if (n > (buf_.size() - pos_) / element_size) throw checkpoint_error("checkpoint is truncated");
  return n;
}

std::string byte_reader::text() {
  const uint64_t n = count(1);
  std::string s = buf_.substr(pos_, n);
  pos_ += n;
  return s;
}

std::vector<uint64_t> byte_reader::u64s() {
  std::vector<uint64_t> v(count(8));
  for (uint64_t& x : v) x = u64();
  return v;
}

std::vector<double> byte_reader::f64s() {
  std::vector<double> v(count(8));
  for (double& x : v) x = f64();
  return v;
}

namespace {
bool has_angular(const trace_result& r) {
  for (const detector_counts& a : r.angular)
    if (a.cells > 0) return true;
  return false;
}
}  // namespace

void write_tallies(byte_writer& w, const trace_result& r) {
  const photon_ledger& l = r.ledger;
  for (uint64_t v : {l.emitted, l.detected, l.escaped, l.returned, l.terminated, l.absorbed_detector_back})
    w.u64(v);
  w.u64s(l.absorbed_surface);
  w.u64s(l.absorbed_bulk);
  w.u64s(r.batch_photons);
  w.u64(r.detectors.size());
  for (const detector_counts& d : r.detectors) w.u64s(d.counts);
  w.u64(r.segments);
  w.u64(r.photons_requested);
  // Only scenes with far fields write them, so checkpoints of other scenes read as before.
  if (!r.far_fields.empty()) {
    w.u64(r.far_fields.size());
    for (const detector_counts& f : r.far_fields) w.u64s(f.counts);
  }
  // Likewise angular cells: only when a detector has them.
  if (has_angular(r)) {
    w.u64(r.angular.size());
    for (const detector_counts& a : r.angular) w.u64s(a.counts);
  }
  w.u64s(l.absorbed_by_surface);
  w.u64s(l.escaped_by);
  w.u64s(l.returned_by);
}

trace_result read_tallies(byte_reader& in, const trace_result& like) {
  trace_result r = like;
  photon_ledger& l = r.ledger;
  for (uint64_t* v : {&l.emitted, &l.detected, &l.escaped, &l.returned, &l.terminated,
                      &l.absorbed_detector_back})
    *v = in.u64();
  const auto same_size = [](const auto& a, const auto& b, const char* what) {
    if (a.size() != b.size())
      throw checkpoint_error(std::string("checkpoint does not fit the scene: ") + what + " has " +
                             std::to_string(a.size()) + " entries, the scene " +
                             std::to_string(b.size()));
  };
  std::vector<uint64_t> v = in.u64s();
  same_size(v, like.ledger.absorbed_surface, "absorbed_surface");
  l.absorbed_surface = std::move(v);
  v = in.u64s();
  same_size(v, like.ledger.absorbed_bulk, "absorbed_bulk");
  l.absorbed_bulk = std::move(v);
  v = in.u64s();
  same_size(v, like.batch_photons, "batch_photons");
  r.batch_photons = std::move(v);
  if (in.u64() != like.detectors.size()) throw checkpoint_error("checkpoint does not fit the scene: detector count");
  for (detector_counts& d : r.detectors) {
    v = in.u64s();
    same_size(v, d.counts, "detector counts");
    d.counts = std::move(v);
  }
  r.segments = in.u64();
  r.photons_requested = in.u64();
  if (!like.far_fields.empty()) {
    if (in.u64() != like.far_fields.size())
      throw checkpoint_error("checkpoint does not fit the scene: far-field count");
    for (detector_counts& f : r.far_fields) {
      v = in.u64s();
      same_size(v, f.counts, "far-field counts");
      f.counts = std::move(v);
    }
  }
  if (has_angular(like)) {
    if (in.u64() != like.angular.size())
      throw checkpoint_error("checkpoint does not fit the scene: angular detector count");
    for (detector_counts& a : r.angular) {
      v = in.u64s();
      same_size(v, a.counts, "angular counts");
      a.counts = std::move(v);
    }
  }
  for (auto [into, what] : {std::pair{&l.absorbed_by_surface, "absorbed_by_surface"},
                            std::pair{&l.escaped_by, "escaped_by"}, std::pair{&l.returned_by, "returned_by"}}) {
    v = in.u64s();
    same_size(v, *into, what);
    *into = std::move(v);
  }
  if (!l.closes() || !l.places_close()) throw checkpoint_error("checkpoint ledger does not close");
  return r;
}

}  // namespace lg
