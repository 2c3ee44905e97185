// Text input files (IES, EULUMDAT, text ray files) line by line, and file bytes quoted safely
// into messages.
//
// Lines end at "\r\n", "\n" or a lone "\r" (old Mac files; EULUMDAT's own DOS lines), so a
// file saved with any of them reads the same and line numbers count what an editor shows. A
// UTF-8 byte-order mark at the start of the file is skipped (editors on Windows add one).
// Nothing is copied: lines are views into the text, read one at a time.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace lg {

class line_cursor {
 public:
  explicit line_cursor(std::string_view text);
  // The next line (without its ending) into `line`; false at the end of the text.
  bool next(std::string_view& line);
  int line_number() const { return line_; }  // of the line last returned (1-based; 0 before)
  bool at_end() const { return pos_ >= text_.size(); }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 0;
};

// A file's bytes as they may appear in a message: printable ASCII and valid UTF-8 (other than
// control characters) as they are, every other byte as \xNN (so no terminal escape sequence,
// NUL or stray byte reaches a terminal or a log), and at most max_bytes of the input followed
// by "..." when longer.
std::string printable_excerpt(std::string_view bytes, size_t max_bytes = 40);

// The same for a whole message (it may span lines: '\n' and '\t' stay), with no length limit:
// what every command prints its errors and warnings through.
std::string terminal_safe(std::string_view message);

}  // namespace lg
