#include "analysis/html_text.h"

#include <cmath>
#include <cstdio>

namespace lg {

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

std::string html_number(double v, const char* format) {
  if (!std::isfinite(v)) return "&ndash;";
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::string html_page_head(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
         html_escape(title) +
         "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:90em}"
         "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px "
         "8px;text-align:right;white-space:nowrap}"
         "th:first-child,td:first-child{text-align:left}figure{display:inline-block;margin:1em;"
         "vertical-align:top}.row{display:flex;flex-wrap:nowrap;overflow-x:auto}"
         "pre{background:#f4f4f4;padding:1em;max-height:30em;overflow:auto}.fail{color:#b00}"
         "</style></head><body>\n";
}

}  // namespace lg
