#include "cli/progress_bar.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace lg {

int terminal_columns() {
  int columns = 0;
  winsize ws{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0)
    columns = ws.ws_col;
  else if (const char* env = std::getenv("COLUMNS")) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (end != env && *end == '\0' && n > 0) columns = int(std::min(n, 10'000L));
  }
  if (columns == 0) columns = 80;
  return std::max(columns, 20);
}

int display_width(const std::string& s) {
  int n = 0;
  for (const char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

std::string wrapped(const std::vector<std::string>& tokens, int width, const std::string& indent,
                    const std::string& indent_rest) {
  std::string out, line = indent;
  bool empty = true;
  for (const std::string& t : tokens) {
    if (!empty && display_width(line) + 1 + display_width(t) > width) {
      out += line + "\n";
      line = indent_rest;
      empty = true;
    }
    line += (empty ? "" : " ") + t;
    empty = false;
  }
  return out + line + "\n";
}

std::vector<std::string> words(const std::string& text) {
  std::vector<std::string> w;
  size_t i = 0;
  while (i < text.size()) {
    const size_t j = std::min(text.find(' ', i), text.size());
    if (j > i) w.push_back(text.substr(i, j - i));
    i = j + 1;
  }
  return w;
}

void print_wrapped(FILE* f, const std::vector<std::string>& tokens, int width,
                   const std::string& indent, const std::string& indent_rest) {
  std::fputs(wrapped(tokens, width, indent, indent_rest).c_str(), f);
}

void print_wrapped_text(FILE* f, const std::string& text, int width, const std::string& indent,
                        const std::string& indent_rest) {
  print_wrapped(f, words(text), width, indent, indent_rest);
}

void print_fitted_table(FILE* f, const std::vector<std::vector<std::string>>& rows, int width) {
  if (rows.empty()) return;
  const size_t ncol = rows[0].size();
  std::vector<int> w(ncol, 0);
  for (const auto& r : rows)
    for (size_t c = 0; c < ncol && c < r.size(); ++c) w[c] = std::max(w[c], display_width(r[c]));
  int widest = 0;
  for (size_t c = 1; c < ncol; ++c) widest = std::max(widest, w[c]);
  // Column 0 leaves room for the widest other column, but keeps 8 characters of the id.
  const int key_w = std::max(std::min(w[0], width - 3 - widest), std::min(w[0], 8));
  const auto pad = [](const std::string& s, int n, bool left) {
    const std::string fill(size_t(std::max(0, n - display_width(s))), ' ');
    return left ? s + fill : fill + s;
  };
  const auto key = [&](const std::string& s) {
    if (display_width(s) <= key_w) return pad(s, key_w, true);
    std::string cut;  // whole code points only
    int n = 0;
    for (size_t i = 0; i < s.size(); ++i) {
      const bool lead = (static_cast<unsigned char>(s[i]) & 0xC0) != 0x80;
      if (lead && ++n > key_w - 1) break;
      cut += s[i];
    }
    return cut + "~";
  };
  size_t first = 1;
  do {
    size_t last = first;  // one past the block's last column; at least one column a block
    int used = 2 + key_w;
    while (last < ncol && (last == first || used + 1 + w[last] <= width)) used += 1 + w[last++];
    for (const auto& r : rows) {
      std::string line = "  ";
      line += key(r.empty() ? "" : r[0]);
      for (size_t c = first; c < last; ++c) {
        line += ' ';  // appended apart: GCC 12 warns (-Wrestrict) on " " + string here
        line += pad(c < r.size() ? r[c] : "", w[c], false);
      }
      while (!line.empty() && line.back() == ' ') line.pop_back();
      std::fprintf(f, "%s\n", line.c_str());
    }
    first = last;
  } while (first < ncol);
}

progress_bar::progress_bar(bool enabled, const char* unit)
    : enabled_(enabled && ::isatty(STDERR_FILENO)),
      unit_(unit),
      start_(std::chrono::steady_clock::now()) {}

namespace {
std::string duration_text(double s) {
  char b[48];
  if (s < 59.5)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%d min %02d s", int(s) / 60, int(s) % 60);
  else
    std::snprintf(b, sizeof b, "%d h %02d min", int(s) / 3600, int(s) / 60 % 60);
  return b;
}
}  // namespace

void progress_bar::update(double fraction, int done, int total) {
  if (!enabled_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed < 1.0 && !drawn_) return;
  const double f = std::clamp(fraction, 0.0, 1.0);
  // Fixed widths for the count and the time left: the bar keeps its length through the run.
  char count[64];
  if (total > 0) {
    const int digits = int(std::to_string(total).size());
    std::snprintf(count, sizeof count, "%*d/%d %s", digits, done, total, unit_);
  } else {
    std::snprintf(count, sizeof count, "%d %s", done, unit_);
  }
  const std::string left = (f > 0.0 ? duration_text(elapsed * (1.0 - f) / f) : "?") + " left";
  char tail[160];
  std::snprintf(tail, sizeof tail, " %5.1f%%  %s  %-15s", 100.0 * f, count, left.c_str());
  // One column short of the terminal: a line that fills it would wrap on the next '\r'.
  const int room = terminal_columns() - 1;
  const int bar_w = std::min(50, room - 4 - int(std::strlen(tail)));
  std::string line;
  if (bar_w >= 6) {
    const int filled = int(f * bar_w);
    line = "  [" + std::string(size_t(filled), '=') + std::string(size_t(bar_w - filled), ' ') +
           "]" + tail;
  } else {
    line = std::string(" ") + tail;
  }
  if (int(line.size()) > room) line.resize(size_t(room));
  // Padded to the full width: it covers what a longer line drawn before left.
  line.append(size_t(room - int(line.size())), ' ');
  std::fprintf(stderr, "\r%s", line.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void progress_bar::finish() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace lg
