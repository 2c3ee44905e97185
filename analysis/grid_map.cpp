#include "analysis/grid_map.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lg {

std::vector<double> grid_map::top_down_values() const {
  std::vector<double> v(cells.size());
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) v[size_t(ny - 1 - iy) * nx + ix] = at(ix, iy).value;
  return v;
}

grid_map detector_map(const irradiance_detector& d, std::vector<estimate> cells) {
  grid_map m;
  m.nx = d.nx;
  m.ny = d.ny;
  for (int ix = 0; ix < d.nx; ++ix) m.x.push_back(d.cell_x(ix));
  for (int iy = 0; iy < d.ny; ++iy) m.y.push_back(d.cell_y(iy));
  m.cells = std::move(cells);
  return m;
}

grid_map read_grid_csv(const std::string& path, int nx, int ny) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": missing");
  grid_map m;
  m.nx = nx;
  m.ny = ny;
  m.x.resize(nx);
  m.y.resize(ny);
  m.cells.reserve(size_t(nx) * ny);
  bool header = false;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string f[4];
    for (auto& x : f) std::getline(s, x, ',');
    if (!header) {
      const auto strip = [](std::string n) {
        const auto u = n.rfind('_');
        return u == std::string::npos ? n : n.substr(0, u);
      };
      m.x_name = strip(f[0]);
      m.y_name = strip(f[1]);
      header = true;
      continue;
    }
    const size_t k = m.cells.size();
    if (k >= size_t(nx) * ny)
      throw std::runtime_error(path + ": more rows than " + std::to_string(nx * ny) + " cells");
    try {
      m.x[k % nx] = std::stod(f[0]);
      m.y[k / nx] = std::stod(f[1]);
      // Undefined values (analysis/profile.h csv_number) come back as NaN.
      const auto value = [](const std::string& x) { return x == "undefined" ? NAN : std::stod(x); };
      m.cells.push_back({value(f[2]), value(f[3])});
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": malformed row '" + line + "'");
    }
  }
  if (m.cells.size() != size_t(nx) * ny)
    throw std::runtime_error(path + ": " + std::to_string(m.cells.size()) + " rows, expected " +
                             std::to_string(nx * ny));
  return m;
}

}  // namespace lg
