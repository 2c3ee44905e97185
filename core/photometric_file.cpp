#include "core/photometric_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/text_lines.h"

namespace lg {
namespace {

// Decimals for about seven significant digits of the largest magnitude, in fixed notation.
int decimals_for(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  if (!(m > 0.0)) return 3;
  return std::clamp(6 - int(std::floor(std::log10(m))), 0, 9);
}

std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

// Ten numbers a line: well under LM-63-1995's 132 characters.
void put_list(std::ostringstream& o, const std::vector<double>& v, int decimals) {
  for (size_t i = 0; i < v.size(); ++i)
    o << fixed(v[i], decimals) << ((i + 1) % 10 == 0 || i + 1 == v.size() ? "\n" : " ");
}

std::string one_line(std::string s, size_t max) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s.substr(0, max);
}

void check_shape(const photometric_table& t) {
  if (t.c_deg.empty() || t.gamma_deg.empty() || t.candela.size() != t.c_deg.size() * t.gamma_deg.size())
    throw std::invalid_argument("photometric table: candela must hold one value per C-plane and gamma angle");
}

}  // namespace

std::string write_ies(const photometric_table& t) {
  check_shape(t);
  std::vector<double> h = t.c_deg;
  std::vector<double> cd = t.candela;
  if (h.size() > 1 && h.back() < 360.0) {  // "no lateral symmetry": C0 again as 360
    h.push_back(360.0);
    cd.insert(cd.end(), t.candela.begin(), t.candela.begin() + long(t.gamma_deg.size()));
  }
  std::ostringstream o;
  o << "IESNA:LM-63-2002\n";
  o << "[TEST] " << one_line(t.test, 200) << "\n";
  o << "[MANUFAC] lightguide\n";
  o << "[LUMINAIRE] " << one_line(t.luminaire, 200) << "\n";
  o << "[OTHER] far field computed by lightguide; absolute photometry\n";
  o << "TILT=NONE\n";
  // lamps, lumens per lamp (-1: absolute), multiplier, angles, type C, metres, w l h (point).
  o << "1 -1 1 " << t.gamma_deg.size() << ' ' << h.size() << " 1 2 0 0 0\n";
  o << "1 1 0\n";  // ballast factor, ballast-lamp factor (future use), input watts
  put_list(o, t.gamma_deg, 4);
  put_list(o, h, 4);
  const int d = decimals_for(cd);
  for (size_t c = 0; c < h.size(); ++c)
    put_list(o, std::vector<double>(cd.begin() + long(c * t.gamma_deg.size()),
                                    cd.begin() + long((c + 1) * t.gamma_deg.size())), d);
  return o.str();
}

std::string write_ldt(const photometric_table& t) {
  check_shape(t);
  if (!(t.lamp_flux_lm > 0.0)) throw std::invalid_argument("EULUMDAT needs a lamp flux > 0");
  const size_t mc = t.c_deg.size(), ng = t.gamma_deg.size();
  std::vector<double> rel(t.candela.size());
  for (size_t k = 0; k < rel.size(); ++k) rel[k] = t.candela[k] * 1000.0 / t.lamp_flux_lm;
  const int d = decimals_for(rel);
  std::ostringstream o;
  const auto line = [&](const std::string& s) { o << s << "\r\n"; };  // the format's DOS lines
  line("lightguide");                                   // 1 company
  line(mc == 1 ? "1" : "3");                            // 2 type: 1 rotationally symmetric, 3 other point source
  line(mc == 1 ? "1" : "0");                            // 3 symmetry
  line(std::to_string(mc));                             // 4 Mc
  line(fixed(mc == 1 ? 0.0 : 360.0 / double(mc), 4));   // 5 Dc
  line(std::to_string(ng));                             // 6 Ng
  line("0");                                            // 7 Dg: gamma angles listed
  line(one_line(t.test, 78));                           // 8 measurement report
  line(one_line(t.luminaire, 78));                      // 9 luminaire name
  line("far field");                                    // 10 luminaire number
  line(one_line(t.luminaire, 8) + ".ldt");              // 11 file name
  line("lightguide");                                   // 12 date / user
  for (int k = 13; k <= 21; ++k) line("0");             // 13-21 dimensions: a point
  line(fixed(t.downward_percent, 2));                   // 22 downward flux fraction
  line(fixed(t.lor_percent, 2));                        // 23 light output ratio
  line("1");                                            // 24 conversion factor
  line("0");                                            // 25 tilt
  line("1");                                            // 26 lamp sets
  line("1");                                            // 26a lamps
  line("light guide sources");                          // 26b type
  line(fixed(t.lamp_flux_lm, 4));                       // 26c total lamp flux (lm)
  line("0");                                            // 26d colour temperature
  line("0");                                            // 26e colour rendering
  line("0");                                            // 26f watts
  for (int k = 0; k < 10; ++k) line("0");               // 27 direct ratios: not computed
  for (double c : t.c_deg) line(fixed(c, 4));
  for (double g : t.gamma_deg) line(fixed(g, 4));
  for (size_t c = 0; c < mc; ++c)
    for (size_t g = 0; g < ng; ++g) line(fixed(rel[c * ng + g], d));
  return o.str();
}

namespace {

std::string at_line(const std::string& file, int line) { return file + ":" + std::to_string(line) + ": "; }

// %g: a tiny or huge value reads as itself, not as 0.000000.
std::string general(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Whitespace- and comma-separated numbers with the line each came from, read one at a time
// from the text (nothing is stored: a file of millions of values costs only its table).
struct number_stream {
  line_cursor lines;
  std::string_view rest;  // what is left of the current line
  std::string file;
  int last_line = 0;      // the line of the last token read (or of the TILT line)
  std::string_view peeked;
  int peeked_line = 0;
  bool has_peeked = false;

  number_stream(std::string_view text, std::string f, int first_line) : lines(text), file(std::move(f)), last_line(first_line) {}

  static bool separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\f' || c == '\v'; }
  // The next token and its line; false at the end of the text.
  bool peek(std::string_view& tok, int& line) {
    if (has_peeked) return tok = peeked, line = peeked_line, true;
    for (;;) {
      size_t i = 0;
      while (i < rest.size() && separator(rest[i])) ++i;
      if (i < rest.size()) {
        size_t j = i;
        while (j < rest.size() && !separator(rest[j])) ++j;
        peeked = rest.substr(i, j - i);
        rest = rest.substr(j);
        peeked_line = lines.line_number();
        has_peeked = true;
        return tok = peeked, line = peeked_line, true;
      }
      if (!lines.next(rest)) return false;
    }
  }
  bool at_end() {
    std::string_view t;
    int l;
    return !peek(t, l);
  }
  double next(const char* what) {
    std::string_view tok;
    int l = 0;
    if (!peek(tok, l)) throw photometric_error(at_line(file, last_line) + "ends before " + what);
    has_peeked = false;
    last_line = l;
    return parse_number(tok, file, l, what);
  }
  int line() {
    std::string_view t;
    int l = last_line;
    return peek(t, l) ? l : last_line;
  }
  // A count: a positive integer up to max.
  size_t count(const char* what, double max) {
    const int l = line();
    const double x = next(what);
    if (!(x >= 1.0 && x <= max && x == std::floor(x)))
      throw photometric_error(at_line(file, l) + what + " must be an integer from 1 to " +
                              std::to_string(int64_t(max)) + ", got " + general(x));
    return size_t(x);
  }
  static double parse_number(std::string_view tok, const std::string& file, int line, const char* what) {
    const std::string t(tok);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(v))
      throw photometric_error(at_line(file, line) + what + ": not a number: '" + printable_excerpt(tok) + "'");
    return v;
  }
};

std::string trim(std::string_view s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string_view::npos) return "";
  return std::string(s.substr(a, s.find_last_not_of(" \t") + 1 - a));
}

// Angles strictly ascending within [lo, hi]; lines[i] is where angle i was read.
void check_angles(const std::vector<double>& a, const std::vector<int>& lines, double lo, double hi,
                  const std::string& file, const char* what) {
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] < lo || a[i] > hi)
      throw photometric_error(at_line(file, lines[i]) + what + " must lie in [" + fixed(lo, 0) + ", " +
                              fixed(hi, 0) + "], got " + general(a[i]));
    if (i > 0 && !(a[i] > a[i - 1]))
      throw photometric_error(at_line(file, lines[i]) + what + " must ascend: " + fixed(a[i], 4) +
                              " after " + fixed(a[i - 1], 4));
  }
}

bool near(double a, double b) { return std::abs(a - b) < 1e-6; }

// The symmetry an IES file's horizontal angles declare (LM-63-2002 section on horizontal angles).
c_symmetry ies_symmetry(const std::vector<double>& h, const std::string& file, int line) {
  if (h.size() == 1) {
    if (!near(h[0], 0.0))
      throw photometric_error(at_line(file, line) + "horizontal angles: a single plane must be 0, got " + fixed(h[0], 4));
    return c_symmetry::rotational;
  }
  if (near(h.front(), 0.0)) {
    if (near(h.back(), 90.0)) return c_symmetry::quadrant;
    if (near(h.back(), 180.0)) return c_symmetry::bilateral_c0;
    if (h.back() > 180.0) return c_symmetry::none;
  } else if (near(h.front(), 90.0) && near(h.back(), 270.0)) {
    return c_symmetry::bilateral_c90;
  }
  throw photometric_error(at_line(file, line) + "horizontal angles " + fixed(h.front(), 4) + " ... " +
                          fixed(h.back(), 4) +
                          " are no symmetry LM-63 defines (0; 0-90; 0-180; 90-270; 0 to more than 180)");
}

}  // namespace

const char* to_string(c_symmetry s) {
  switch (s) {
    case c_symmetry::none: return "none";
    case c_symmetry::rotational: return "rotational";
    case c_symmetry::quadrant: return "quadrant (C0-C90)";
    case c_symmetry::bilateral_c0: return "bilateral about C0-C180";
    case c_symmetry::bilateral_c90: return "bilateral about C90-C270";
  }
  return "?";
}

photometric_table read_ies(const std::string& text, const std::string& file) {
  photometric_table t;
  // The keyword lines up to TILT=; the numbers follow it.
  line_cursor header(text);
  std::string_view kw;
  bool found = false;
  while (header.next(kw)) {
    if (kw.substr(0, 5) == "TILT=" || kw.substr(0, 6) == "TILT =") {
      found = true;
      break;
    }
    if (kw.substr(0, 11) == "[LUMINAIRE]") t.luminaire = trim(kw.substr(11));
    if (kw.substr(0, 6) == "[TEST]") t.test = trim(kw.substr(6));
  }
  if (!found) throw photometric_error(file + ": no TILT= line (not an IES LM-63 file)");
  const int tilt_line = header.line_number();
  const std::string tilt = trim(kw.substr(kw.find('=') + 1));
  if (tilt != "NONE" && tilt != "INCLUDE")
    throw photometric_error(at_line(file, tilt_line) + "TILT=" + printable_excerpt(tilt) +
                            ": a separate tilt file is not supported (TILT=NONE or TILT=INCLUDE are)");
  // The numbers: the rest of the text after the TILT line, line numbers going on from it.
  number_stream n(std::string_view(text), file, tilt_line);
  for (int k = 0; k < tilt_line; ++k) n.lines.next(n.rest);
  n.rest = {};

  // TILT=INCLUDE: geometry, N, N angles, N factors. The table is photometered at tilt 0.
  double tilt_factor = 1.0;
  if (tilt == "INCLUDE") {
    n.next("the lamp-to-luminaire geometry");
    const size_t nt = n.count("the number of tilt angles", 1000);
    std::vector<double> a, f;
    std::vector<int> al;
    for (size_t k = 0; k < nt; ++k) al.push_back(n.line()), a.push_back(n.next("the tilt angles"));
    check_angles(a, al, -90.0, 180.0, file, "tilt angles");
    for (size_t k = 0; k < nt; ++k) {
      const int fl = n.line();
      f.push_back(n.next("the tilt multiplying factors"));
      if (f.back() < 0.0)
        throw photometric_error(at_line(file, fl) + "tilt multiplying factors must be >= 0, got " + general(f.back()));
    }
    if (!(a.front() <= 0.0 && a.back() >= 0.0))
      throw photometric_error(at_line(file, al.front()) + "tilt angles must cover 0 (the tilt the table was measured at)");
    size_t k = 0;
    while (k + 1 < nt && a[k + 1] < 0.0) ++k;
    tilt_factor = nt == 1 ? f[0] : f[k] + (f[k + 1] - f[k]) * (0.0 - a[k]) / (a[k + 1] - a[k]);
  }

  n.next("the number of lamps");
  const int lumens_line = n.line();
  t.lamp_flux_lm = n.next("lumens per lamp");
  t.absolute = t.lamp_flux_lm == -1.0;
  if (!t.absolute && !(t.lamp_flux_lm > 0.0))
    throw photometric_error(at_line(file, lumens_line) + "lumens per lamp must be > 0 or -1 (absolute photometry)");
  const int mult_line = n.line();
  const double multiplier = n.next("the candela multiplier");
  if (!(multiplier > 0.0)) throw photometric_error(at_line(file, mult_line) + "the candela multiplier must be > 0");
  const size_t nv = n.count("the number of vertical angles", 1e5);
  const size_t nh = n.count("the number of horizontal angles", 1e5);
  if (double(nv) * double(nh) > 1e8)
    throw photometric_error(at_line(file, mult_line) + "more than 1e8 candela values");
  const int type_line = n.line();
  const double type = n.next("the photometric type");
  if (type != 1.0)
    throw photometric_error(at_line(file, type_line) + "photometric type " + fixed(type, 0) +
                            (type == 2.0 ? " (type B)" : type == 3.0 ? " (type A)" : "") +
                            " is not supported: only type C (1)");
  const int units_line = n.line();
  const double units = n.next("the units type");
  if (units != 1.0 && units != 2.0)
    throw photometric_error(at_line(file, units_line) + "units type must be 1 (feet) or 2 (metres), got " + fixed(units, 3));
  const double to_mm = units == 1.0 ? 304.8 : 1000.0;
  const int width_line = n.line();
  const double w = n.next("the width") * to_mm, l = n.next("the length") * to_mm;
  n.next("the height");
  char desc[160];
  std::snprintf(desc, sizeof desc, "width %g mm, length %g mm (line %d)", w, l, width_line);
  t.opening.description = desc;
  t.opening.line = width_line;
  if (w < 0.0 && l < 0.0 && near(w, l)) t.opening = {luminous_opening::disc, -w, -l, desc, width_line};
  else if (w > 0.0 && l > 0.0) t.opening = {luminous_opening::rect, w, l, desc, width_line};
  else if (w < 0.0 || l < 0.0) t.opening = {luminous_opening::other, w, l, desc, width_line};
  const int ballast_line = n.line();
  const double ballast = n.next("the ballast factor");
  if (!(ballast > 0.0)) throw photometric_error(at_line(file, ballast_line) + "the ballast factor must be > 0");
  n.next("the ballast-lamp factor");
  n.next("the input watts");

  std::vector<int> vl, hl;
  for (size_t k = 0; k < nv; ++k) vl.push_back(n.line()), t.gamma_deg.push_back(n.next("the vertical angles"));
  check_angles(t.gamma_deg, vl, 0.0, 180.0, file, "vertical angles (type C)");
  for (size_t k = 0; k < nh; ++k) hl.push_back(n.line()), t.c_deg.push_back(n.next("the horizontal angles"));
  check_angles(t.c_deg, hl, 0.0, 360.0, file, "horizontal angles");
  t.symmetry = ies_symmetry(t.c_deg, file, hl.front());
  for (size_t k = 0; k < nv * nh; ++k) {
    const int line = n.line();
    const double v = n.next("the candela values");
    if (v < 0.0) throw photometric_error(at_line(file, line) + "candela values must be >= 0, got " + general(v));
    const double cd = v * multiplier * ballast * tilt_factor;
    if (!std::isfinite(cd))
      throw photometric_error(at_line(file, line) + "candela value " + general(v) + " x multiplier " +
                              general(multiplier) + " x ballast factor " + general(ballast) +
                              " is beyond double precision");
    t.candela.push_back(cd);
  }
  if (!n.at_end())
    throw photometric_error(at_line(file, n.line()) + "numbers after the " + std::to_string(nv * nh) +
                            " candela values (" + std::to_string(nv) + " vertical x " + std::to_string(nh) +
                            " horizontal angles)");
  return t;
}

photometric_table read_ldt(const std::string& text, const std::string& file) {
  line_cursor lines(text);
  int k = 0;  // the line last taken
  std::string_view pending;  // a line looked at but not taken (blank dimension lines)
  bool has_pending = false;
  const auto take = [&](const char* what) -> std::string_view {
    std::string_view l;
    if (has_pending) {
      has_pending = false;
      l = pending;
    } else if (!lines.next(l)) {
      throw photometric_error(at_line(file, k) + "ends before " + what);
    }
    k = lines.line_number();
    return l;
  };
  // One number a line; a decimal comma (common in European files) reads as a point.
  const auto number = [&](const char* what) {
    std::string s = trim(take(what));
    if (s.find('.') == std::string::npos) std::replace(s.begin(), s.end(), ',', '.');
    return number_stream::parse_number(s, file, k, what);
  };
  const auto dimension = [&](const char* what) {  // blank dimension lines mean 0
    if (!has_pending && lines.next(pending)) has_pending = true;
    if (has_pending && trim(pending).empty()) return take(what), 0.0;
    return number(what);
  };
  const auto integer = [&](const char* what, double lo, double hi) {
    const double x = number(what);
    if (!(x >= lo && x <= hi && x == std::floor(x)))
      throw photometric_error(at_line(file, k) + what + " must be an integer from " + fixed(lo, 0) +
                              " to " + fixed(hi, 0) + ", got " + general(x));
    return size_t(x);
  };
  photometric_table t;
  take("the company");
  number("the type indicator");
  const int sym_line = int(k + 1);
  const size_t isym = integer("the symmetry indicator Isym", 0, 4);
  const int mc_line = int(k + 1);
  const size_t mc = integer("Mc (the number of C-planes)", 1, 1e5);
  number("Dc");
  const size_t ng = integer("Ng (the number of gamma angles)", 1, 1e5);
  number("Dg");
  if (double(mc) * double(ng) > 1e8) throw photometric_error(at_line(file, mc_line) + "more than 1e8 intensities");
  if ((isym == 2 && mc % 2 != 0) || ((isym == 3 || isym == 4) && mc % 4 != 0))
    throw photometric_error(at_line(file, mc_line) + "Mc = " + std::to_string(mc) + " does not suit symmetry " +
                            std::to_string(isym) + " (needs a multiple of " + (isym == 2 ? "2" : "4") + ")");
  t.test = std::string(take("the measurement report"));
  t.luminaire = std::string(take("the luminaire name"));
  for (int i = 10; i <= 12; ++i) take("the luminaire data");
  for (int i = 13; i <= 15; ++i) dimension("the luminaire dimensions");
  const int dim_line = int(k + 1);
  const double len = dimension("the length/diameter of the luminous area");
  const double wid = dimension("the width of the luminous area");
  for (int i = 18; i <= 21; ++i) dimension("the heights of the luminous area");
  char desc[160];
  std::snprintf(desc, sizeof desc, "luminous area length %g mm, width %g mm (line %d)", len, wid, dim_line);
  t.opening.description = desc;
  t.opening.line = dim_line;
  if (len > 0.0 && wid == 0.0) t.opening = {luminous_opening::disc, len, len, desc, dim_line};
  else if (len > 0.0 && wid > 0.0) t.opening = {luminous_opening::rect, wid, len, desc, dim_line};
  else if (len < 0.0 || wid < 0.0) t.opening = {luminous_opening::other, wid, len, desc, dim_line};
  t.downward_percent = number("the downward flux fraction");
  t.lor_percent = number("the light output ratio");
  const double factor = number("the conversion factor");
  if (!(factor > 0.0)) throw photometric_error(at_line(file, k) + "the conversion factor must be > 0");
  number("the tilt");
  const size_t sets = integer("the number of lamp sets", 1, 20);
  double flux = 0.0;
  for (size_t s = 0; s < sets; ++s) {
    const double lamps = number("the number of lamps");
    if (s == 0) t.absolute = lamps < 0.0;
    take("the lamp type");
    const double f = number("the lamp flux");
    // A negative lamp count marks absolute photometry; a negative flux is no lamp at all.
    if (f < 0.0) throw photometric_error(at_line(file, k) + "the lamp flux must be >= 0, got " + general(f));
    flux += f;
    for (int i = 0; i < 3; ++i) take("the lamp data");
  }
  if (!(flux > 0.0)) throw photometric_error(at_line(file, k) + "the total lamp flux must be > 0");
  t.lamp_flux_lm = flux;
  for (int i = 0; i < 10; ++i) take("the direct ratios");
  std::vector<double> c;
  std::vector<int> cl, gl;
  for (size_t i = 0; i < mc; ++i) c.push_back(number("the C angles")), cl.push_back(k);
  for (size_t i = 0; i < ng; ++i) t.gamma_deg.push_back(number("the gamma angles")), gl.push_back(k);
  check_angles(t.gamma_deg, gl, 0.0, 180.0, file, "gamma angles");
  if (isym != 1) {
    check_angles(c, cl, 0.0, 360.0, file, "C angles");
    if (!near(c[0], 0.0)) throw photometric_error(at_line(file, cl[0]) + "the C angles must start at 0");
  }
  // The stored planes (Mc1 ... Mc2 of the standard, 0-based here) and the angle that must close them.
  size_t first = 0, planes = mc;
  double must = -1.0;
  switch (isym) {
    case 1: planes = 1; break;
    case 2: planes = mc / 2 + 1, must = 180.0; break;
    case 3: first = 3 * mc / 4, planes = mc / 2 + 1, must = 270.0; break;
    case 4: planes = mc / 4 + 1, must = 90.0; break;
  }
  if (must >= 0.0) {
    const size_t at = isym == 3 ? first : planes - 1;
    if (!near(c[at], must))
      throw photometric_error(at_line(file, cl[at]) + "C angle " + std::to_string(at + 1) + " must be " +
                              fixed(must, 0) + " for symmetry " + std::to_string(isym) + ", got " + fixed(c[at], 4));
  }
  std::vector<std::vector<double>> stored(planes);
  for (auto& p : stored)
    for (size_t g = 0; g < ng; ++g) {
      const double v = number("the intensities");
      if (v < 0.0) throw photometric_error(at_line(file, k) + "intensities must be >= 0, got " + general(v));
      const double cd = v * flux / 1000.0 * factor;
      if (!std::isfinite(cd))
        throw photometric_error(at_line(file, k) + "intensity " + general(v) + " cd/klm x lamp flux " + general(flux) +
                                " lm x conversion factor " + general(factor) + " is beyond double precision");
      p.push_back(cd);
    }
  for (std::string_view rest; has_pending || lines.next(rest);) {
    if (has_pending) rest = pending, has_pending = false;
    if (!trim(rest).empty())
      throw photometric_error(at_line(file, lines.line_number()) + "lines after the " + std::to_string(planes * ng) +
                              " intensities (" + std::to_string(planes) + " C-planes x " + std::to_string(ng) +
                              " gamma angles for symmetry " + std::to_string(isym) + ")");
  }
  switch (isym) {
    case 0: t.symmetry = c_symmetry::none, t.c_deg = c; break;
    case 1: t.symmetry = c_symmetry::rotational, t.c_deg = {0.0}; break;
    case 2: t.symmetry = c_symmetry::bilateral_c0, t.c_deg.assign(c.begin(), c.begin() + long(planes)); break;
    case 4: t.symmetry = c_symmetry::quadrant, t.c_deg.assign(c.begin(), c.begin() + long(planes)); break;
    case 3: {
      // Planes C270 ... C360-Dc, C0 ... C90 mirror (I(C) = I(180 - C)) onto C270 ... C90: held
      // as the ascending planes 90 ... 270 of that mirror image.
      t.symmetry = c_symmetry::bilateral_c90;
      std::vector<std::vector<double>> rev;
      for (size_t p = planes; p-- > 0;) {
        double a = 180.0 - c[(first + p) % mc];
        if (a < 0.0) a += 360.0;
        t.c_deg.push_back(a);
        rev.push_back(stored[p]);
      }
      stored = std::move(rev);
      if (!near(t.c_deg.front(), 90.0) || !near(t.c_deg.back(), 270.0))
        throw photometric_error(at_line(file, sym_line) + "symmetry 3: the stored planes do not run C270 ... C90");
      break;
    }
  }
  for (const auto& p : stored) t.candela.insert(t.candela.end(), p.begin(), p.end());
  return t;
}

photometric_table read_photometric(const std::string& text, const std::string& file) {
  std::string ext = file.size() >= 4 ? file.substr(file.size() - 4) : "";
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return ext == ".ldt" ? read_ldt(text, file) : read_ies(text, file);
}

photometric_table expand_symmetry(const photometric_table& t) {
  check_shape(t);
  const size_t ng = t.gamma_deg.size();
  // fold(C): the stored angle whose plane a direction at C shows.
  const auto fold = [&](double c) {
    switch (t.symmetry) {
      case c_symmetry::none: return c >= t.c_deg.back() ? (c == 360.0 && t.c_deg.back() < 360.0 ? 0.0 : c) : c;
      case c_symmetry::rotational: return 0.0;
      case c_symmetry::quadrant: {
        double a = std::fmod(c, 180.0);
        if (c == 360.0) a = 0.0;
        return a > 90.0 ? 180.0 - a : a;
      }
      case c_symmetry::bilateral_c0: return c > 180.0 ? 360.0 - c : c;
      case c_symmetry::bilateral_c90: {
        if (c >= 90.0 && c <= 270.0) return c;
        double a = 180.0 - c;
        return a < 0.0 ? a + 360.0 : a;
      }
    }
    return c;
  };
  // Every angle in [0, 360] that folds onto a stored plane, plus 0 and 360.
  std::vector<double> nodes = {0.0, 360.0};
  for (double a : t.c_deg) {
    switch (t.symmetry) {
      case c_symmetry::none: nodes.push_back(a); break;
      case c_symmetry::rotational: break;
      case c_symmetry::quadrant: nodes.insert(nodes.end(), {a, 180.0 - a, 180.0 + a, 360.0 - a}); break;
      case c_symmetry::bilateral_c0: nodes.insert(nodes.end(), {a, 360.0 - a}); break;
      case c_symmetry::bilateral_c90: nodes.insert(nodes.end(), {a, a <= 180.0 ? 180.0 - a : 540.0 - a}); break;
    }
  }
  std::sort(nodes.begin(), nodes.end());
  std::vector<double> c;
  for (double x : nodes)
    if (c.empty() || x - c.back() > 1e-9) c.push_back(x);
  photometric_table out = t;
  out.symmetry = c_symmetry::none;
  out.c_deg = c;
  out.candela.clear();
  // Each node's plane: the stored planes interpolated at the folded angle (a stored angle, or
  // for `none` the wrap between the last plane and C0 = 360).
  const std::vector<double>& s = t.c_deg;
  for (double x : c) {
    const double f = fold(x);
    // The last stored plane at or before f (the first when none is): a binary search, as
    // a file may hold 100,000 planes.
    const size_t above = size_t(std::upper_bound(s.begin(), s.end(), f + 1e-9) - s.begin());
    const size_t i = above == 0 ? 0 : above - 1;
    const double c0 = s[i];
    const bool wrap = i + 1 == s.size();  // beyond the last stored plane (only `none` gets here)
    const double c1 = wrap ? 360.0 : s[i + 1];
    const size_t j = wrap ? 0 : i + 1;
    const double a = c1 > c0 && f > c0 + 1e-9 ? (f - c0) / (c1 - c0) : 0.0;
    for (size_t g = 0; g < ng; ++g) out.candela.push_back((1.0 - a) * t.at(i, g) + a * t.at(j, g));
  }
  return out;
}

}  // namespace lg
