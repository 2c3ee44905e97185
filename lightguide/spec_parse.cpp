// parse_spec_text (lightguide/spec_node.h): JSON text to a json value, with errors a user can
// act on: syntax errors and out-of-range numbers with file, line, column and a caret, and keys
// given twice in one object (nlohmann would silently keep the last).
#include <cctype>
#include <map>
#include <sstream>

#include "lightguide/spec_node.h"

namespace lg {

namespace {

// "FILE:LINE:COLUMN: reason", the line (at most 100 characters around the column) and a caret
// under the column (Tungsten's habit). byte is 0-based.
std::string located_message(const std::string& text, const std::string& file, size_t byte,
                            const std::string& reason) {
  byte = std::min(byte, text.size());
  size_t line = 1, line_start = 0;
  for (size_t i = 0; i < byte; ++i)
    if (text[i] == '\n') ++line, line_start = i + 1;
  const size_t line_end = std::min(text.find('\n', line_start), text.size());
  const size_t column = byte - line_start + 1;
  size_t from = line_start, to = line_end;
  if (to - from > 100) {
    from = column - 1 >= 50 ? byte - 50 : line_start;
    to = std::min(line_end, from + 100);
  }
  std::ostringstream msg;
  msg << file << ":" << line << ":" << column << ": " << reason << "\n  "
      << text.substr(from, to - from) << "\n  " << std::string(byte - from, ' ') << "^";
  return msg.str();
}

// Where nlohmann's number overflow happened (its out_of_range error has no position): the
// first occurrence of the token that is a whole number token in the text.
size_t find_number_token(const std::string& text, const std::string& token) {
  const auto is_number_char = [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.' ||
           c == 'e' || c == 'E';
  };
  for (size_t at = text.find(token); at != std::string::npos; at = text.find(token, at + 1)) {
    const bool starts = at == 0 || !is_number_char(text[at - 1]);
    const bool ends = at + token.size() == text.size() || !is_number_char(text[at + token.size()]);
    if (starts && ends) return at;
  }
  return text.size();
}

// "line L, column C" of byte `at` (0-based).
std::string line_column(const std::string& text, size_t at) {
  size_t line = 1, start = 0;
  for (size_t i = 0; i < at && i < text.size(); ++i)
    if (text[i] == '\n') ++line, start = i + 1;
  return "line " + std::to_string(line) + ", column " + std::to_string(at - start + 1);
}

// nlohmann keeps the last of duplicate keys silently, so {"radius": 5, ..., "radius": 50} would
// run with 50 while the reader sees 5. A second pass over text already known to be valid JSON
// finds them: a stack of objects (keys seen, with their offsets) and arrays (element index).
void check_duplicate_keys(const std::string& text, const std::string& file) {
  struct frame {
    bool object;
    json::json_pointer at;
    std::map<std::string, size_t> keys;  // key -> byte offset of its first occurrence
    std::string key;                     // the current member's key
    size_t index = 0;                    // the current array element
  };
  std::vector<frame> stack;
  const auto child_pointer = [&] {
    if (stack.empty()) return json::json_pointer();
    const frame& f = stack.back();
    return f.object ? f.at / f.key : f.at / f.index;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '{' || c == '[') {
      stack.push_back({c == '{', child_pointer(), {}, {}, 0});
    } else if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
    } else if (c == ',' && !stack.empty() && !stack.back().object) {
      ++stack.back().index;
    } else if (c == '"') {
      size_t end = i + 1;
      while (end < text.size() && text[end] != '"') end += text[end] == '\\' ? 2 : 1;
      if (end >= text.size()) return;  // not JSON text after all: the parser has judged it
      const size_t after = text.find_first_not_of(" \t\r\n", end + 1);
      if (!stack.empty() && stack.back().object && after != std::string::npos && text[after] == ':') {
        // Escapes decoded, so that "a" and "\u0061" are the same key.
        const std::string token = text.substr(i, end + 1 - i);
        const std::string key =
            token.find('\\') == std::string::npos ? token.substr(1, token.size() - 2)
                                                   : json::parse(token).get<std::string>();
        frame& f = stack.back();
        f.key = key;
        const auto [it, fresh] = f.keys.emplace(key, i);
        if (!fresh)
          throw spec_error(located_message(
              text, file, i,
              "duplicate key \"" + key + "\" at " + (f.at / key).to_string() +
                  " (first at " + line_column(text, it->second) + ")"));
      }
      i = end;
    }
  }
}

}  // namespace

json parse_spec_text(const std::string& text, const std::string& file) {
  // A NUL byte means a binary file (nlohmann would read the text before it as the whole spec).
  if (const size_t nul = text.find('\0'); nul != std::string::npos)
    throw spec_error(located_message(text, file, nul, "a NUL byte: this is not a JSON text file"));
  try {
    json j = json::parse(text);
    check_duplicate_keys(text, file);
    return j;
  } catch (const spec_error&) {
    throw;
  } catch (const json::parse_error& e) {
    // nlohmann reports a byte offset (1-based, at or just past the problem).
    std::string what = e.what();
    const auto colon = what.find("error");
    std::string reason = what;
    if (auto p = what.find(": ", colon == std::string::npos ? 0 : colon); p != std::string::npos)
      reason = what.substr(p + 2);
    throw spec_error(
        located_message(text, file, e.byte > 0 ? e.byte - 1 : 0, "malformed JSON: " + reason));
  } catch (const json::out_of_range& e) {
    // 406: a number beyond the double range, e.g. 1e400 ("number overflow parsing '1e400'").
    const std::string what = e.what();
    const size_t open = what.find('\''), close = what.rfind('\'');
    if (e.id != 406 || open == std::string::npos || close <= open)
      throw spec_error(file + ": " + what);
    const std::string token = what.substr(open + 1, close - open - 1);
    throw spec_error(
        located_message(text, file, find_number_token(text, token),
                        "number out of range: " + token + " (numbers must be finite doubles)"));
  }
}

}  // namespace lg
