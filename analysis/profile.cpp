#include "analysis/profile.h"

#include <cmath>
#include <sstream>

namespace lg {
namespace {

// Mean of the defined ones of n cells given by cell(i) (a surface receiver's cells without
// faces are undefined), with the independent-cells standard error.
template <class F>
estimate mean_of(int n, F cell) {
  double s = 0.0, v = 0.0;
  int defined = 0;
  for (int i = 0; i < n; ++i) {
    const estimate& e = cell(i);
    if (!std::isfinite(e.value)) continue;
    s += e.value;
    v += e.stderr_ * e.stderr_;
    ++defined;
  }
  if (defined == 0) return {NAN, NAN};
  return {s / defined, std::sqrt(v) / defined};
}

// Profile along one axis: along_n positions; cell(i_along, j_across).
template <class F>
axis_profile profile(const std::string& axis, const std::string& across,
                     const std::vector<double>& pos, int across_n, F cell) {
  axis_profile p{axis, across, pos, {}, {}};
  const int lo = (across_n - 1) / 2, hi = across_n / 2;  // equal on an odd count
  for (size_t i = 0; i < pos.size(); ++i) {
    p.mean.push_back(mean_of(across_n, [&](int j) -> const estimate& { return cell(int(i), j); }));
    p.centre.push_back(
        mean_of(hi - lo + 1, [&](int j) -> const estimate& { return cell(int(i), lo + j); }));
  }
  return p;
}

}  // namespace

std::array<axis_profile, 2> grid_profiles(const grid_map& m) {
  if (m.nx <= 0 || m.ny <= 0) return {};
  return {profile(m.x_name, m.y_name, m.x, m.ny,
                  [&](int ix, int iy) -> const estimate& { return m.at(ix, iy); }),
          profile(m.y_name, m.x_name, m.y, m.nx,
                  [&](int iy, int ix) -> const estimate& { return m.at(ix, iy); })};
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "undefined";
  std::ostringstream s;
  s.precision(8);
  s << v;
  return s.str();
}

std::string profile_csv(const std::array<axis_profile, 2>& p) {
  std::ostringstream csv;
  csv.precision(8);
  csv << "axis,position_mm,illuminance_lux,stderr_lux,centre_lux,centre_stderr_lux\n";
  for (const axis_profile& a : p)
    for (size_t i = 0; i < a.position.size(); ++i)
      csv << a.axis << ',' << a.position[i] << ',' << csv_number(a.mean[i].value) << ','
          << csv_number(a.mean[i].stderr_) << ',' << csv_number(a.centre[i].value) << ','
          << csv_number(a.centre[i].stderr_) << '\n';
  return csv.str();
}

nlohmann::json profile_csv_columns() {
  const auto col = [](const char* name, const nlohmann::json& unit, const char* meaning) {
    return nlohmann::json{{"name", name}, {"unit", unit}, {"meaning", meaning}};
  };
  return {col("axis", nullptr, "the map axis the profile runs along (x or y)"),
          col("position_mm", "mm", "cell centre on that axis"),
          col("illuminance_lux", "lx", "mean over the other axis"),
          col("stderr_lux", "lx", "its standard error, the cells taken as independent"),
          col("centre_lux", "lx",
              "the centre line: the middle cells of the other axis (the mean of the two middle "
              "ones on an even count)"),
          col("centre_stderr_lux", "lx", "the centre line's standard error")};
}

chart_series profile_series(const std::string& name, const std::vector<double>& position,
                            const std::vector<estimate>& values) {
  chart_series s{name, position, {}, {}};
  for (const estimate& e : values) {
    s.y.push_back(e.value);
    s.error.push_back(e.stderr_);
  }
  return s;
}

}  // namespace lg
