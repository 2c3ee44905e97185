#include "analysis/uniformity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace lg {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double ratio(double a, double b) {
  return b > 0.0 ? a / b : nan;
}

// Standard error of bootstrap replicates: sqrt(scale * sum of squared deviations).
double spread(const std::vector<double>& x, double scale) {
  if (x.size() < 2) return 0.0;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= double(x.size());
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return std::sqrt(ss * scale);
}

constexpr int split_partitions = 64;

// Mean over random partitions of the batches into g equal groups of per = floor(B / g) batches
// (a remainder left out) of the groups' sample variance of each metric times per / B: an
// estimate of Var(metric at n photons) * n / N for groups of n = N per / B photons. Partitions
// where a group's metric is undefined are skipped for that metric.
struct split_result {
  uniformity_values var;
  std::array<bool, uniformity_metric_count> all_zero;  // the metric was 0 in every group
};
split_result split_variance(const detector_counts& c, int nx, const cell_range& roi, int g,
                            std::mt19937_64& rng, const std::vector<double>& scale) {
  const int B = c.batches, per = B / g;
  std::vector<int> order(B);
  for (int b = 0; b < B; ++b) order[b] = b;
  std::array<double, uniformity_metric_count> sum{};
  std::array<int, uniformity_metric_count> used{};
  split_result r;
  r.all_zero.fill(true);
  std::vector<uniformity_values> m(g);
  std::vector<double> cells(c.cells);
  for (int p = 0; p < split_partitions; ++p) {
    std::shuffle(order.begin(), order.end(), rng);
    for (int k = 0; k < g; ++k) {
      std::fill(cells.begin(), cells.end(), 0.0);
      for (int j = k * per; j < (k + 1) * per; ++j)
        for (int q = 0; q < c.cells; ++q)
          cells[q] += double(c.counts[size_t(order[j]) * c.cells + q]);
      if (!scale.empty())
        for (int q = 0; q < c.cells; ++q) cells[q] *= scale[size_t(q)];
      m[k] = uniformity_metrics(cells, nx, roi);
    }
    for (int i = 0; i < uniformity_metric_count; ++i) {
      double mean = 0.0, ss = 0.0;
      bool defined = true;
      for (const auto& x : m) {
        mean += x[i] / g;
        defined = defined && !std::isnan(x[i]);
        r.all_zero[i] = r.all_zero[i] && x[i] == 0.0;
      }
      if (!defined) continue;
      for (const auto& x : m) ss += (x[i] - mean) * (x[i] - mean);
      sum[i] += ss / (g - 1) * per / B;
      ++used[i];
    }
  }
  for (int i = 0; i < uniformity_metric_count; ++i) r.var[i] = used[i] ? sum[i] / used[i] : nan;
  return r;
}

}  // namespace

int uniformity_metric_index(const std::string& name) {
  for (int i = 0; i < uniformity_metric_count; ++i)
    if (name == uniformity_metric_names[i]) return i;
  return -1;
}

std::array<double, 4> roi_shape::bounds() const {
  if (type == kind::rectangle) return box;
  if (type == kind::circle)
    return {center[0] - radius, center[1] - radius, center[0] + radius, center[1] + radius};
  std::array<double, 4> b{HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& v : vertices) {
    b[0] = std::min(b[0], v[0]), b[1] = std::min(b[1], v[1]);
    b[2] = std::max(b[2], v[0]), b[3] = std::max(b[3], v[1]);
  }
  return b;
}

roi_shape roi_rectangle(double x_min, double y_min, double x_max, double y_max) {
  roi_shape r;
  r.box = {x_min, y_min, x_max, y_max};
  return r;
}

roi_shape roi_circle(double cx, double cy, double radius) {
  roi_shape r;
  r.type = roi_shape::kind::circle;
  r.center = {cx, cy};
  r.radius = radius;
  return r;
}

roi_shape roi_polygon(std::vector<std::array<double, 2>> vertices) {
  roi_shape r;
  r.type = roi_shape::kind::polygon;
  r.vertices = std::move(vertices);
  return r;
}

roi_shape roi_from_json(const nlohmann::json& j) {
  if (j.is_array())
    return roi_rectangle(j[0].get<double>(), j[1].get<double>(), j[2].get<double>(),
                         j[3].get<double>());
  if (j.contains("circle")) {
    const auto& c = j["circle"];
    return roi_circle(c["center"][0].get<double>(), c["center"][1].get<double>(),
                      c["radius"].get<double>());
  }
  std::vector<std::array<double, 2>> v;
  for (const auto& p : j["polygon"]) v.push_back({p[0].get<double>(), p[1].get<double>()});
  return roi_polygon(std::move(v));
}

namespace {

// Area of the disc of radius r about the origin within the rectangle spanned by the origin and
// (x, y), signed by the quadrant (sign(x) sign(y)), so a rectangle's area follows by
// inclusion-exclusion of its corners. For x, y >= 0 it is the integral over [0, x] of
// min(y, sqrt(r^2 - t^2)): y up to t = sqrt(r^2 - y^2), then the arc.
double disc_corner_area(double x, double y, double r) {
  const double sign = (x < 0.0) != (y < 0.0) ? -1.0 : 1.0;
  x = std::min(std::abs(x), r);
  y = std::min(std::abs(y), r);
  const auto arc = [r](double t) {  // integral of sqrt(r^2 - u^2) over [0, t]
    return 0.5 * (t * std::sqrt(std::max(0.0, r * r - t * t)) +
                  r * r * std::asin(std::clamp(t / r, -1.0, 1.0)));
  };
  const double a = std::min(x, std::sqrt(std::max(0.0, r * r - y * y)));
  return sign * (y * a + arc(x) - arc(a));
}

// Signed area (shoelace) of a polygon.
double polygon_area(const std::vector<std::array<double, 2>>& p) {
  double a = 0.0;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    a += p[j][0] * p[i][1] - p[i][0] * p[j][1];
  return 0.5 * a;
}

// The polygon clipped to the half-plane s * p[axis] <= s * bound (Sutherland-Hodgman). On a
// concave polygon the result may run along the clip line twice in opposite directions; those
// edges enclose no area, so the shoelace area of the result stays exact.
std::vector<std::array<double, 2>> clip_half_plane(const std::vector<std::array<double, 2>>& p,
                                                   int axis, double bound, double s) {
  std::vector<std::array<double, 2>> out;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    const double da = s * (a[axis] - bound), db = s * (b[axis] - bound);
    if (da <= 0.0) out.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) {
      const double t = da / (da - db);
      std::array<double, 2> q{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
      q[axis] = bound;
      out.push_back(q);
    }
  }
  return out;
}

// Shares within this of 0 or 1 are the clipping's rounding (a few ulps of the coordinates,
// relative to the cell area), not geometry: snapped so a cell on an edge is exactly in or out.
constexpr double share_rounding = 1e-9;

}  // namespace

double roi_share(const roi_shape& roi, double x0, double y0, double x1, double y1) {
  const double cell = (x1 - x0) * (y1 - y0);
  double inside = 0.0;
  if (roi.type == roi_shape::kind::rectangle) {
    const double ox = std::min(x1, roi.box[2]) - std::max(x0, roi.box[0]);
    const double oy = std::min(y1, roi.box[3]) - std::max(y0, roi.box[1]);
    inside = std::max(0.0, ox) * std::max(0.0, oy);
  } else if (roi.type == roi_shape::kind::circle) {
    const double r = roi.radius;
    const double ax = x0 - roi.center[0], bx = x1 - roi.center[0];
    const double ay = y0 - roi.center[1], by = y1 - roi.center[1];
    const double nx = std::clamp(0.0, ax, bx), ny = std::clamp(0.0, ay, by);  // nearest point
    if (nx * nx + ny * ny >= r * r) return 0.0;
    const double fx = std::max(ax * ax, bx * bx), fy = std::max(ay * ay, by * by);  // farthest
    if (fx + fy <= r * r) return 1.0;
    inside = disc_corner_area(bx, by, r) - disc_corner_area(ax, by, r) -
             disc_corner_area(bx, ay, r) + disc_corner_area(ax, ay, r);
  } else {
    // Relative to the cell's corner, so the shoelace sums small numbers.
    std::vector<std::array<double, 2>> p;
    for (const auto& v : roi.vertices) p.push_back({v[0] - x0, v[1] - y0});
    p = clip_half_plane(p, 0, 0.0, -1.0);
    if (!p.empty()) p = clip_half_plane(p, 0, x1 - x0, 1.0);
    if (!p.empty()) p = clip_half_plane(p, 1, 0.0, -1.0);
    if (!p.empty()) p = clip_half_plane(p, 1, y1 - y0, 1.0);
    inside = p.size() >= 3 ? std::abs(polygon_area(p)) : 0.0;
  }
  const double share = std::clamp(inside / cell, 0.0, 1.0);
  return share < share_rounding ? 0.0 : share > 1.0 - share_rounding ? 1.0 : share;
}

cell_range roi_cells(const irradiance_detector& d, const roi_shape& roi) {
  const double cw = d.width / d.nx, ch = d.height / d.ny;
  const double gx = -0.5 * d.width, gy = -0.5 * d.height;
  std::vector<double> all(size_t(d.nx) * size_t(d.ny), 0.0);
  cell_range r{d.nx, d.ny, 0, 0, {}, {}};
  for (int iy = 0; iy < d.ny; ++iy)
    for (int ix = 0; ix < d.nx; ++ix) {
      const double s = roi_share(roi, gx + ix * cw, gy + iy * ch, gx + (ix + 1) * cw,
                                 gy + (iy + 1) * ch);
      all[size_t(iy) * d.nx + ix] = s;
      if (s > 0.0) {
        r.ix0 = std::min(r.ix0, ix), r.ix1 = std::max(r.ix1, ix + 1);
        r.iy0 = std::min(r.iy0, iy), r.iy1 = std::max(r.iy1, iy + 1);
      }
    }
  if (r.ix1 <= r.ix0 || r.iy1 <= r.iy0) return {0, 0, 0, 0, {}, {}};
  for (int iy = r.iy0; iy < r.iy1; ++iy)
    for (int ix = r.ix0; ix < r.ix1; ++ix) r.share.push_back(all[size_t(iy) * d.nx + ix]);
  // Sample points at the standard fractions of the bounding box, in cell units from the grid
  // corner; a point on a cell edge (to rounding) takes the cell above it, as the cell-index
  // rule does.
  const auto b = roi.bounds();
  const auto cell_of = [](double u) {
    const double k = std::round(u);
    return std::abs(u - k) < share_rounding ? k : std::floor(u);
  };
  std::array<std::array<int, 2>, 13> pts{};
  int k = 0;
  const auto place = [&](double fx, double fy) {
    const double u = (b[0] - gx + fx * (b[2] - b[0])) / cw;
    const double v = (b[1] - gy + fy * (b[3] - b[1])) / ch;
    const int cx = int(cell_of(u)), cy = int(cell_of(v));
    if (cx >= r.ix0 && cx < r.ix1 && cy >= r.iy0 && cy < r.iy1 && r.counts(cx, cy)) {
      pts[k++] = {cx, cy};
      return;
    }
    // The counted cell nearest the point (distance in mm to the cell; ties: lowest row, then
    // column); without any counted cell, the range's cell nearest it (the metric is undefined).
    double best = HUGE_VAL;
    std::array<int, 2> at{std::clamp(cx, r.ix0, r.ix1 - 1), std::clamp(cy, r.iy0, r.iy1 - 1)};
    for (int iy = r.iy0; iy < r.iy1; ++iy)
      for (int ix = r.ix0; ix < r.ix1; ++ix) {
        if (!r.counts(ix, iy)) continue;
        const double dx = std::max({0.0, ix - u, u - (ix + 1)}) * cw;
        const double dy = std::max({0.0, iy - v, v - (iy + 1)}) * ch;
        if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, at = {ix, iy};
      }
    pts[k++] = at;
  };
  for (double fy : {1.0 / 6, 0.5, 5.0 / 6})
    for (double fx : {1.0 / 6, 0.5, 5.0 / 6}) place(fx, fy);
  for (double fy : {1.0 / 12, 11.0 / 12})
    for (double fx : {1.0 / 12, 11.0 / 12}) place(fx, fy);
  r.points = pts;
  return r;
}

cell_range receiver_roi(const irradiance_detector& d, cell_range roi) {
  if (!d.receiver || roi.nx() <= 0 || roi.ny() <= 0) return roi;
  const double nominal = (d.width / d.nx) * (d.height / d.ny);
  const auto points = uniformity_points(roi);
  std::vector<double> share;
  for (int iy = roi.iy0; iy < roi.iy1; ++iy)
    for (int ix = roi.ix0; ix < roi.ix1; ++ix) {
      const double cover = std::clamp(d.cell_area_mm2(iy * d.nx + ix) / nominal, 0.0, 1.0);
      const double s = roi.share_of(ix, iy) * (cover > 1.0 - share_rounding ? 1.0 : cover);
      share.push_back(s < share_rounding ? 0.0 : s);
    }
  roi.share = std::move(share);
  // A sample point on a cell that no longer counts moves to the counted cell nearest it.
  std::array<std::array<int, 2>, 13> moved = points;
  for (auto& p : moved) {
    if (roi.counts(p[0], p[1])) continue;
    const std::array<int, 2> at = p;
    int best = std::numeric_limits<int>::max();
    for (int iy = roi.iy0; iy < roi.iy1; ++iy)
      for (int ix = roi.ix0; ix < roi.ix1; ++ix)
        if (roi.counts(ix, iy)) {
          const int dist = (ix - at[0]) * (ix - at[0]) + (iy - at[1]) * (iy - at[1]);
          if (dist < best) best = dist, p = {ix, iy};
        }
  }
  roi.points = moved;
  return roi;
}

cell_range roi_cells(const irradiance_detector& d, const nlohmann::json& roi_mm) {
  return roi_cells(d, roi_from_json(roi_mm));
}

cell_range roi_cells(const irradiance_detector& d, double x_min, double y_min, double x_max,
                     double y_max) {
  return roi_cells(d, roi_rectangle(x_min, y_min, x_max, y_max));
}

std::array<std::array<int, 2>, 13> uniformity_points(const cell_range& roi) {
  if (roi.points) return *roi.points;
  const auto at = [](int lo, int n, double f) {
    return lo + std::clamp(int(std::floor(f * n)), 0, n - 1);
  };
  std::array<std::array<int, 2>, 13> p{};
  int k = 0;
  for (double fy : {1.0 / 6, 0.5, 5.0 / 6})
    for (double fx : {1.0 / 6, 0.5, 5.0 / 6})
      p[k++] = {at(roi.ix0, roi.nx(), fx), at(roi.iy0, roi.ny(), fy)};
  for (double fy : {1.0 / 12, 11.0 / 12})
    for (double fx : {1.0 / 12, 11.0 / 12})
      p[k++] = {at(roi.ix0, roi.nx(), fx), at(roi.iy0, roi.ny(), fy)};
  return p;
}

uniformity_values uniformity_metrics(const std::vector<double>& cells, int nx,
                                     const cell_range& roi) {
  uniformity_values m;
  m.fill(nan);
  if (roi.nx() <= 0 || roi.ny() <= 0) return m;
  // min / max over the counted cells; mean and variance weighted by the share inside.
  double lo = HUGE_VAL, hi = -HUGE_VAL, sw = 0.0, sum = 0.0, sum2 = 0.0;
  for (int iy = roi.iy0; iy < roi.iy1; ++iy)
    for (int ix = roi.ix0; ix < roi.ix1; ++ix) {
      const double v = cells[size_t(iy) * nx + ix], w = roi.share_of(ix, iy);
      if (w == 0.0) continue;  // outside (a receiver's cell without faces has no value)
      if (roi.counts(ix, iy)) lo = std::min(lo, v), hi = std::max(hi, v);
      sw += w;
      sum += w * v;
      sum2 += w * v * v;
    }
  const double mean = sum / sw;
  m[2] = ratio(std::sqrt(std::max(0.0, sum2 / sw - mean * mean)), mean);
  if (lo > hi) return m;  // no cell counts for the min-based metrics
  m[0] = ratio(lo, hi);
  m[1] = ratio(lo, mean);
  const auto pts = uniformity_points(roi);
  double plo = HUGE_VAL, phi = -HUGE_VAL;
  for (int k = 0; k < 13; ++k) {
    const double v = cells[size_t(pts[k][1]) * nx + pts[k][0]];
    plo = std::min(plo, v);
    phi = std::max(phi, v);
    if (k == 8) m[3] = ratio(plo, phi);
  }
  m[4] = ratio(plo, phi);
  return m;
}

uniformity_result uniformity_from_batches(const detector_counts& c, int nx,
                                          const std::vector<uint64_t>& batch_photons,
                                          const cell_range& roi, const std::vector<double>& scale) {
  uniformity_result u;
  u.roi = roi;
  const int B = c.batches;
  std::vector<double> total(c.cells, 0.0);
  for (int b = 0; b < B; ++b)
    for (int k = 0; k < c.cells; ++k) total[k] += double(c.counts[size_t(b) * c.cells + k]);
  std::vector<double> value = total;
  if (!scale.empty())
    for (int k = 0; k < c.cells; ++k) value[size_t(k)] *= scale[size_t(k)];
  const uniformity_values full = uniformity_metrics(value, nx, roi);
  // Fixed seed: the partitions are part of the estimator, so results stay reproducible.
  std::mt19937_64 rng(0x9e3779b97f4a7c15ull);
  const split_result half = split_variance(c, nx, roi, 2, rng, scale);
  const bool quarter_ok = B >= 4;
  const split_result quarter = quarter_ok ? split_variance(c, nx, roi, 4, rng, scale) : half;
  u.uncertainty =
      quarter_ok
          ? "variance of independent half samples, extrapolated from quarter samples (" +
                std::to_string(split_partitions) + " random partitions of " + std::to_string(B) +
                " photon batches)"
          : "variance of independent half samples of " + std::to_string(B) + " photon batches";
  // Photons in the dimmest counted cell of the ROI and of each sample-point set, and in the
  // dimmest lit one (to tell cells outside the light from cells short of photons).
  double n_min = HUGE_VAL, n_min9 = HUGE_VAL, n_min13 = HUGE_VAL, n_lit = HUGE_VAL;
  int unlit = 0;
  for (int iy = roi.iy0; iy < roi.iy1; ++iy)
    for (int ix = roi.ix0; ix < roi.ix1; ++ix) {
      if (!roi.counts(ix, iy)) continue;
      const double n = total[size_t(iy) * nx + ix];
      n_min = std::min(n_min, n);
      if (n > 0.0) n_lit = std::min(n_lit, n);
      unlit += n == 0.0;
    }
  if (n_min < HUGE_VAL) {
    const auto pts = uniformity_points(roi);
    for (int k = 0; k < 13; ++k) {
      n_min13 = std::min(n_min13, total[size_t(pts[k][1]) * nx + pts[k][0]]);
      if (k == 8) n_min9 = n_min13;
    }
  }
  const double dimmest[uniformity_metric_count] = {n_min, n_min, nan, n_min9, n_min13};
  for (int i = 0; i < uniformity_metric_count; ++i) {
    u.metrics[i].value = full[i];
    double v = half.var[i] + std::max(0.0, half.var[i] - quarter.var[i]);
    if (half.all_zero[i] && full[i] > 0.0 && dimmest[i] > 0.0) v = full[i] * full[i] / dimmest[i];
    u.metrics[i].stderr_ = std::isnan(full[i]) ? nan : std::sqrt(v);
  }
  if (unlit > 0 && n_lit >= low_count_photons && n_lit < HUGE_VAL)
    u.warning = std::to_string(unlit) + " cell(s) of the region received no photon while every "
                "lit one holds >= " + std::to_string(low_count_photons) +
                ": they lie outside the light, so min-based metrics are 0 whatever the photon "
                "count; fit uniformity_roi_mm to the lit area (e.g. a circle on a round exit)";
  else if (n_min < low_count_photons)
    u.warning = "the dimmest cell holds " + std::to_string(uint64_t(n_min)) + " photons (< " +
                std::to_string(low_count_photons) +
                "): min-based metrics are noise-dominated and biased low; trace more photons";
  (void)batch_photons;  // the metrics are scale-free: group sums need no normalisation
  return u;
}

uniformity_result uniformity_from_cells(const std::vector<estimate>& cells, int nx,
                                        const cell_range& roi, uint64_t seed) {
  constexpr int replicates = 200;
  uniformity_result u;
  u.roi = roi;
  u.uncertainty = "parametric bootstrap from per-cell standard errors (" +
                  std::to_string(replicates) + " replicates, cells taken as independent)";
  std::vector<double> v(cells.size());
  for (size_t k = 0; k < cells.size(); ++k) v[k] = cells[k].value;
  const uniformity_values full = uniformity_metrics(v, nx, roi);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z;
  std::vector<std::vector<double>> reps(uniformity_metric_count);
  for (int r = 0; r < replicates; ++r) {
    for (size_t k = 0; k < cells.size(); ++k) v[k] = cells[k].value + cells[k].stderr_ * z(rng);
    const uniformity_values m = uniformity_metrics(v, nx, roi);
    for (int i = 0; i < uniformity_metric_count; ++i) reps[i].push_back(m[i]);
  }
  for (int i = 0; i < uniformity_metric_count; ++i) {
    u.metrics[i].value = full[i];
    u.metrics[i].stderr_ = std::isnan(full[i]) ? nan : spread(reps[i], 1.0 / (replicates - 1));
  }
  return u;
}

// NaN stays a number inside nlohmann::json; make it null so readers see "undefined".
nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

nlohmann::json uniformity_json(const uniformity_result& u, const nlohmann::json& targets) {
  nlohmann::json j = nlohmann::json::object();
  bool any_target = false, all_pass = true, any_counted = false;
  for (int iy = u.roi.iy0; iy < u.roi.iy1; ++iy)
    for (int ix = u.roi.ix0; ix < u.roi.ix1; ++ix) any_counted = any_counted || u.roi.counts(ix, iy);
  for (int i = 0; i < uniformity_metric_count; ++i) {
    const char* name = uniformity_metric_names[i];
    const estimate& e = u.metrics[i];
    nlohmann::json m = {{"value", number_or_null(e.value)},
                        {"stderr", number_or_null(e.stderr_)},
                        {"bias", number_or_null(e.bias)},
                        {"error", number_or_null(e.error)}};
    // Every null says why: a reader must not have to guess whether a number went missing.
    const char* dark = i == 1 || i == 2
                           ? "undefined: the mean over the region is 0 (no light reached it)"
                           : "undefined: the brightest of its cells is 0 (no light reached them)";
    const char* spread = !std::isfinite(e.value) ? "undefined: so is the value"
                         : "undefined: the metric is undefined (no light) in every sub-sample or "
                           "replicate its spread is taken from; trace more photons";
    if (!std::isfinite(e.value)) m["value_reason"] = dark;
    if (!std::isfinite(e.value) && i != 2 && !any_counted)
      m["value_reason"] = "undefined: no cell lies at least half inside uniformity_roi_mm";
    if (!std::isfinite(e.stderr_)) m["stderr_reason"] = spread;
    if (!std::isfinite(e.bias)) m["bias_reason"] = spread;
    if (!std::isfinite(e.error)) m["error_reason"] = spread;
    if (targets.is_object() && targets.contains(name)) {
      const double t = targets[name].get<double>();
      const bool pass =
          !std::isnan(e.value) && (uniformity_lower_is_better(i) ? e.value <= t : e.value >= t);
      m["target"] = t;
      m["pass"] = pass;
      any_target = true;
      all_pass = all_pass && pass;
    }
    j[name] = m;
  }
  j["roi_cells"] = {u.roi.ix0, u.roi.iy0, u.roi.ix1, u.roi.iy1};
  j["uncertainty"] = u.uncertainty;
  if (any_target) j["pass"] = all_pass;
  if (!u.warning.empty()) j["warning"] = u.warning;
  return j;
}

ledger_places ledger_by_place(const photon_ledger& L, const std::vector<std::string>& surfaces,
                              const std::vector<std::string>& media,
                              const std::vector<std::string>& entrances) {
  ledger_places out;
  if (L.emitted == 0) return out;
  const double n = double(L.emitted);
  const auto name = [](const std::vector<std::string>& names, size_t i, const char* what) {
    return i < names.size() ? names[i] : std::string(what) + " " + std::to_string(i);
  };
  std::map<std::pair<std::string, std::string>, uint64_t> counts;  // one entry per name
  const auto add = [&](const char* channel, const std::string& where, uint64_t count) {
    if (count) counts[{channel, where}] += count;
  };
  for (size_t i = 0; i < L.absorbed_by_surface.size(); ++i)
    add("absorbed", name(surfaces, i, "surface"), L.absorbed_by_surface[i]);
  for (size_t i = 0; i < L.absorbed_bulk.size(); ++i) add("absorbed", "bulk:" + name(media, i, "medium"), L.absorbed_bulk[i]);
  add("absorbed", "detector_back", L.absorbed_detector_back);
  for (size_t i = 0; i < L.escaped_by.size(); ++i)
    add("escaped", i == 0 ? std::string("none") : name(surfaces, i - 1, "surface"), L.escaped_by[i]);
  for (size_t i = 0; i < L.returned_by.size(); ++i) add("returned", name(entrances, i, "port"), L.returned_by[i]);
  for (const auto& [key, count] : counts) {
    const double p = double(count) / n;
    out.entries.push_back({key.first, key.second, double(count), p, std::sqrt(p * (1.0 - p) / n)});
  }
  std::stable_sort(out.entries.begin(), out.entries.end(),
                   [](const ledger_place& a, const ledger_place& b) { return a.photons > b.photons; });
  return out;
}

nlohmann::json loss_breakdown_json(const photon_ledger& L,
                                   const std::vector<std::string>& materials,
                                   const std::vector<std::string>& media) {
  nlohmann::json j = nlohmann::json::object();
  if (L.emitted == 0) return j;
  const double n = double(L.emitted);
  const auto add = [&](const std::string& name, uint64_t count) {
    const double p = double(count) / n;
    j[name] = {{"fraction", p}, {"stderr", std::sqrt(p * (1.0 - p) / n)}};
  };
  add("detected", L.detected);
  for (size_t m = 0; m < L.absorbed_surface.size(); ++m)
    if (L.absorbed_surface[m]) add("surface:" + materials[m], L.absorbed_surface[m]);
  for (size_t m = 0; m < L.absorbed_bulk.size(); ++m)
    if (L.absorbed_bulk[m]) add("bulk:" + media[m], L.absorbed_bulk[m]);
  if (L.absorbed_detector_back) add("detector_back", L.absorbed_detector_back);
  add("escaped", L.escaped);
  add("returned", L.returned);
  add("terminated", L.terminated);
  return j;
}

}  // namespace lg
