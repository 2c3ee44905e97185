// A finished run, reduced and written to a results directory: summary.json, one CSV and one
// EXR per irradiance detector. Every file is written under a temporary name and renamed, so a
// killed run never leaves a half-written file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/detector_stats.h"
#include "core/photon_tracer.h"

namespace lg {

struct run_record {
  std::string spec_name;
  std::string spec_file;
  nlohmann::json resolved_spec;
  std::vector<std::string> material_names;  // index = material id in the ledger
  std::vector<std::string> medium_names;    // index = medium id in the ledger
  std::vector<irradiance_plane> detectors;
  double emitted_lm = 0.0;  // total source flux
  uint64_t seed = 0;
  int threads = 0;
  trace_result result;
};

struct run_report {
  nlohmann::json summary;
  std::vector<detector_stats> detectors;
};

run_report reduce_run(const run_record& r);
// Writes summary.json, ID.csv and ID.exr into dir (created if missing).
void write_results(const std::string& dir, const run_record& r, const run_report& rep);
// Writes text to path atomically (temporary file, then rename).
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace lg
