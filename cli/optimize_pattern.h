// Pattern mode's shared state (cli/optimize_command.h): where the detector's profile runs
// along the guide, the judged region, and the runs' specs with zone densities written in. The
// combined mode (cli/optimize_combined.h) uses the same, with its parameters in the base.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli/optimize_spec.h"
#include "cli/pattern_update.h"
#include "lightguide/design.h"

namespace lg {

// Where the detector's profile runs along the guide: z = z0 + scale * position.
struct profile_axis {
  std::string axis;  // "x" or "y" rows of ID_profile.csv
  double z0 = 0.0, scale = 1.0;
  double half_across = 0.0, half_along = 0.0;
};

// The state the runs share, fixed before the first.
struct plan {
  nlohmann::json spec;  // the whole spec, optimize block included
  std::string file, base_dir;
  nlohmann::json base;  // without the optimize block, file paths absolute
  optimize_settings s;
  profile_axis axis;
  std::pair<double, double> region;
  double start = 0.0, end = 0.0;
  std::vector<double> initial;
};

// The spec without the optimize block, every file it names (meshes, ies and ray files) made
// absolute (the runs' specs live in run folders).
nlohmann::json base_spec(const nlohmann::json& spec, const std::string& base_dir);

// d: the base loaded. Throws spec_error when the detector does not run along the guide.
plan make_plan(const nlohmann::json& spec, const std::string& file, const std::string& base_dir,
               const nlohmann::json& base, const design& d, const optimize_settings& s);

// The detector's ID_profile.csv of a run folder, as (z along the guide, value, stderr), z rising.
std::vector<profile_point> read_profile(const std::filesystem::path& run_dir, const std::string& id,
                                        const profile_axis& a);

// The run's spec: the base with the zone densities (and the region as the detector's ROI).
nlohmann::json run_spec(const plan& p, const std::vector<double>& density);

// Densities that load (holes that fit): a step from `from` to `to` that makes holes overlap is
// halved (in the log) until they fit, at most 8 times; nullopt when even the smallest does not.
std::optional<std::vector<double>> fitting(const plan& p, const std::vector<double>& from, std::vector<double> to);

}  // namespace lg
