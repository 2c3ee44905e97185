// report.html of `lightguide run` and `lightguide compare` rendered in headless Chromium
// (Debian's chromium, installed by scripts/install-deps.sh): the screenshot must not be blank
// (many distinct colours: heatmaps and charts drew) and the page must log nothing to the
// console (the pages have no scripts; an error or a console message fails). The browser runs
// without a sandbox (root in a container), without GPU, with a fresh profile, its background
// networking off and every host name unresolvable, so it reaches nothing outside the machine.
// Chromium's own dbus/GPU warnings are ignored; any other ERROR line fails. A deliberately
// broken page checks that console errors are caught. Without chromium the test fails, unless
// LIGHTGUIDE_NO_BROWSER=1 is set (then it is skipped).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "tests/cli/cli_run.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string shell_output(const std::string& cmd, int* code = nullptr) {
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  if (code) *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

using lg::test::decode_png;
using lg::test::image;

// Lines of Chromium's log that are its own environment noise in a container, not the page's.
bool harmless(const std::string& line) {
  for (const char* s : {"dbus", "D-Bus", "gpu", "GPU", "vaapi", "sandbox", "viz", "egl", "gl_",
                        "angle", "ozone", "idle_linux", "fontconfig", "bus.cc", "zygote"})
    if (line.find(s) != std::string::npos) return true;
  return false;
}

struct render_result {
  image shot;
  std::vector<std::string> problems;  // console messages and unexplained errors
  std::string log;
};

render_result render(const fs::path& page, const fs::path& work) {
  const fs::path profile = work / "profile",
                 png = work / (page.parent_path().filename().string() + ".png");
  fs::remove_all(profile);
  fs::create_directories(profile);
  fs::remove(png);
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --no-first-run --no-default-browser-check"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --disable-extensions --disable-default-apps --no-pings --disable-domain-reliability"
      " --disable-breakpad --disable-client-side-phishing-detection"
      " --disable-features=Translate,OptimizationHints,MediaRouter,SpellCheck"
      " '--host-resolver-rules=MAP * ~NOTFOUND' --enable-logging=stderr --v=0"
      " --user-data-dir=" +
      profile.string() + " --window-size=1200,2000 --screenshot=" + png.string() + " file://" +
      fs::absolute(page).string() + " 2>&1";
  int code = 0;
  render_result r;
  r.log = shell_output("timeout 120 " + cmd, &code);
  fs::remove_all(profile);
  if (code != 0) r.problems.push_back("chromium exit code " + std::to_string(code));
  std::istringstream lines(r.log);
  for (std::string line; std::getline(lines, line);)
    if (line.find(":CONSOLE") != std::string::npos || line.find("net::ERR") != std::string::npos ||
        (line.find("ERROR:") != std::string::npos && !harmless(line)))
      r.problems.push_back(line);
  if (fs::exists(png))
    r.shot = decode_png(read_all(png));
  else
    r.problems.push_back("no screenshot written");
  return r;
}

// Not blank: many distinct colours and a fair share of non-white pixels.
void expect_not_blank(const image& im, const std::string& what) {
  ASSERT_GT(im.w * im.h, 0) << what;
  std::set<uint32_t> colours;
  size_t ink = 0;
  for (uint32_t p : im.rgba) {
    if (colours.size() < 100000) colours.insert(p);
    ink += (p >> 8) != 0xffffffu;
  }
  EXPECT_GT(colours.size(), 100u) << what << ": " << colours.size() << " distinct colours";
  EXPECT_GT(double(ink) / im.rgba.size(), 0.02) << what << ": share of non-white pixels";
}

bool have_chromium() {
  return shell_output("command -v chromium").find("chromium") != std::string::npos;
}

class report_browser : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* off = std::getenv("LIGHTGUIDE_NO_BROWSER");
    if (off && std::string(off) == "1") GTEST_SKIP() << "LIGHTGUIDE_NO_BROWSER=1";
    ASSERT_TRUE(have_chromium()) << "chromium is not installed: run scripts/install-deps.sh (or "
                                    "set LIGHTGUIDE_NO_BROWSER=1 to skip)";
  }
};

TEST_F(report_browser, run_and_compare_pages_render_without_errors) {
  const fs::path dir = lg::test::fresh_dir("browser", "pages");
  std::ifstream in(fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json");
  json j = json::parse(in);
  j["solver"] = {{"method", "forward"}, {"photons", 20000}};
  j["variants"] = {{{"name", "low"}, {"set", {{"/detectors/0/center", {0, 0, -50}}}}}};
  std::ofstream(dir / "spec.json") << j.dump(2);
  auto r = lg::test::run_lightguide("compare " + (dir / "spec.json").string() + " -o " +
                                    (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const fs::path& page : {dir / "out" / "base" / "report.html", dir / "out" / "report.html"}) {
    SCOPED_TRACE(page.string());
    const std::string html = read_all(page);
    for (const char* external : {"src=", "href=", "url(", "@import", "<script", "<link"})
      EXPECT_EQ(html.find(external), std::string::npos) << external;
    const render_result shot = render(page, dir);
    EXPECT_TRUE(shot.problems.empty()) << ::testing::PrintToString(shot.problems) << "\n"
                                       << shot.log;
    expect_not_blank(shot.shot, page.string());
  }
}

TEST_F(report_browser, console_errors_are_caught) {
  const fs::path dir = lg::test::fresh_dir("browser", "broken");
  fs::create_directories(dir / "broken");
  std::ofstream(dir / "broken" / "page.html")
      << "<!DOCTYPE html><html><body><p>broken</p><script>console.error('boom'); "
         "no_such_function();"
         "</script></body></html>";
  const render_result shot = render(dir / "broken" / "page.html", dir);
  EXPECT_GE(shot.problems.size(), 2u) << shot.log;
}

}  // namespace
