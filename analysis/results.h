// A finished run, reduced and written to a results directory: summary.json, a CSV and an EXR
// per irradiance detector (plus ID_axial.csv for a cylinder, ID_angular.csv with angular cells), and an EXR, a PNG preview and a
// CSV per luminance camera (meters are read in summary.json). Every CSV starts with its header
// row; its units, meanings and the run it came from are in a sidecar FILE.csv.json. Every file
// is written under a temporary name and renamed, so a killed run never leaves a half-written
// file.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/angular_receiver.h"
#include "analysis/detector_stats.h"
#include "analysis/far_field.h"
#include "analysis/uniformity.h"
#include "core/camera.h"
#include "core/integrator.h"

namespace lg {

struct run_record {
  std::string spec_name;
  std::string spec_file;
  nlohmann::json resolved_spec;
  std::vector<std::string> material_names;  // index = material id in the ledger
  std::vector<std::string> medium_names;    // index = medium id in the ledger
  std::vector<std::string> surface_names;   // index = surface id: "object/role" or a detector id
  std::vector<std::string> entrance_names;  // index = entrance port
  std::vector<irradiance_detector> detectors;
  std::vector<luminance_camera> cameras;
  std::vector<far_field_detector> far_fields;  // their tallies: out.photons.far_fields
  double emitted_lm = 0.0;  // total source flux
  uint64_t seed = 0;
  int threads = 0;
  double confidence = 0.95;  // of every error bound
  std::string method;        // "auto", "sppm", "forward" or "path"
  solver_output out;         // estimates and the photon tallies (ledger) of the run
  std::vector<std::string> warnings;  // about the scene, found before the run
};

struct camera_stats {
  std::string id;
  bool meter = false;  // a luminance meter: one pixel
  int width = 0, height = 0;
  std::vector<estimate> pixels;  // cd/m^2, row 0 at the top
  estimate mean;                 // of the pixels, with its error (correlations kept)
  double mean_cd_m2 = 0.0, min_cd_m2 = 0.0, max_cd_m2 = 0.0;
};

struct run_report {
  nlohmann::json summary;
  std::vector<detector_stats> detectors;  // the primary estimate (sppm, or the histogram)
  std::vector<uniformity_result> uniformity;  // per detector, of the primary estimate
  std::vector<camera_stats> cameras;
  std::vector<far_field_stats> far_fields;
  std::vector<angular_stats> angular;  // detectors with angular cells, in detector order
};

run_report reduce_run(const run_record& r);
// The spec entry of detector `id` in a resolved spec (null if absent).
const nlohmann::json& detector_spec_entry(const nlohmann::json& resolved_spec, const std::string& id);
struct write_options {
  bool csv_grid = false;  // also ID_grid.csv: matrix form, first row x and first column y (mm)
};
// Writes every result file into dir (created if missing).
void write_results(const std::string& dir, const run_record& r, const run_report& rep,
                   const write_options& opt = {});
// Writes text to path atomically (temporary file, then rename).
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace lg
