#include "analysis/report_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/angular_report.h"
#include "analysis/detector_png.h"
#include "analysis/far_field_report.h"
#include "analysis/html_text.h"
#include "analysis/axial_chart.h"
#include "analysis/profile.h"
#include "analysis/svg_chart.h"

namespace lg {
namespace {

std::string vector_text(const vec3& v) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.3g, %.3g, %.3g)", std::abs(v.x()) < 1e-12 ? 0.0 : v.x(),
                std::abs(v.y()) < 1e-12 ? 0.0 : v.y(), std::abs(v.z()) < 1e-12 ? 0.0 : v.z());
  return b;
}

std::string orientation_note(const irradiance_detector& d) {
  if (d.shape == detector_shape::cylinder)
    return "Unrolled cylinder seen from inside: x runs along the axis " + vector_text(d.normal.normalized()) +
           " from its middle; y is the arc length from azimuth 0 (towards " + vector_text(d.up_axis()) +
           ") turning towards " + vector_text(d.side_axis()) + "; top = +y.";
  return "Seen from the front (the side the normal " + vector_text(d.normal.normalized()) +
         " points to): x runs right along " + vector_text(d.right_axis()) + " (up \u00d7 normal), y up along " +
         vector_text(d.up_axis()) + " (model coordinates); top = +y edge.";
}

// Fixed decimals that show the largest value to 5 significant digits (at least one decimal) (one format per column).
std::string fixed_format(double largest) {
  const int d = largest > 0 ? std::clamp(4 - int(std::floor(std::log10(largest))), 1, 9) : 3;
  return "%." + std::to_string(d) + "f";
}

void not_applicable(std::ostream& h, const std::string& why) {
  h << "<p class=\"na\">Not applicable: " << html_escape(why) << "</p>\n";
}

// A 1 x N or N x 1 detector: its one non-trivial profile.
void strip_profile(std::ostream& h, const irradiance_detector& d, const grid_map& m) {
  const auto p = grid_profiles(m);
  const axis_profile& a = d.nx == 1 ? p[1] : p[0];
  svg_line_chart(h, d.id + " (illuminance along " + a.axis + ", lux; " + std::to_string(d.nx) + " x " +
                        std::to_string(d.ny) + " cells, so drawn as a profile; band \u00b11 stderr)",
                 a.axis + " (mm)", "illuminance (lux)", {profile_series("cells", a.position, a.mean)});
}

}  // namespace

std::vector<heatmap_outline> roi_outlines(const nlohmann::json& entry) {
  if (!entry.is_object() || !entry.contains("uniformity_roi_mm")) return {};
  const nlohmann::json& r = entry["uniformity_roi_mm"];
  const auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
  if (r.is_array() && r.size() == 4 && r[0].is_number())
    return {rectangle_outline("ROI", num(r[0]), num(r[1]), num(r[2]), num(r[3]))};
  if (r.is_object() && r.contains("circle")) {
    const auto& c = r["circle"];
    if (c.contains("center") && c["center"].is_array() && c["center"].size() == 2 && c.contains("radius"))
      return {circle_outline("ROI", num(c["center"][0]), num(c["center"][1]), num(c["radius"]))};
  }
  if (r.is_object() && r.contains("polygon") && r["polygon"].is_array()) {
    heatmap_outline o{"ROI", {}};
    for (const auto& p : r["polygon"])
      if (p.is_array() && p.size() == 2) o.points.push_back({num(p[0]), num(p[1])});
    if (o.points.size() >= 3) return {o};
  }
  return {};
}

heatmap_input detector_heatmap(const grid_map& m, double width_mm, double height_mm,
                               const std::string& title, const std::string& orientation) {
  heatmap_input in;
  in.title = title;
  in.unit = "lux";
  in.values = m.top_down_values();
  in.nx = m.nx;
  in.ny = m.ny;
  in.x_min = -0.5 * width_mm;
  in.x_max = 0.5 * width_mm;
  in.y_min = -0.5 * height_mm;
  in.y_max = 0.5 * height_mm;
  in.x_name = m.x_name;
  in.y_name = m.y_name;
  in.orientation = orientation;
  return in;
}

std::string report_html(const run_record& r, const run_report& rep) {
  std::ostringstream h;
  const auto& S = rep.summary;
  // The maps' linear/log switch is CSS only; its rules join the shared style sheet.
  std::string head = html_page_head(r.spec_name + " \u2013 lightguide");
  head.insert(head.rfind("</style>"), heatmap_scale_css);
  h << head;
  std::string toggle_section;  // where the switch went: before the first row of maps
  const auto toggle_before_maps = [&](const std::string& section) {
    if (!toggle_section.empty())
      h << "<p class=\"scale-toggle\">These maps follow the log colour scale switch under " << toggle_section << ".</p>\n";
    else
      heatmap_scale_toggle(h);
    if (toggle_section.empty()) toggle_section = section;
  };
  h << "<h1>" << html_escape(r.spec_name) << "</h1>\n<p>" << html_escape(r.spec_file) << " &middot; method "
    << html_escape(r.method) << " &middot; " << r.out.photons.ledger.emitted << " photons &middot; "
    << r.out.passes_done << " passes &middot; seed " << r.seed
    << (r.out.complete ? "" : " &middot; <b class=\"fail\">INCOMPLETE</b>") << "</p>\n";
  const std::string conf = html_number(100.0 * r.confidence) + " %";

  // Ledger: channels in a fixed order, detected first, emitted last as the total.
  h << "<h2 id=\"ledger\">Energy ledger</h2>\n";
  const auto& L = S["ledger"];
  if (L.is_null() || !L.contains("fractions")) {
    not_applicable(h, S.contains("ledger_reason") ? S["ledger_reason"].get<std::string>()
                                                  : "the run traced no photons");
  } else {
    struct channel {
      std::string name;
      double lm;
    };
    std::vector<channel> rows = {{"detected", L["detected_lm"].get<double>()}};
    for (const auto& [k, v] : L["absorbed_by_material"].items()) rows.push_back({k, v.get<double>()});
    for (const char* k : {"escaped", "returned", "terminated"})
      rows.push_back({k, L[std::string(k) + "_lm"].get<double>()});
    const double emitted = L["emitted_lm"].get<double>();
    const std::string lm_format = fixed_format(emitted);
    const auto& fr = L["fractions"];
    h << "<table class=\"ledger\"><tr><th>channel</th><th>flux (lm)</th><th>share of emitted (%)</th>"
         "<th>standard error (%)</th></tr>\n";
    std::vector<chart_bar> bars;
    for (const channel& c : rows) {
      const bool has = fr.contains(c.name);
      const double share = has ? fr[c.name]["fraction"].get<double>() : (emitted > 0 ? c.lm / emitted : NAN);
      const double se = has ? fr[c.name]["stderr"].get<double>() : NAN;
      h << "<tr><td>" << html_escape(c.name) << "</td><td>" << html_number(c.lm, lm_format.c_str())
        << "</td><td>" << html_number(100 * share, "%.3f") << "</td><td>" << html_number(100 * se, "%.3f")
        << "</td></tr>\n";
      bars.push_back({c.name, share, std::isfinite(se) ? se : 0.0});
    }
    h << "<tr><th>emitted</th><th>" << html_number(emitted, lm_format.c_str())
      << "</th><th>100.000</th><th></th></tr>\n</table>\n";
    svg_bar_chart(h, "share of the emitted flux (bars: \u00b11 standard error)", bars, true, 1.0);

    // The same losses by place: which object and role absorbed the light, which surface it
    // left the scene after, which port it went back out through; largest first.
    const ledger_places places =
        ledger_by_place(r.out.photons.ledger, r.surface_names, r.medium_names, r.entrance_names);
    h << "<h3 id=\"losses-by-place\">Losses by place</h3>\n";
    if (places.entries.empty()) {
      not_applicable(h, "no photon was absorbed, escaped or returned.");
    } else {
      h << "<p>Absorbed: at an object's role, or in its bulk. Escaped: after the last surface the "
           "light met (none: it met none). Returned: back out through an entrance port.</p>\n"
           "<table class=\"ledger\"><tr><th>where</th><th>what</th><th>flux (lm)</th>"
           "<th>share of emitted (%)</th><th>standard error (%)</th></tr>\n";
      std::vector<chart_bar> place_bars;
      for (const ledger_place& p : places.entries) {
        h << "<tr><td>" << html_breakable(p.where) << "</td><td>" << p.channel << "</td><td>"
          << html_number(p.fraction * emitted, lm_format.c_str()) << "</td><td>" << html_number(100 * p.fraction, "%.3f")
          << "</td><td>" << html_number(100 * p.stderr_fraction, "%.3f") << "</td></tr>\n";
        place_bars.push_back({p.channel + ": " + p.where, p.fraction, p.stderr_fraction});
      }
      h << "</table>\n";
      svg_bar_chart(h, "losses by place, share of the emitted flux (bars: \u00b11 standard error)", place_bars,
                    true, 1.0);
    }
  }

  // Detectors: metrics and maps.
  h << "<h2 id=\"detectors\">Detectors</h2>\n";
  if (rep.detectors.empty()) {
    not_applicable(h, "this spec has no irradiance detectors.");
  } else {
    h << "<table><tr><th>detector</th><th>flux lm</th><th>efficiency</th>"
      << "<th>efficiency error bound (" << conf << ")</th>";
    for (const char* m : uniformity_metric_names) h << "<th>" << html_breakable(m) << "</th>";
    h << "<th>pass</th></tr>\n";
    for (const auto& d : rep.detectors) {
      const auto& u = S["detectors"][d.id]["uniformity"];
      h << "<tr><td>" << html_escape(d.id) << "</td><td>" << html_number(d.flux_lm.value) << " &plusmn; " << html_number(d.flux_lm.stderr_)
        << "</td><td>" << html_number(d.efficiency.value) << " &plusmn; " << html_number(d.efficiency.stderr_) << "</td><td>"
        << (std::isfinite(d.efficiency.error) ? html_number(d.efficiency.error) : "&ndash;")
        << (d.efficiency.bias != 0.0 ? " (bias " + html_number(d.efficiency.bias) + ")" : "") << "</td>";
      for (const char* m : uniformity_metric_names) {
        const auto& e = u[m];
        const bool fail = e.contains("pass") && !e["pass"].get<bool>();
        h << "<td" << (fail ? " class=\"fail\"" : "") << ">"
          << (!e["value"].is_number() ? "&ndash;"
                                      : html_number(e["value"].get<double>()) + " &plusmn; " +
                                            (e["stderr"].is_number() ? html_number(e["stderr"].get<double>()) : "&ndash;"))
          << (e.contains("target") ? " (target " + html_number(e["target"].get<double>()) + ")" : "") << "</td>";
      }
      h << "<td>" << (u.contains("pass") ? (u["pass"].get<bool>() ? "yes" : "<b class=\"fail\">no</b>") : "")
        << "</td></tr>\n";
    }
    h << "</table>\n<p class=\"metrics-key\">min_over_max: min / max of the ROI cells; min_over_mean: "
         "min / mean; cv: standard deviation / mean (lower is better); nine_point and thirteen_point: "
         "min / max over 9 or 13 sample points of the ROI.</p>\n<p>Standard errors: " << html_escape(rep.uniformity.empty() ? "" : rep.uniformity[0].uncertainty)
      << " (metrics); efficiency from independent batches or passes.</p>\n";
    for (const auto& d : rep.detectors) {
      const auto& u = S["detectors"][d.id]["uniformity"];
      if (u.contains("warning"))
        h << "<p class=\"fail\">" << html_escape(d.id) << ": " << html_escape(u["warning"].get<std::string>())
          << "</p>\n";
    }
    // One page scale: a map's size follows its detector's, between a readable min and a max.
    double page_long = 0.0;
    for (const irradiance_detector& d : r.detectors) page_long = std::max({page_long, d.width, d.height});
    bool any_map = false;
    for (const irradiance_detector& d : r.detectors) any_map |= d.nx > 1 && d.ny > 1;
    if (any_map) toggle_before_maps("Detectors");
    h << "<div class=\"row\">\n";
    for (size_t i = 0; i < rep.detectors.size(); ++i) {
      const irradiance_detector& d = r.detectors[i];
      const grid_map m = detector_map(d, rep.detectors[i].cell_lux);
      if (d.nx == 1 || d.ny == 1) {
        strip_profile(h, d, m);
        continue;
      }
      heatmap_input in = detector_heatmap(m, d.width, d.height,
                                          d.id + " (illuminance, lux) \u2013 " + html_number(d.width, "%g") +
                                              " \u00d7 " + html_number(d.height, "%g") + " mm",
                                          orientation_note(d));
      in.long_side_px = heatmap_long_side_px(std::max(d.width, d.height), page_long);
      in.outlines = roi_outlines(detector_spec_entry(r.resolved_spec, d.id));
      in.log_view = true;
      svg_heatmap(h, in);
    }
    h << "</div>\n";
  }

  h << "<h2 id=\"profiles\">Profiles</h2>\n";
  bool any_profile = false;
  for (const irradiance_detector& d : r.detectors)
    any_profile |= (d.nx > 1 && d.ny > 1) || d.shape == detector_shape::cylinder;
  if (!any_profile) {
    not_applicable(h, rep.detectors.empty() ? "this spec has no irradiance detectors."
                                            : "every detector is a single row or column of cells; its "
                                              "profile is under Detectors.");
  } else {
    h << "<p>Illuminance along each detector axis: the mean over the other axis and the centre line, "
         "bands &plusmn;1 standard error (also in ID_profile.csv).</p>\n<div class=\"row\">\n";
    for (size_t i = 0; i < rep.detectors.size(); ++i) {
      const irradiance_detector& d = r.detectors[i];
      // A cylinder's emission along its axis (lm/m): the design curve of a side-emitting pipe.
      if (d.shape == detector_shape::cylinder) {
        const nlohmann::json& dets = rep.summary.value("detectors", nlohmann::json::object());
        if (dets.contains(d.id) && dets[d.id].contains("axial_emission"))
          axial_emission_chart(h, d.id, dets[d.id]["axial_emission"]);
      }
      if (d.nx == 1 || d.ny == 1) continue;
      const auto p = grid_profiles(detector_map(d, rep.detectors[i].cell_lux));
      for (const axis_profile& a : p)
        svg_line_chart(h, d.id + " along " + a.axis, a.axis + " (mm)", "illuminance (lux)",
                       {profile_series("mean over " + a.across, a.position, a.mean),
                        profile_series("centre line", a.position, a.centre)});
    }
    h << "</div>\n";
  }

  h << "<h2 id=\"cameras\">Cameras</h2>\n";
  if (rep.cameras.empty()) {
    not_applicable(h, "this spec has no luminance cameras or meters" +
                          std::string(r.cameras.empty() ? "." : " estimated by this method (forward traces photons only)."));
  } else {
    h << "<table><tr><th>id</th><th>pixels</th><th>mean cd/m&sup2;</th><th>stderr</th>"
         "<th>estimated bias</th><th>error bound (" << conf << ")</th></tr>\n";
    for (const camera_stats& c : rep.cameras)
      h << "<tr><td>" << html_escape(c.id) << (c.meter ? " (meter)" : "") << "</td><td>"
        << (c.meter ? std::string("&ndash;") : std::to_string(c.width) + " \u00d7 " + std::to_string(c.height))
        << "</td><td>" << html_number(c.mean.value) << "</td><td>" << html_number(c.mean.stderr_) << "</td><td>"
        << html_number(c.mean.bias) << "</td><td>" << (std::isfinite(c.mean.error) ? html_number(c.mean.error) : "&ndash;")
        << "</td></tr>\n";
    h << "</table>\n";
    bool any_map = false;
    for (const camera_stats& c : rep.cameras) any_map |= !c.meter;
    if (any_map) toggle_before_maps("Cameras");
    h << "<div class=\"row\">\n";
    for (const camera_stats& c : rep.cameras) {
      if (c.meter) continue;
      heatmap_input in;
      in.title = c.id + " (luminance, cd/m\u00b2; " + std::to_string(c.width) + " \u00d7 " +
                 std::to_string(c.height) + " pixels)";
      in.unit = "cd/m\u00b2";
      for (const auto& p : c.pixels) in.values.push_back(p.value);
      in.nx = c.width;
      in.ny = c.height;
      in.x_max = c.width;
      in.y_max = c.height;
      in.y_up = false;
      in.x_name = "column";
      in.y_name = "row";
      in.axis_unit = "px";
      in.long_side_px = 400;
      in.scale_max = camera_scale_max(c);  // as in ID.png
      in.orientation = "As the camera sees the scene: row 0 at the top, column 0 at the left. Colour "
                       "scale to the 99th percentile of the pixels (" + html_number(in.scale_max) +
                       " cd/m\u00b2); brighter pixels take the top colour" +
                       (std::isfinite(c.max_cd_m2) ? " (max " + html_number(c.max_cd_m2) + ")." : ".");
      in.log_view = true;
      svg_heatmap(h, in);
    }
    h << "</div>\n";
  }
  h << "<h2 id=\"angular\">Angular distribution</h2>\n";
  if (rep.angular.empty()) {
    not_applicable(h, "no irradiance detector has angular_cells (add them to see the light it counts by direction).");
  } else {
    toggle_before_maps("Angular distribution");
    angular_section(h, r.detectors, rep.angular);
  }
  h << "<h2 id=\"far-field\">Far field</h2>\n";
  if (rep.far_fields.empty()) {
    not_applicable(h, "this spec has no far_field detectors (add one to see the intensity distribution, in cd, of the "
                      "light leaving the scene).");
  } else {
    toggle_before_maps("Far field");
    far_field_section(h, r.far_fields, rep.far_fields);
  }
  h << "<h2>Resolved spec</h2>\n<pre>" << html_escape(r.resolved_spec.dump(2)) << "</pre>\n</body></html>\n";
  return h.str();
}

}  // namespace lg
