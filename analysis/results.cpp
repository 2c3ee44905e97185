#include "analysis/results.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "analysis/axial_emission.h"
#include "analysis/profile.h"
#include "analysis/report_html.h"
#include "core/exr_image.h"
#include "core/png_image.h"

namespace lg {
namespace {

nlohmann::json estimate_json(const estimate& e) { return {{"value", e.value}, {"stderr", e.stderr_}}; }

std::string temp_name(const std::string& path) {
  const auto p = std::filesystem::path(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid())))
      .string();
}

void commit_temp(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot write: " + ec.message());
  }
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
  const std::string tmp = temp_name(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(path + ": cannot write");
    }
  }
  commit_temp(tmp, path);
}

// The scene's warnings plus what the results show: detectors left dark, photons stopped by
// the bounce cap (their light is neither delivered nor lost anywhere the designer can see).
static nlohmann::json run_warnings(const run_record& r, const run_report& rep) {
  nlohmann::json w = nlohmann::json::array();
  for (const std::string& s : r.warnings) w.push_back(s);
  const photon_ledger& L = r.result.ledger;
  for (const detector_stats& d : rep.detectors)
    if (d.flux_lm.value == 0.0 && (L.emitted > 0 || r.method == "path"))
      w.push_back("detector '" + d.id + "' received no light" +
                  (L.emitted > 0 ? " from " + std::to_string(L.emitted) + " photons" : "") +
                  ": check its position and that its front side (normal, or a cylinder's "
                  "inside) faces the light");
  if (L.emitted > 0 && double(L.terminated) > 0.001 * double(L.emitted)) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "%.2f%% of the photons reached the bounce cap (solver.max_bounces) and were "
                  "terminated: raise it if the guide needs more reflections",
                  100.0 * double(L.terminated) / double(L.emitted));
    w.push_back(b);
  }
  return w;
}

run_report reduce_run(const run_record& r) {
  run_report rep;
  const trace_result& t = r.result;
  const photon_ledger& L = t.ledger;
  const double w = t.photon_flux_lm;
  using nlohmann::json;

  json absorbed_by = json::object();
  for (size_t m = 0; m < L.absorbed_surface.size(); ++m)
    if (L.absorbed_surface[m]) absorbed_by["surface:" + r.material_names[m]] = L.absorbed_surface[m] * w;
  for (size_t m = 0; m < L.absorbed_bulk.size(); ++m)
    if (L.absorbed_bulk[m]) absorbed_by["bulk:" + r.medium_names[m]] = L.absorbed_bulk[m] * w;
  if (L.absorbed_detector_back) absorbed_by["detector_back"] = L.absorbed_detector_back * w;

  json ledger = {
      {"emitted_lm", L.emitted * w},
      {"detected_lm", L.detected * w},
      {"absorbed_lm", L.absorbed() * w},
      {"escaped_lm", L.escaped * w},
      {"returned_lm", L.returned * w},
      {"terminated_lm", L.terminated * w},
      {"absorbed_by", absorbed_by},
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
    json j{{"flux_lm", s.flux_lm.value},
                {"flux_stderr_lm", s.flux_lm.stderr_},
                {"efficiency", s.efficiency.value},
                {"efficiency_stderr", s.efficiency.stderr_},
                {"mean_lux", s.mean_lux},
                {"min_lux", s.min_lux},
                {"max_lux", s.max_lux},
                {"cells", {d.nx, d.ny}},
                {"size_mm", {d.width, d.height}},
                {"absorbing", d.absorbing}};
    if (d.shape == detector_shape::cylinder) {
      j["shape"] = "cylinder";
      j["radius_mm"] = d.radius;
    }
    return j;
  };
  json detectors = json::object();
  for (size_t i = 0; i < r.detectors.size(); ++i) {
    const auto& d = r.detectors[i];
    const json& entry = detector_spec_entry(r.resolved_spec, d.id);
    cell_range roi = full_grid(d.nx, d.ny);
    if (entry.contains("uniformity_roi_mm")) {
      const auto& b = entry["uniformity_roi_mm"];
      roi = roi_cells(d, b[0].get<double>(), b[1].get<double>(), b[2].get<double>(), b[3].get<double>());
    }
    const json targets = entry.contains("uniformity_targets") ? entry["uniformity_targets"] : json();
    const bool has_photons = t.ledger.emitted > 0;  // not for the path tracer
    detector_stats hist =
        has_photons ? reduce_detector(d, t.detectors[i], t, r.emitted_lm) : detector_stats{};
    json hist_json = detector_json(hist, d);
    if (has_photons) hist_json["photons"] = t.detectors[i].total();
    if (r.sppm) {
      const sppm_image& img = r.sppm->detectors[i];
      std::vector<estimate> cells(img.value.size());
      for (size_t k = 0; k < cells.size(); ++k) cells[k] = {img.value[k], img.stderr_[k]};
      detector_stats s = detector_from_cells(
          d.id, std::move(cells),
          {r.sppm->detector_flux_lm[i], r.sppm->detector_flux_stderr_lm[i]}, r.emitted_lm);
      json j = detector_json(s, d);
      j["estimator"] = r.method;
      // The same photons binned by cell: an independent check of the SPPM estimate.
      if (has_photons) j["histogram"] = hist_json;
      uniformity_result u = uniformity_from_cells(s.cell_lux, d.nx, roi, r.seed);
      j["uniformity"] = uniformity_json(u, targets);
      if (d.shape == detector_shape::cylinder)
        j["axial_emission"] = to_json(axial_emission_from_cells(d, s.cell_lux));
      rep.uniformity.push_back(std::move(u));
      detectors[d.id] = j;
      rep.detectors.push_back(std::move(s));
    } else {
      hist_json["estimator"] = "histogram";
      uniformity_result u = uniformity_from_batches(t.detectors[i], d.nx, t.batch_photons, roi);
      hist_json["uniformity"] = uniformity_json(u, targets);
      if (d.shape == detector_shape::cylinder)
        hist_json["axial_emission"] =
            to_json(axial_emission_from_counts(d, t.detectors[i], t, r.emitted_lm));
      rep.uniformity.push_back(std::move(u));
      detectors[d.id] = hist_json;
      rep.detectors.push_back(std::move(hist));
    }
  }

  json cameras = json::object();
  for (size_t i = 0; r.sppm && i < r.cameras.size(); ++i) {
    const sppm_image& img = r.sppm->cameras[i];
    camera_stats c;
    c.id = r.cameras[i].id;
    c.width = img.width;
    c.height = img.height;
    c.min_cd_m2 = HUGE_VAL;
    c.max_cd_m2 = -HUGE_VAL;
    double sum = 0.0, var = 0.0;
    for (size_t k = 0; k < img.value.size(); ++k) {
      c.pixels.push_back({img.value[k], img.stderr_[k]});
      sum += img.value[k];
      var += img.stderr_[k] * img.stderr_[k];
      c.min_cd_m2 = std::min(c.min_cd_m2, img.value[k]);
      c.max_cd_m2 = std::max(c.max_cd_m2, img.value[k]);
    }
    const double n = double(img.value.size());
    c.mean_cd_m2 = sum / n;
    cameras[c.id] = {{"mean_cd_m2", c.mean_cd_m2},
                     {"mean_stderr_cd_m2", std::sqrt(var) / n},
                     {"min_cd_m2", c.min_cd_m2},
                     {"max_cd_m2", c.max_cd_m2},
                     {"pixels", {c.width, c.height}}};
    rep.cameras.push_back(std::move(c));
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
      {"ledger", L.emitted > 0 ? ledger : json(nullptr)},
      {"detectors", detectors},
      {"cameras", cameras},
      {"resolved_spec", r.resolved_spec},
  };
  rep.summary["warnings"] = run_warnings(r, rep);
  if (r.sppm && r.method == "path") {
    rep.summary["path"] = {{"passes_done", r.sppm->passes_done}};
  } else if (r.sppm) {
    rep.summary["sppm"] = {{"passes_done", r.sppm->passes_done},
                           {"initial_radius_mm", r.sppm->initial_radius_mm},
                           {"initial_cone_deg", r.sppm->initial_cone_deg}};
  }
  return rep;
}

void write_results(const std::string& dir, const run_record& r, const run_report& rep,
                   const write_options& opt) {
  std::filesystem::create_directories(dir);
  for (size_t i = 0; i < r.detectors.size(); ++i) {
    const irradiance_detector& d = r.detectors[i];
    const detector_stats& s = rep.detectors[i];
    std::ostringstream csv;
    csv.precision(8);
    csv << "# lightguide irradiance detector '" << d.id << "' of spec '" << r.spec_name << "' ("
        << r.spec_file << ")\n"
        << (d.shape == detector_shape::cylinder
                ? "# x_mm, y_mm: cell centre on the unrolled cylinder: x along the axis from its "
                  "middle, y = arc length from azimuth 0 (up) towards axis x up, mm\n"
                : "# x_mm, y_mm: cell centre in the detector frame (x = up x normal, y = up), mm\n")
        << "# illuminance_lux: lm/m^2 on the front side ("
        << (r.sppm ? "SPPM estimate" : "photon histogram") << "); stderr_lux: standard error from "
        << (r.sppm ? std::to_string(r.sppm->passes_done) + " independent passes"
                   : std::to_string(r.result.batches) + " independent batches")
        << "\n"
        << "# photons " << r.result.ledger.emitted << ", seed " << r.seed
        << (r.result.complete ? "" : ", INCOMPLETE run") << "\n"
        << "x_mm,y_mm,illuminance_lux,stderr_lux\n";
    for (int iy = 0; iy < d.ny; ++iy)
      for (int ix = 0; ix < d.nx; ++ix) {
        const estimate& e = s.cell_lux[size_t(iy) * d.nx + ix];
        csv << d.cell_x(ix) << ',' << d.cell_y(iy) << ',' << e.value << ',' << e.stderr_ << '\n';
      }
    write_file_atomic((std::filesystem::path(dir) / (d.id + ".csv")).string(), csv.str());
    const auto profiles = grid_profiles(detector_map(d, s.cell_lux));
    write_file_atomic(
        (std::filesystem::path(dir) / (d.id + "_profile.csv")).string(),
        profile_csv(profiles, {"lightguide illuminance profiles of detector '" + d.id + "' of spec '" +
                                   r.spec_name + "' (" + r.spec_file + ")",
                               "photons " + std::to_string(r.result.ledger.emitted) + ", seed " +
                                   std::to_string(r.seed) + (r.result.complete ? "" : ", INCOMPLETE run")}));
    if (opt.csv_grid) {
      // Matrix form for spreadsheets: rows from the +y edge down, as the map is viewed.
      std::ostringstream g;
      g.precision(8);
      g << "# lightguide irradiance detector '" << d.id << "' of spec '" << r.spec_name << "' ("
        << r.spec_file << ")\n"
        << "# illuminance in lux (lm/m^2); first row: cell centre x_mm, first column: cell "
           "centre y_mm (detector frame), top row = +y edge\n"
        << "# standard errors are in " << d.id << ".csv\n"
        << "y_mm\\x_mm";
      for (int ix = 0; ix < d.nx; ++ix) g << ',' << d.cell_x(ix);
      g << '\n';
      for (int iy = d.ny - 1; iy >= 0; --iy) {
        g << d.cell_y(iy);
        for (int ix = 0; ix < d.nx; ++ix) g << ',' << s.cell_lux[size_t(iy) * d.nx + ix].value;
        g << '\n';
      }
      write_file_atomic((std::filesystem::path(dir) / (d.id + "_grid.csv")).string(), g.str());
    }

    // EXR rows run top to bottom: the top row is the detector's +y edge.
    std::vector<float> img(size_t(d.nx) * d.ny);
    for (int iy = 0; iy < d.ny; ++iy)
      for (int ix = 0; ix < d.nx; ++ix)
        img[size_t(d.ny - 1 - iy) * d.nx + ix] = float(s.cell_lux[size_t(iy) * d.nx + ix].value);
    const std::string exr = (std::filesystem::path(dir) / (d.id + ".exr")).string();
    const std::string tmp = exr + ".partial.exr";
    write_exr_luminance(tmp, d.nx, d.ny, img);
    std::filesystem::rename(tmp, exr);
  }
  for (const camera_stats& c : rep.cameras) {
    std::ostringstream csv;
    csv.precision(8);
    csv << "# lightguide luminance camera '" << c.id << "' of spec '" << r.spec_name << "' ("
        << r.spec_file << ")\n"
        << "# px, py: pixel column and row (row 0 at the top); luminance_cd_m2: cd/m^2;\n"
        << "# stderr_cd_m2: standard error from the spread of the per-pass estimates\n"
        << "px,py,luminance_cd_m2,stderr_cd_m2\n";
    std::vector<float> img(c.pixels.size());
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) {
        const estimate& e = c.pixels[size_t(y) * c.width + x];
        csv << x << ',' << y << ',' << e.value << ',' << e.stderr_ << '\n';
        img[size_t(y) * c.width + x] = float(e.value);
      }
    const auto base = std::filesystem::path(dir) / c.id;
    write_file_atomic(base.string() + ".csv", csv.str());
    write_exr_luminance(base.string() + ".partial.exr", c.width, c.height, img);
    std::filesystem::rename(base.string() + ".partial.exr", base.string() + ".exr");
    write_png_grey(base.string() + ".partial.png", c.width, c.height, tone_map(img));
    std::filesystem::rename(base.string() + ".partial.png", base.string() + ".png");
  }
  write_file_atomic((std::filesystem::path(dir) / "summary.json").string(),
                    rep.summary.dump(2) + "\n");
  write_file_atomic((std::filesystem::path(dir) / "report.html").string(), report_html(r, rep));
  // Timings vary run to run: kept apart so summary.json is byte-identical for a spec and seed.
  const nlohmann::json timing = {
      {"seconds", r.result.seconds},
      {"threads", r.threads},
      {"ray_segments", r.result.segments},
      {"segments_per_second", r.result.seconds > 0 ? double(r.result.segments) / r.result.seconds : 0.0}};
  write_file_atomic((std::filesystem::path(dir) / "timing.json").string(), timing.dump(2) + "\n");
}

}  // namespace lg
