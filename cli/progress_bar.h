// Terminal output of the command line: the width to fit, words and tables fitted to it, and a
// one-line progress bar on stderr (shown only on a terminal and only for runs over a second).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace lg {

// Columns to fit: the terminal's on stderr (TIOCGWINSZ), else $COLUMNS, else 80; at least 20.
int terminal_columns();

// Columns a UTF-8 string takes (one per code point: the output holds no wide characters).
int display_width(const std::string& s);

// The tokens (each kept whole) joined by spaces, as many to a line as fit in `width`, each line
// ending in '\n'; the first line starts with `indent`, later ones with `indent_rest`.
std::string wrapped(const std::vector<std::string>& tokens, int width,
                    const std::string& indent = "", const std::string& indent_rest = "    ");
// The words of a text (split at spaces).
std::vector<std::string> words(const std::string& text);
void print_wrapped(FILE* f, const std::vector<std::string>& tokens, int width,
                   const std::string& indent = "", const std::string& indent_rest = "    ");
void print_wrapped_text(FILE* f, const std::string& text, int width, const std::string& indent = "",
                        const std::string& indent_rest = "    ");

// Prints rows[0] (the header) and the rows below, indented by two spaces, each cell padded to
// its column's widest entry (column 0 left-aligned, the others right-aligned). Columns that do
// not fit in `width` beside column 0 go to a further block below, which repeats column 0; a
// column 0 entry too long to leave room for any other column is cut, ending in '~'.
void print_fitted_table(FILE* f, const std::vector<std::vector<std::string>>& rows, int width);

class progress_bar {
 public:
  progress_bar(bool enabled, const char* unit = "passes");
  // `fraction` in [0, 1]; `done` and `total` of `unit` (total 0: open-ended).
  void update(double fraction, int done, int total);
  void finish();

 private:
  bool enabled_;
  const char* unit_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace lg
