// The photometric and ray-file readers under damaged and hostile input (issue 31): line
// endings and byte-order marks, file bytes quoted safely in messages, values that overflow
// double arithmetic, a negative lamp flux, intensity scales that would make sampling endless,
// the TM-25 byte count that wrapped, and the time a table of many planes takes.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "core/math.h"
#include "core/memory_budget.h"
#include "core/photometric_distribution.h"
#include "core/photometric_file.h"
#include "core/ray_file.h"
#include "core/rng.h"
#include "core/text_lines.h"

namespace lg {
namespace {

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// A small quadrant-symmetric IES file (lines: 1 version, 2 TILT, 3 counts and opening, 4
// ballast, 5 gammas, 6 C, 7-8 candela).
std::string ies(const std::string& counts = "1 -1 1 3 2 1 2 0 0 0", const std::string& candela = "100 80 0\n90 70 0\n",
                const std::string& tilt = "TILT=NONE") {
  return "IESNA:LM-63-2002\n" + tilt + "\n" + counts + "\n1 1 0\n0 45 90\n0 90\n" + candela;
}

// A rotationally symmetric EULUMDAT file, one lamp set of `flux` lm.
std::string ldt(const std::string& flux = "1000") {
  std::string s;
  const auto line = [&](const std::string& l) { s += l + "\r\n"; };
  for (const char* l : {"company", "1", "1", "1", "0", "3", "0", "report", "name", "1", "f.ldt", "today"}) line(l);
  for (int k = 13; k <= 21; ++k) line("0");
  for (const char* l : {"100", "100", "1", "0", "1", "1", "LED"}) line(l);
  line(flux);
  for (const char* l : {"3000", "80", "10"}) line(l);
  for (int k = 0; k < 10; ++k) line("0");
  for (const char* l : {"0", "0", "45", "90", "100", "80", "0"}) line(l);
  return s;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  if (from.empty()) return s;
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

TEST(file_hardening, line_endings_and_byte_order_marks_read_alike) {
  const photometric_table lf = read_ies(ies(), "t.ies");
  for (const std::string& variant : {replaced(ies(), "\n", "\r"), replaced(ies(), "\n", "\r\n"), "\xEF\xBB\xBF" + ies()}) {
    const photometric_table t = read_ies(variant, "t.ies");
    EXPECT_EQ(t.candela, lf.candela);
    EXPECT_EQ(t.c_deg, lf.c_deg);
  }
  const photometric_table dos = read_ldt(ldt(), "t.ldt");
  for (const std::string& variant : {replaced(ldt(), "\r\n", "\r"), replaced(ldt(), "\r\n", "\n"), "\xEF\xBB\xBF" + ldt()}) {
    const photometric_table t = read_ldt(variant, "t.ldt");
    EXPECT_EQ(t.candela, dos.candela);
    EXPECT_EQ(t.gamma_deg, dos.gamma_deg);
  }
  // A text ray file with named columns, saved with old-Mac line ends or a byte-order mark.
  const std::string rays = "x y z dx dy dz flux\n0 0 0 0 0 1 1\n1 0 0 0 0 1 2\n";
  for (const std::string& variant : {replaced(rays, "\n", "\r"), "\xEF\xBB\xBF" + rays}) {
    const ray_set r = read_text_rays(variant, "r.txt");
    ASSERT_EQ(r.rays.size(), 2u);
    EXPECT_EQ(r.rays[1].flux, 2.0f);
    EXPECT_EQ(r.location(1), "line 3");
  }
  // Line numbers count every kind of line end.
  EXPECT_NE(error_of([&] { read_text_rays("x y z dx dy dz flux\r0 0 0 0 0 1 1\r\n0 0 0 0 0 0 1\r", "r.txt"); })
                .find("r.txt: line 3: direction (dx, dy, dz) is zero"),
            std::string::npos);
}

TEST(file_hardening, file_bytes_in_messages_are_escaped) {
  const std::string esc = "\x1b]0;owned\x07\x1b[31m";
  const std::string e1 = error_of([&] { read_text_rays("0 0 0 0 0 1 " + esc + "\n", "r.txt"); });
  EXPECT_EQ(e1.find('\x1b'), std::string::npos) << e1;
  EXPECT_NE(e1.find("\\x1B]0;owned\\x07\\x1B[31m"), std::string::npos) << e1;
  const std::string e2 = error_of([&] { read_ies(ies("1 -1 1 3 2 1 2 0 0 0", "100 80 0\n90 70 0\n", "TILT=" + esc), "t.ies"); });
  EXPECT_EQ(e2.find('\x1b'), std::string::npos) << e2;
  const std::string e3 = error_of([&] { read_ies(ies("1 -1 1 3 2 1 2 0 0 0", "100 80 0\n90 70 \x1b[2J\n"), "t.ies"); });
  EXPECT_EQ(e3.find('\x1b'), std::string::npos) << e3;
  EXPECT_NE(e3.find("t.ies:8: the candela values: not a number: '\\x1B[2J'"), std::string::npos) << e3;
  const std::string e4 = error_of([&] { read_text_rays(std::string("wave\0length x y\n", 17), "r.txt"); });
  EXPECT_NE(e4.find("unknown column name 'wave\\x00length'"), std::string::npos) << e4;
}

TEST(file_hardening, values_beyond_double_precision_are_errors_naming_the_line) {
  // Candela x multiplier overflows to infinity: an error, not an infinite intensity.
  const std::string big = error_of([&] { read_ies(ies("1 -1 1e300 3 2 1 2 0 0 0", "1e10 80 0\n90 70 0\n"), "t.ies"); });
  EXPECT_NE(big.find("t.ies:7: candela value 1e+10 x multiplier 1e+300"), std::string::npos) << big;
  // A negative tilt factor would make the candela negative.
  const std::string tilt = "TILT=INCLUDE\n1\n2\n0 90\n-1 1";
  EXPECT_NE(error_of([&] { read_ies(ies("1 -1 1 3 2 1 2 0 0 0", "100 80 0\n90 70 0\n", tilt), "t.ies"); })
                .find("tilt multiplying factors must be >= 0, got -1"),
            std::string::npos);
  // EULUMDAT: intensity x lamp flux x conversion factor.
  const std::string huge = error_of([&] {
    read_ldt(replaced(ldt("1e10"), "\r\n100\r\n80\r\n0\r\n", "\r\n1e305\r\n80\r\n0\r\n"), "t.ldt");
  });
  EXPECT_NE(huge.find("beyond double precision"), std::string::npos) << huge;
}

TEST(file_hardening, a_negative_eulumdat_lamp_flux_is_an_error) {
  EXPECT_EQ(error_of([&] { read_ldt(ldt(), "t.ldt"); }), "");
  // Two lamp sets adding to a positive total hid the negative one.
  std::string two = replaced(ldt(), "\r\n1\r\n1\r\nLED\r\n1000\r\n3000\r\n80\r\n10\r\n",
                             "\r\n2\r\n1\r\nLED\r\n1500\r\n3000\r\n80\r\n10\r\n1\r\nLED\r\n-500\r\n3000\r\n80\r\n10\r\n");
  ASSERT_NE(two, ldt());
  EXPECT_NE(error_of([&] { read_ldt(two, "t.ldt"); }).find("t.ldt:35: the lamp flux must be >= 0, got -500"), std::string::npos)
      << error_of([&] { read_ldt(two, "t.ldt"); });
}

TEST(file_hardening, an_infinite_intensity_scale_is_refused_not_sampled_forever) {
  // Tiny candela scaled to 1e12 lm: the scale overflows.
  const photometric_table tiny = read_ies(ies("1 -1 1 3 2 1 2 0 0 0", "1e-300 1e-300 1e-300\n1e-300 1e-300 1e-300\n"), "t.ies");
  const double own = photometric_distribution(tiny).flux_lm();
  ASSERT_GT(own, 0.0);
  EXPECT_THROW(photometric_distribution(tiny, 1e12 / own), std::invalid_argument);
  EXPECT_THROW(photometric_distribution(tiny, HUGE_VAL), std::invalid_argument);
  // Candela that overflow when scaled.
  const photometric_table t = read_ies(ies("1 -1 1 3 2 1 2 0 0 0", "1e300 80 0\n90 70 0\n"), "t.ies");
  EXPECT_THROW(photometric_distribution(t, 1e10), std::invalid_argument);
  // A finite table samples in bounded time, including a last cell without flux.
  const photometric_distribution d(read_ies(ies(), "t.ies"));
  pcg32 rng(1, 2);
  for (int i = 0; i < 10000; ++i) {
    const auto a = d.sample(rng);
    ASSERT_TRUE(std::isfinite(a.c_rad) && std::isfinite(a.gamma_rad));
    ASSERT_LE(a.gamma_rad, 0.5 * pi + 1e-12);  // no light beyond the last lit angle
  }
}

TEST(file_hardening, tm25_byte_count_does_not_wrap) {
  std::string b(36288 + 64, '\0');
  std::memcpy(&b[0], "TM25", 4);
  const int32_t version = 2013;
  std::memcpy(&b[4], &version, 4);
  const uint64_t n = 0x4000000000000001ull;  // x 28 bytes wraps past 2^64 to a small number
  std::memcpy(&b[20], &n, 8);
  const int32_t one = 1;
  for (int f : {0, 1, 4}) std::memcpy(&b[256 + 4 * size_t(f)], &one, 4);
  const std::string e = error_of([&] { read_tm25_rays(b, "r.tm25ray"); });
  EXPECT_NE(e.find("4611686018427387905 rays of 28 bytes from byte 36288 need about 1.29e+20 bytes"), std::string::npos) << e;
}

TEST(file_hardening, many_planes_expand_in_linear_time) {
  // 100,000 C-planes (no symmetry) x 2 gamma angles: expanding the symmetry searched every
  // plane for every plane (1e10 steps, tens of seconds).
  std::string t = "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 100000 1 2 0 0 0\n1 1 0\n0 90\n";
  for (int i = 0; i < 100000; ++i) t += std::to_string(i * 0.0036) + "\n";
  for (int i = 0; i < 100000; ++i) t += "1 1\n";
  const auto start = std::chrono::steady_clock::now();
  const photometric_distribution d(read_ies(t, "many.ies"));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NEAR(d.flux_lm(), 2.0 * pi, 1e-6);
  EXPECT_LT(s, 5.0);
}

TEST(file_hardening, helpers) {
  line_cursor c("\xEF\xBB\xBF" "a\r\nb\rc\n\nd");
  std::string_view l;
  std::vector<std::string> got;
  while (c.next(l)) got.emplace_back(l);
  EXPECT_EQ(got, (std::vector<std::string>{"a", "b", "c", "", "d"}));
  EXPECT_EQ(c.line_number(), 5);
  EXPECT_EQ(printable_excerpt("ok \xC3\xA9\x1b\xC2\x9B\xFF"), "ok \xC3\xA9\\x1B\\xC2\\x9B\\xFF");
  EXPECT_EQ(printable_excerpt(std::string(50, 'a'), 40), std::string(40, 'a') + "...");
  EXPECT_EQ(terminal_safe("a\nb\x1b[0m\t\xE2\x80\xAE"), "a\nb\\x1B[0m\t\\xE2\\x80\\xAE");
  memory_budget b(100);
  b.reserve(60, "x");
  EXPECT_TRUE(b.fits(40));
  EXPECT_FALSE(b.fits(41));
  EXPECT_NE(error_of([&] { b.reserve(50, "the rays"); })
                .find("the rays need 50 bytes of memory besides the 60 bytes the spec takes already, beyond "
                      "lightguide's memory budget of 100 bytes"),
            std::string::npos);
  const photometric_table q = read_ies(ies(), "t.ies");
  EXPECT_GE(photometric_distribution::memory_bytes(q), 8 * photometric_distribution(q).table().candela.size());
}

}  // namespace
}  // namespace lg
