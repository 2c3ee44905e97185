#include "tests/cli/cli_run.h"

#include <sys/wait.h>
#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <cstdlib>
#include <stdexcept>

namespace lg::test {

namespace {
command_result run_command(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
}  // namespace

// LIGHTGUIDE_TEST_EXE runs the tests against another build (e.g. an older one, to see a new
// test fail before its fix).
std::string exe() {
  const char* e = std::getenv("LIGHTGUIDE_TEST_EXE");
  return e && *e ? e : LIGHTGUIDE_EXE;
}

command_result run_lightguide(const std::string& args) {
  return run_command(exe() + " " + args + " 2>&1");
}

command_result run_shell(const std::string& script) {
  return run_command("LG=" + exe() + " bash -c '" + script + "' 2>&1");
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("lightguide_" + prefix + "_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

image decode_png(const std::string& f) {
  const auto be32 = [&](size_t i) {
    return uint32_t(uint8_t(f[i])) << 24 | uint32_t(uint8_t(f[i + 1])) << 16 |
           uint32_t(uint8_t(f[i + 2])) << 8 | uint32_t(uint8_t(f[i + 3]));
  };
  if (f.size() < 33 || f.compare(1, 3, "PNG") != 0) throw std::runtime_error("not a PNG");
  image im;
  int channels = 0;
  std::string idat;
  for (size_t i = 8; i + 8 <= f.size();) {
    const uint32_t len = be32(i);
    const std::string type = f.substr(i + 4, 4);
    if (type == "IHDR") {
      im.w = int(be32(i + 8));
      im.h = int(be32(i + 12));
      const int depth = uint8_t(f[i + 16]), colour = uint8_t(f[i + 17]),
                interlace = uint8_t(f[i + 20]);
      if (depth != 8 || interlace != 0 || (colour != 0 && colour != 2 && colour != 6))
        throw std::runtime_error("unsupported PNG layout");
      channels = colour == 0 ? 1 : colour == 2 ? 3 : 4;
    } else if (type == "IDAT") {
      idat += f.substr(i + 8, len);
    }
    i += 12 + len;
  }
  const size_t stride = size_t(im.w) * channels;
  std::vector<uint8_t> raw((stride + 1) * im.h);
  uLongf n = raw.size();
  if (uncompress(raw.data(), &n, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) !=
          Z_OK ||
      n != raw.size())
    throw std::runtime_error("PNG data does not inflate");
  // Undo the per-row filters (PNG spec section 9).
  std::vector<uint8_t> prev(stride, 0), row(stride);
  im.rgba.reserve(size_t(im.w) * im.h);
  for (int y = 0; y < im.h; ++y) {
    const uint8_t filter = raw[y * (stride + 1)];
    const uint8_t* in = &raw[y * (stride + 1) + 1];
    for (size_t x = 0; x < stride; ++x) {
      const int a = x >= size_t(channels) ? row[x - channels] : 0, b = prev[x],
                c = x >= size_t(channels) ? prev[x - channels] : 0;
      int pred = 0;
      if (filter == 1)
        pred = a;
      else if (filter == 2)
        pred = b;
      else if (filter == 3)
        pred = (a + b) / 2;
      else if (filter == 4) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      row[x] = uint8_t(in[x] + pred);
    }
    for (int x = 0; x < im.w; ++x) {
      const uint8_t* p = &row[size_t(x) * channels];
      const uint8_t r = p[0], g = channels >= 3 ? p[1] : p[0], b = channels >= 3 ? p[2] : p[0];
      im.rgba.push_back(uint32_t(r) << 24 | uint32_t(g) << 16 | uint32_t(b) << 8 |
                        (channels == 4 ? p[3] : 255));
    }
    prev = row;
  }
  return im;
}

std::vector<std::vector<std::string>> csv_lines(const std::filesystem::path& p) {
  std::istringstream in(read_text(p));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') f.back() += c, ++i;
      else if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) f.emplace_back();
      else f.back() += c;
    }
    rows.push_back(f);
  }
  return rows;
}

}  // namespace lg::test
