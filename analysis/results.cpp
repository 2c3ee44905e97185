#include "analysis/results.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <random>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "analysis/axial_emission.h"
#include "analysis/detector_png.h"
#include "analysis/profile.h"
#include "analysis/report_html.h"
#include "core/exr_image.h"
#include "core/replicate_stats.h"

namespace lg {
namespace {

// What produced a detector's cells, in words for the CSV header.
std::string estimator_text(const run_record& r, size_t detector) {
  if (r.out.method == solver_method::forward) return "photon histogram";
  const std::string& e = r.out.detectors[detector].estimator;
  if (e == "histogram+path") return "photon histogram and path-traced samples, weighted by their variances";
  if (e == "histogram") return "photon histogram";
  if (e == "sppm") return "SPPM kernel estimate";
  return e;
}

// What a detector's illuminance is of, for the CSV sidecars.
std::string illuminance_meaning(const irradiance_detector& d) {
  if (!d.receiver) return "illuminance (lm/m^2) on the front side";
  const std::string side = receiver_side_name(d);
  const std::string from = side == "both" ? "either side" : "the " + side;
  if (d.measure == attach_kind::incident) return "illuminance (lm/m^2) of the light arriving at the faces from " + from;
  if (d.measure == attach_kind::exiting) return "exitance (lm/m^2) of the light leaving the faces into " + from;
  return "flux the faces absorb per their area (lm/m^2), of the light arriving from " + from;
}

std::string error_source(const run_record& r) {
  if (r.out.method == solver_method::forward)
    return std::to_string(r.out.photons.batches) + " independent photon batches";
  return std::to_string(r.out.passes_done) + " passes in independent replicates";
}

}  // namespace

const nlohmann::json& detector_spec_entry(const nlohmann::json& spec, const std::string& id) {
  static const nlohmann::json none;
  if (!spec.contains("detectors") || !spec["detectors"].is_array()) return none;
  for (const auto& e : spec["detectors"])
    if (e.is_object() && e.contains("id") && e["id"] == id) return e;
  return none;
}

void write_file_atomic(const std::string& path, const std::string& text) {
  // The temporary is created exclusively under an unpredictable name and never through a
  // link (O_EXCL | O_NOFOLLOW), so nothing planted in the folder is followed or overwritten;
  // rename() then replaces the name itself (a link there is replaced, not followed).
  const auto p = std::filesystem::path(path);
  const auto fail = [&](const std::string& tmp, int err) {
    if (!tmp.empty()) ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot write: " + std::strerror(err));
  };
  static std::atomic<uint64_t> counter{0};
  std::random_device rd;
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    char suffix[40];
    std::snprintf(suffix, sizeof suffix, ".tmp-%d-%08x%08x", int(::getpid()), unsigned(rd()),
                  unsigned(counter.fetch_add(1)));
    tmp = (p.parent_path() / ("." + p.filename().string() + suffix)).string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) fail("", errno);
  }
  if (fd < 0) fail("", EEXIST);
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      fail(tmp, err);
    }
    done += size_t(n);
  }
  if (::close(fd) != 0) fail(tmp, errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail(tmp, errno);
}

// A number for summary.json: a non-finite one is null with KEY_reason beside it saying why
// (nlohmann::json would write NaN and infinity as a bare null).
static void put_number(nlohmann::json& j, const std::string& key, double v, const char* reason) {
  if (std::isfinite(v)) {
    j[key] = v;
  } else {
    j[key] = nullptr;
    j[key + "_reason"] = reason;
  }
}

// An estimate as summary.json writes it: value, standard error (noise), estimated bias and
// the error bound, under the given names.
static void put_estimate(nlohmann::json& j, const std::string& value_key, const std::string& stem,
                  const std::string& unit, const estimate& e) {
  const char* spread = "undefined: fewer than 2 independent batches or replicates hold an estimate";
  put_number(j, value_key, e.value, "undefined: no batch or replicate holds an estimate");
  put_number(j, stem + "stderr" + unit, e.stderr_, spread);
  put_number(j, stem + "bias" + unit, e.bias, spread);
  put_number(j, stem + "error" + unit, e.error, spread);
}

// The scene's warnings plus what the results show: detectors left dark, photons stopped by
// the bounce cap (their light is neither delivered nor lost anywhere the designer can see),
// estimates whose error bound is mostly the estimated bias of density estimation.
static nlohmann::json run_warnings(const run_record& r, const run_report& rep) {
  nlohmann::json w = nlohmann::json::array();
  for (const std::string& s : r.warnings) w.push_back(s);
  const photon_ledger& L = r.out.photons.ledger;
  for (size_t i = 0; i < rep.detectors.size(); ++i) {
    const detector_stats& d = rep.detectors[i];
    if (d.flux_lm.value != 0.0 || !(L.emitted > 0 || r.method == "path")) continue;
    // Photons that hit it but were gathered by no kernel: not a dark detector.
    const uint64_t hits = i < r.out.photons.detectors.size() ? r.out.photons.detectors[i].total() : 0;
    if (hits > 0)
      w.push_back("detector '" + d.id + "': the kernel estimate is 0 although " + std::to_string(hits) +
                  " photons reached it (its histogram in summary.json counts them): the kernels "
                  "are too small to gather them; raise solver.initial_radius_mm or trace more photons");
    else
      w.push_back("detector '" + d.id + "' received no light" +
                  (L.emitted > 0 ? " from " + std::to_string(L.emitted) + " photons" : "") +
                  ": check its position and that its front side (normal, or a cylinder's "
                  "inside) faces the light");
  }
  if (L.emitted > 0 && double(L.terminated) > 0.001 * double(L.emitted)) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "%.2f%% of the photons reached the bounce cap (solver.max_bounces) and were "
                  "terminated: raise it if the guide needs more reflections",
                  100.0 * double(L.terminated) / double(L.emitted));
    w.push_back(b);
  }
  const auto bias_warning = [&](const std::string& what, const estimate& e, const char* unit) {
    if (!(std::abs(e.bias) > 0.5 * e.error) || !std::isfinite(e.error)) return;
    char b[400];
    std::snprintf(b, sizeof b,
                  "%s: the error bound (%.4g %s at %.0f%% confidence) is mostly the estimated bias "
                  "of density estimation (%+.4g %s): more passes shrink the kernels; method "
                  "'auto' or 'path' avoid it where eye paths find the light",
                  what.c_str(), e.error, unit, 100.0 * r.confidence, e.bias, unit);
    w.push_back(b);
  };
  for (const detector_stats& d : rep.detectors) bias_warning("detector '" + d.id + "' flux", d.flux_lm, "lm");
  for (const camera_stats& c : rep.cameras)
    bias_warning((c.meter ? "meter '" : "camera '") + c.id + "'" + (c.meter ? "" : " mean"), c.mean, "cd/m^2");
  return w;
}

run_report reduce_run(const run_record& r) {
  run_report rep;
  const trace_result& t = r.out.photons;
  const photon_ledger& L = t.ledger;
  const double w = t.photon_flux_lm;
  using nlohmann::json;
  const bool forward = r.out.method == solver_method::forward;  // analysis reduces the counts
  const double z = normal_quantile(0.5 + 0.5 * r.confidence);

  json absorbed_by_material = json::object();
  for (size_t m = 0; m < L.absorbed_surface.size(); ++m)
    if (L.absorbed_surface[m]) absorbed_by_material["surface:" + r.material_names[m]] = L.absorbed_surface[m] * w;
  for (size_t m = 0; m < L.absorbed_bulk.size(); ++m)
    if (L.absorbed_bulk[m]) absorbed_by_material["bulk:" + r.medium_names[m]] = L.absorbed_bulk[m] * w;
  if (L.absorbed_detector_back) absorbed_by_material["detector_back"] = L.absorbed_detector_back * w;
  // By place: absorbed at each object's role (and in its bulk), escaped after the last surface
  // met, returned through each entrance port; each with its binomial standard error.
  const ledger_places places = ledger_by_place(L, r.surface_names, r.medium_names, r.entrance_names);
  json absorbed_by = json::object(), absorbed_se = json::object(), escaped_by = json::object(),
       escaped_se = json::object(), returned_by = json::object(), returned_se = json::object();
  for (const ledger_place& p : places.entries) {
    json& v = p.channel == "absorbed" ? absorbed_by : p.channel == "escaped" ? escaped_by : returned_by;
    json& e = p.channel == "absorbed" ? absorbed_se : p.channel == "escaped" ? escaped_se : returned_se;
    v[p.where] = p.photons * w;
    e[p.where] = p.stderr_fraction * L.emitted * w;
  }

  json ledger = {
      {"emitted_lm", L.emitted * w},
      {"detected_lm", L.detected * w},
      {"absorbed_lm", L.absorbed() * w},
      {"escaped_lm", L.escaped * w},
      {"returned_lm", L.returned * w},
      {"terminated_lm", L.terminated * w},
      {"absorbed_by", absorbed_by},
      {"absorbed_by_stderr", absorbed_se},
      {"absorbed_by_material", absorbed_by_material},
      {"escaped_by", escaped_by},
      {"escaped_by_stderr", escaped_se},
      {"returned_by", returned_by},
      {"returned_by_stderr", returned_se},
      {"photons",
       {{"emitted", L.emitted},
        {"detected", L.detected},
        {"absorbed", L.absorbed()},
        {"escaped", L.escaped},
        {"returned", L.returned},
        {"terminated", L.terminated}}},
      {"closes", L.closes()},
      {"fractions", loss_breakdown_json(L, r.material_names, r.medium_names)},
  };

  const auto detector_json = [&](const detector_stats& s, const irradiance_detector& d) {
    json j;
    put_estimate(j, "flux_lm", "flux_", "_lm", s.flux_lm);
    put_estimate(j, "efficiency", "efficiency_", "", s.efficiency);
    const char* why = "undefined: a cell's illuminance is not finite";
    put_number(j, "mean_lux", s.mean_lux, why);
    put_number(j, "min_lux", s.min_lux, why);
    put_number(j, "max_lux", s.max_lux, why);
    j["cells"] = {d.nx, d.ny};
    j["size_mm"] = {d.width, d.height};
    j["absorbing"] = d.absorbing;
    if (d.shape == detector_shape::cylinder) {
      j["shape"] = "cylinder";
      j["radius_mm"] = d.radius;
    }
    if (d.receiver) {
      j["receiver"] = {{"on", d.face_names},
                       {"measure", receiver_measure_name(d)},
                       {"side", receiver_side_name(d)},
                       {"area_mm2", d.area_mm2()}};
    }
    return j;
  };
  // A uniformity metric's bias: the metric of the cells minus that of the bias-corrected
  // cells; its bound adds the noise at the run's confidence.
  const auto add_metric_errors = [&](uniformity_result& u, const std::vector<estimate>& cells,
                                     int nx) {
    std::vector<double> v, corrected;
    for (const estimate& e : cells) v.push_back(e.value), corrected.push_back(e.value - e.bias);
    const uniformity_values a = uniformity_metrics(v, nx, u.roi);
    const uniformity_values b = uniformity_metrics(corrected, nx, u.roi);
    for (int i = 0; i < uniformity_metric_count; ++i) {
      estimate& m = u.metrics[size_t(i)];
      m.bias = std::isfinite(a[size_t(i)]) && std::isfinite(b[size_t(i)]) ? a[size_t(i)] - b[size_t(i)] : 0.0;
      m.error = std::abs(m.bias) + z * m.stderr_;
    }
  };
  json detectors = json::object();
  for (size_t i = 0; i < r.detectors.size(); ++i) {
    const auto& d = r.detectors[i];
    const json& entry = detector_spec_entry(r.resolved_spec, d.id);
    cell_range roi = full_grid(d.nx, d.ny);
    if (entry.contains("uniformity_roi_mm")) roi = roi_cells(d, entry["uniformity_roi_mm"]);
    roi = receiver_roi(d, roi);
    const json targets = entry.contains("uniformity_targets") ? entry["uniformity_targets"] : json();
    const bool has_photons = t.ledger.emitted > 0;  // not for the path tracer
    detector_stats hist = has_photons ? reduce_detector(d, t.detectors[i], t, r.emitted_lm, r.confidence)
                                      : detector_stats{};
    if (!has_photons) {  // no photon traced (a run stopped before it started): cells undefined
      const double nan = std::numeric_limits<double>::quiet_NaN();
      hist.id = d.id;
      hist.cell_lux.assign(size_t(d.nx) * size_t(d.ny), estimate{nan, nan, nan, nan});
    }
    json hist_json = detector_json(hist, d);
    if (has_photons) hist_json["photons"] = t.detectors[i].total();
    if (!forward) {
      const detector_estimate& de = r.out.detectors[i];
      detector_stats s = detector_from_cells(d.id, de.cells.pixels, de.flux_lm, r.emitted_lm, &d);
      json j = detector_json(s, d);
      j["estimator"] = de.estimator;
      if (r.out.method == solver_method::automatic)
        put_number(j, "path_share", de.path_share, "undefined: no cell was estimated");
      // sppm: the same photons binned by cell, an independent check of the kernel estimate.
      if (has_photons && r.out.method == solver_method::sppm) j["histogram"] = hist_json;
      uniformity_result u = uniformity_from_cells(s.cell_lux, d.nx, roi, r.seed);
      add_metric_errors(u, s.cell_lux, d.nx);
      j["uniformity"] = uniformity_json(u, targets);
      if (d.shape == detector_shape::cylinder)
        j["axial_emission"] = to_json(axial_emission_from_cells(d, s.cell_lux));
      rep.uniformity.push_back(std::move(u));
      detectors[d.id] = j;
      rep.detectors.push_back(std::move(s));
    } else {
      hist_json["estimator"] = "histogram";
      std::vector<double> scale;  // a receiver's cells differ in area: illuminance, not counts
      if (d.receiver)
        for (int k = 0; k < d.cell_count(); ++k) scale.push_back(d.lux_per_lm(k));
      uniformity_result u = uniformity_from_batches(t.detectors[i], d.nx, t.batch_photons, roi, scale);
      for (estimate& m : u.metrics) m.error = z * m.stderr_;
      hist_json["uniformity"] = uniformity_json(u, targets);
      if (d.shape == detector_shape::cylinder)
        hist_json["axial_emission"] =
            to_json(axial_emission_from_counts(d, t.detectors[i], t, r.emitted_lm));
      rep.uniformity.push_back(std::move(u));
      detectors[d.id] = hist_json;
      rep.detectors.push_back(std::move(hist));
    }
    // Angular cells: the same photons by direction (every method that traces photons).
    if (d.angular() && has_photons && i < t.angular.size() && t.angular[i].cells == d.angular_cell_count()) {
      angular_stats a = reduce_angular(d, t.angular[i], t.batch_photons, r.emitted_lm, r.confidence);
      a.detector = i;
      detectors[d.id]["angular"] = angular_json(d, a);
      rep.angular.push_back(std::move(a));
    }
  }

  json cameras = json::object(), meters = json::object();
  for (size_t i = 0; !forward && i < r.cameras.size(); ++i) {
    const image_estimate& img = r.out.cameras[i];
    camera_stats c;
    c.id = r.cameras[i].id;
    c.meter = r.cameras[i].kind == camera_kind::meter;
    c.width = img.width;
    c.height = img.height;
    c.pixels = img.pixels;
    c.mean = img.mean;
    c.mean_cd_m2 = img.mean.value;
    c.min_cd_m2 = HUGE_VAL;
    c.max_cd_m2 = -HUGE_VAL;
    for (const estimate& e : img.pixels) {
      c.min_cd_m2 = std::min(c.min_cd_m2, e.value);
      c.max_cd_m2 = std::max(c.max_cd_m2, e.value);
    }
    if (c.meter) {
      json m;
      put_estimate(m, "luminance_cd_m2", "", "_cd_m2", c.mean);
      m["half_angle_deg"] = r.cameras[i].half_angle_deg;
      m["aperture_radius_mm"] = r.cameras[i].aperture_radius_mm;
      meters[c.id] = m;
    } else {
      json j;
      put_estimate(j, "mean_cd_m2", "mean_", "_cd_m2", c.mean);
      put_number(j, "min_cd_m2", c.min_cd_m2, "undefined: no pixel holds a finite luminance");
      put_number(j, "max_cd_m2", c.max_cd_m2, "undefined: no pixel holds a finite luminance");
      j["pixels"] = {c.width, c.height};
      cameras[c.id] = j;
    }
    rep.cameras.push_back(std::move(c));
  }

  // Far fields: the escaped photons by direction (forward, sppm and auto all trace photons).
  json far_fields = json::object();
  for (size_t i = 0; i < r.far_fields.size() && i < t.far_fields.size(); ++i) {
    far_field_stats f = reduce_far_field(r.far_fields[i], t.far_fields[i], t.batch_photons,
                                         r.emitted_lm, r.confidence);
    far_fields[f.id] = far_field_json(r.far_fields[i], f);
    rep.far_fields.push_back(std::move(f));
  }

  rep.summary = {
      {"name", r.spec_name},
      {"spec", r.spec_file},
      {"complete", t.complete},
      {"method", r.method},
      {"photons", L.emitted},
      {"photons_requested", t.photons_requested},
      {"seed", r.seed},
      {"batches", t.batches},
      {"confidence", r.confidence},
      {"ledger", L.emitted > 0 ? ledger : json(nullptr)},
      {"detectors", detectors},
      {"cameras", cameras},
      {"resolved_spec", r.resolved_spec},
  };
  if (L.emitted == 0)
    rep.summary["ledger_reason"] = "undefined: the run traced no photons (method path traces eye paths only)";
  if (!meters.empty()) rep.summary["meters"] = meters;
  if (!far_fields.empty()) rep.summary["far_fields"] = far_fields;
  rep.summary["warnings"] = run_warnings(r, rep);
  json solver = {{"passes_done", r.out.passes_done}, {"stopped_by", r.out.stopped_by}};
  if (r.out.method == solver_method::sppm || r.out.method == solver_method::automatic) {
    json k = json::object();
    const char* none = "undefined: no pass merged photons at an eye point";
    put_number(k, "initial_radius_mm", r.out.initial_radius_mm, none);
    put_number(k, "initial_cone_deg", r.out.initial_cone_deg, none);
    put_number(k, "final_radius_mm", r.out.final_radius_mm, none);
    put_number(k, "final_cone_deg", r.out.final_cone_deg, none);
    solver["kernels"] = k;
    if (r.out.method == solver_method::automatic)
      put_number(solver, "camera_path_share", r.out.path_share, "undefined: no camera pixel was estimated");
  }
  rep.summary["solver"] = solver;
  return rep;
}

namespace {

// A column of a CSV sidecar: its header name, unit (null for a label or an index without one)
// and what its values mean.
nlohmann::json column(const std::string& name, const nlohmann::json& unit, const std::string& meaning) {
  return {{"name", name}, {"unit", unit}, {"meaning", meaning}};
}

// What every sidecar of a run's CSVs says about the run: what the `#` lines once carried.
nlohmann::json run_facts(const run_record& r) {
  return {{"spec_name", r.spec_name},
          {"spec_file", r.spec_file},
          {"method", r.method},
          {"photons", r.out.photons.ledger.emitted},
          {"passes", r.out.passes_done},
          {"batches", r.out.photons.batches},
          {"seed", r.seed},
          {"complete", r.out.complete},
          {"confidence", r.confidence},
          {"errors_from", error_source(r)}};
}

// Writes FILE.csv and its sidecar FILE.csv.json. The CSV starts with its header row so that
// spreadsheets and data-frame readers take it without options; everything else about it
// (units, meaning, the run) is in the sidecar.
void write_csv_with_sidecar(const std::filesystem::path& csv_path, const std::string& csv,
                            const std::string& title, nlohmann::json columns, const run_record& r,
                            nlohmann::json extra = nlohmann::json::object()) {
  nlohmann::json side = {{"file", csv_path.filename().string()},
                         {"title", title},
                         {"header_row", 1},
                         {"undefined", "written as 'undefined' where a value is not defined (e.g. an "
                                       "error from fewer than 2 batches or replicates)"},
                         {"columns", std::move(columns)},
                         {"run", run_facts(r)}};
  side.update(extra);
  write_file_atomic(csv_path.string(), csv);
  write_file_atomic(csv_path.string() + ".json", side.dump(2) + "\n");
}

}  // namespace

void write_results(const std::string& dir, const run_record& r, const run_report& rep,
                   const write_options& opt) {
  std::filesystem::create_directories(dir);
  const std::string confidence = std::to_string(int(std::lround(100.0 * r.confidence))) + "%";
  for (size_t i = 0; i < r.detectors.size(); ++i) {
    const irradiance_detector& d = r.detectors[i];
    detector_stats s = rep.detectors[i];
    // A run stopped before any light was traced has no cells: every cell is undefined.
    if (s.cell_lux.size() != size_t(d.nx) * size_t(d.ny)) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      s.cell_lux.assign(size_t(d.nx) * size_t(d.ny), estimate{nan, nan, nan, nan});
    }
    const bool cylinder = d.shape == detector_shape::cylinder;
    const std::string x_meaning =
        cylinder ? "cell centre along the cylinder axis, from its middle"
                 : "cell centre along the detector frame's x (up x normal), from its centre";
    const std::string y_meaning =
        cylinder ? "cell centre's arc length on the unrolled cylinder from azimuth 0 (up) towards axis x up"
                 : "cell centre along the detector frame's y (up), from its centre";
    const std::string title = "lightguide irradiance detector '" + d.id + "' of spec '" + r.spec_name + "'";
    const nlohmann::json detector_facts = {{"detector", d.id},
                                           {"shape", cylinder ? "cylinder" : "plane"},
                                           {"cells", {d.nx, d.ny}},
                                           {"estimator", estimator_text(r, i)}};
    std::ostringstream csv;
    csv.precision(8);
    csv << "x_mm,y_mm,illuminance_lux,stderr_lux,bias_lux,error_lux\n";
    for (int iy = 0; iy < d.ny; ++iy)
      for (int ix = 0; ix < d.nx; ++ix) {
        const estimate& e = s.cell_lux[size_t(iy) * d.nx + ix];
        csv << d.cell_x(ix) << ',' << d.cell_y(iy) << ',' << csv_number(e.value) << ','
            << csv_number(e.stderr_) << ',' << csv_number(e.bias) << ',' << csv_number(e.error) << '\n';
      }
    const nlohmann::json cell_columns = {
        column("x_mm", "mm", x_meaning),
        column("y_mm", "mm", y_meaning),
        column("illuminance_lux", "lx", illuminance_meaning(d) + " (" + estimator_text(r, i) + ")" +
                                            (d.receiver ? "; 'undefined' where the cell holds no face" : "")),
        column("stderr_lux", "lx", "standard error of the illuminance's noise, from " + error_source(r)),
        column("bias_lux", "lx", "estimated bias (density estimation only; 0 otherwise)"),
        column("error_lux", "lx", "bound on the absolute error at " + confidence + " confidence")};
    const auto base = std::filesystem::path(dir);
    write_csv_with_sidecar(base / (d.id + ".csv"), csv.str(), title + ": a row per cell, x varying fastest",
                           cell_columns, r, detector_facts);

    const auto profiles = grid_profiles(detector_map(d, s.cell_lux));
    write_csv_with_sidecar(base / (d.id + "_profile.csv"), profile_csv(profiles),
                           "lightguide illuminance profiles of detector '" + d.id + "' of spec '" +
                               r.spec_name + "'",
                           profile_csv_columns(), r, detector_facts);

    const nlohmann::json entry =
        rep.summary.contains("detectors") ? rep.summary["detectors"].value(d.id, nlohmann::json::object())
                                          : nlohmann::json::object();
    if (cylinder && entry.contains("axial_emission")) {
      // The emission along the guide, as in summary.json's axial_emission.
      const nlohmann::json& a = entry.at("axial_emission");
      const auto value = [](const nlohmann::json& v) {
        return v.is_number() ? csv_number(v.get<double>()) : csv_number(NAN);
      };
      std::ostringstream ax;
      ax.precision(8);
      ax << "x_mm,lm_per_m,stderr_lm_per_m\n";
      for (size_t k = 0; k < a["x_mm"].size(); ++k)
        ax << value(a["x_mm"][k]) << ',' << value(a["lm_per_m"][k]) << ','
           << value(a["stderr_lm_per_m"][k]) << '\n';
      write_csv_with_sidecar(
          base / (d.id + "_axial.csv"), ax.str(),
          "lightguide axial emission of cylinder detector '" + d.id + "' of spec '" + r.spec_name + "'",
          {column("x_mm", "mm", "centre of the axial band (a column of cells), along the axis from its middle"),
           column("lm_per_m", "lm/m", "flux leaving the cylinder's inside per unit length, summed around the circumference"),
           column("stderr_lm_per_m", "lm/m",
                  r.out.method == solver_method::forward
                      ? "standard error, from the band's counts in " + error_source(r)
                      : "standard error, the cells' errors added in quadrature (cells taken as independent)")},
          r, detector_facts);
    }

    if (opt.csv_grid) {
      // Matrix form for spreadsheets: rows from the +y edge down, as the map is viewed.
      std::ostringstream g;
      g.precision(8);
      g << "y_mm\\x_mm";
      for (int ix = 0; ix < d.nx; ++ix) g << ',' << d.cell_x(ix);
      g << '\n';
      for (int iy = d.ny - 1; iy >= 0; --iy) {
        g << d.cell_y(iy);
        for (int ix = 0; ix < d.nx; ++ix) g << ',' << csv_number(s.cell_lux[size_t(iy) * d.nx + ix].value);
        g << '\n';
      }
      nlohmann::json grid_facts = detector_facts;
      grid_facts["layout"] =
          "matrix: the header row holds the cells' x_mm (after the corner cell), the first column "
          "their y_mm, the top data row is the +y edge; cells hold illuminance_lux, whose errors "
          "are in " + d.id + ".csv";
      write_csv_with_sidecar(
          base / (d.id + "_grid.csv"), g.str(), title + ": illuminance as a matrix",
          {column("y_mm\\x_mm", "mm", "corner cell; below it, the rows' cell centre y (" + y_meaning + ")"),
           column("x_mm", "mm", "the header row's numbers: the columns' cell centre x (" + x_meaning + ")"),
           column("illuminance_lux", "lx", "the matrix cells: " + illuminance_meaning(d) + " (" +
                                               estimator_text(r, i) + ")")},
          r, grid_facts);
    }

    // EXR rows run top to bottom: the top row is the detector's +y edge.
    std::vector<float> img(size_t(d.nx) * d.ny);
    for (int iy = 0; iy < d.ny; ++iy)
      for (int ix = 0; ix < d.nx; ++ix)
        img[size_t(d.ny - 1 - iy) * d.nx + ix] = float(s.cell_lux[size_t(iy) * d.nx + ix].value);
    write_exr_luminance((std::filesystem::path(dir) / (d.id + ".exr")).string(), d.nx, d.ny, img);
    write_detector_png((std::filesystem::path(dir) / (d.id + ".png")).string(), d, s.cell_lux);
  }
  for (const angular_stats& a : rep.angular) {
    const irradiance_detector& d = r.detectors[a.detector];
    const std::string frame = d.shape == detector_shape::cylinder
                                  ? "phi from the cylinder's axis (local x) towards increasing azimuth (local y), "
                                    "around the inward normal at the hit"
                                  : "phi from the detector's x (up x normal) towards its y (up)";
    write_csv_with_sidecar(
        std::filesystem::path(dir) / (d.id + "_angular.csv"), angular_csv(d, a),
        "lightguide angular cells of detector '" + d.id + "' of spec '" + r.spec_name +
            "': the photons it counts by the direction they arrive from, a row per bin, phi varying fastest",
        {column("theta_deg", "deg", "bin centre's angle from the front normal; equal-angle bins over [0, 90]"),
         column("phi_deg", "deg", "bin centre's azimuth: " + frame + "; bins [j dphi, (j + 1) dphi)"),
         column("intensity_cd", "cd", "luminous intensity: flux of the bin's photons over its solid angle (lm/sr)"),
         column("stderr_cd", "cd", "standard error of the intensity, from " + error_source(r)),
         column("luminance_cd_m2", "cd/m^2", "mean luminance over the detector and the bin: flux over (detector area "
                                             "x the bin's projected solid angle)"),
         column("stderr_cd_m2", "cd/m^2", "standard error of the luminance, from " + error_source(r))},
        r,
        {{"detector", d.id},
         {"angular_cells", {d.n_theta, d.n_phi}},
         {"direction", "the direction the light arrives from, i.e. against its travel"},
         {"area_mm2", d.area_mm2()}});
  }
  for (size_t i = 0; i < rep.far_fields.size(); ++i) {
    const far_field_detector& f = r.far_fields[i];
    const far_field_stats& s = rep.far_fields[i];
    const auto base = std::filesystem::path(dir) / f.id;
    write_csv_with_sidecar(
        base.string() + ".csv", far_field_csv(f, s),
        "lightguide far field '" + f.id + "' of spec '" + r.spec_name +
            "': a row per bin (type C photometry), gamma varying fastest",
        {column("c_deg", "deg", "bin centre's C angle: around the axis from up (C = 0) towards up x axis; "
                                "bin i covers C = i dC -+ dC/2"),
         column("gamma_deg", "deg", "bin centre's gamma angle from the axis (gamma = 0)"),
         column("intensity_cd", "cd", "luminous intensity: flux of the photons escaping the scene in the bin's "
                                      "directions over its solid angle (lm/sr)"),
         column("stderr_cd", "cd", "standard error of the intensity, from " + error_source(r))},
        r,
        {{"far_field", f.id},
         {"cells", {f.n_c, f.n_gamma}},
         {"axis", {f.axis.x(), f.axis.y(), f.axis.z()}},
         {"up", {f.up.x(), f.up.y(), f.up.z()}},
         {"center_mm", {f.center.x(), f.center.y(), f.center.z()}},
         {"position", "ignored: a far field bins directions only; center is the photometric centre "
                      "the IES and LDT files imply"},
         {"counts", "photons that escape the scene; those returned through an entrance port do not reach the far field"}});
    const photometric_table table = far_field_table(f, s, r.emitted_lm, r.spec_name);
    write_file_atomic(base.string() + ".ies", write_ies(table));
    if (r.emitted_lm > 0.0) write_file_atomic(base.string() + ".ldt", write_ldt(table));
  }
  for (const camera_stats& c : rep.cameras) {
    if (c.meter) continue;  // one reading, in summary.json
    std::ostringstream csv;
    csv.precision(8);
    csv << "px,py,luminance_cd_m2,stderr_cd_m2,bias_cd_m2,error_cd_m2\n";
    std::vector<float> img(c.pixels.size());
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) {
        const estimate& e = c.pixels[size_t(y) * c.width + x];
        csv << x << ',' << y << ',' << csv_number(e.value) << ',' << csv_number(e.stderr_) << ','
            << csv_number(e.bias) << ',' << csv_number(e.error) << '\n';
        img[size_t(y) * c.width + x] = float(e.value);
      }
    const auto base = std::filesystem::path(dir) / c.id;
    write_csv_with_sidecar(
        base.string() + ".csv", csv.str(),
        "lightguide luminance camera '" + c.id + "' of spec '" + r.spec_name + "': a row per pixel, px varying fastest",
        {column("px", "pixel", "pixel column, 0 at the left"),
         column("py", "pixel", "pixel row, 0 at the top"),
         column("luminance_cd_m2", "cd/m^2", "luminance seen by the pixel (" + r.method + ")"),
         column("stderr_cd_m2", "cd/m^2", "standard error of the luminance's noise, from " + error_source(r)),
         column("bias_cd_m2", "cd/m^2", "estimated bias (density estimation only; 0 otherwise)"),
         column("error_cd_m2", "cd/m^2", "bound on the absolute error at " + confidence + " confidence")},
        r, {{"camera", c.id}, {"pixels", {c.width, c.height}}});
    write_exr_luminance(base.string() + ".exr", c.width, c.height, img);
    write_camera_png(base.string() + ".png", c);
  }
  write_file_atomic((std::filesystem::path(dir) / "summary.json").string(),
                    rep.summary.dump(2) + "\n");
  write_file_atomic((std::filesystem::path(dir) / "report.html").string(), report_html(r, rep));
  // Timings vary run to run: kept apart so summary.json is byte-identical for a spec and seed.
  const uint64_t segments = r.out.photons.segments + r.out.eye_segments;
  const nlohmann::json timing = {
      {"seconds", r.out.seconds},
      {"threads", r.threads},
      {"ray_segments", segments},
      {"photon_segments", r.out.photons.segments},
      {"eye_segments", r.out.eye_segments},
      {"segments_per_second", r.out.seconds > 0 ? double(segments) / r.out.seconds : 0.0}};
  write_file_atomic((std::filesystem::path(dir) / "timing.json").string(), timing.dump(2) + "\n");
}

}  // namespace lg
