#include "core/photon_paths.h"

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <cmath>
#include <stdexcept>

#include "core/photon_transport.h"

namespace lg {

const char* fate_name(photon_fate f) {
  switch (f) {
    case photon_fate::detected: return "detected";
    case photon_fate::absorbed: return "absorbed";
    case photon_fate::escaped: return "escaped";
    case photon_fate::returned: return "returned";
    case photon_fate::terminated: return "terminated";
  }
  return "?";
}

std::vector<photon_path> trace_photon_paths(const scene& s, const trace_settings& st,
                                            double escape_length_mm) {
  if (s.sources().empty()) throw std::invalid_argument("the scene has no sources");
  if (st.batches < 2) throw std::invalid_argument("at least two batches are needed");
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);  // as every tracing thread (Embree asks for it)
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  trace_settings with_records = st;
  with_records.record_paths = true;
  const tracer tr(s, with_records);
  tallies t = tr.make_tallies();
  std::vector<photon_path> paths;
  paths.reserve(st.photons);
  for (uint64_t i = st.first_photon; i < st.first_photon + st.photons; ++i) {
    photon_path p;
    tr.trace(i, int(i % uint64_t(st.batches)), t, [](const ray_hit&, const vec3&, double) {},
             [&](const vec3& o, const vec3& d, double length, const vec3& end) {
               if (p.points.empty()) p.points.push_back(o);  // the emission point
               p.points.push_back(std::isfinite(length) ? end : vec3(o + escape_length_mm * d));
             });
    p.fate = t.fate;  // from the channel of the ledger that went up
    p.record = t.path;
    paths.push_back(std::move(p));
  }
  return paths;
}

}  // namespace lg
