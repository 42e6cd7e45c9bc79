#include "util/strings.h"

#include <algorithm>
#include <charconv>
#include <cstdio>

namespace tt::util {

namespace {
constexpr std::string_view kSpace = " \t\r\n";
}

std::string trim(std::string_view s) {
  const size_t a = s.find_first_not_of(kSpace);
  if (a == std::string_view::npos) return "";
  return std::string(s.substr(a, s.find_last_not_of(kSpace) - a + 1));
}

std::vector<std::string> split(std::string_view s, char sep, bool trimFields) {
  std::vector<std::string> out;
  size_t at = 0;
  while (at < s.size()) {
    const size_t end = std::min(s.find(sep, at), s.size());
    const std::string_view field = s.substr(at, end - at);
    out.push_back(trimFields ? trim(field) : std::string(field));
    at = end + 1;
  }
  return out;
}

std::vector<std::string> splitList(std::string_view s, char sep) {
  std::vector<std::string> out;
  for (std::string& item : split(s, sep))
    if (!item.empty()) out.push_back(std::move(item));
  return out;
}

std::string join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) out += sep;
    out += items[i];
  }
  return out;
}

std::vector<std::string> words(std::string_view s) {
  std::vector<std::string> out;
  size_t at = s.find_first_not_of(kSpace);
  while (at != std::string_view::npos) {
    const size_t end = std::min(s.find_first_of(kSpace, at), s.size());
    out.emplace_back(s.substr(at, end - at));
    at = s.find_first_not_of(kSpace, end);
  }
  return out;
}

std::pair<std::string, std::string> firstWord(std::string_view s) {
  const std::string t = trim(s);
  const size_t sp = t.find_first_of(kSpace);
  if (sp == std::string::npos) return {t, ""};
  return {t.substr(0, sp), trim(std::string_view(t).substr(sp))};
}

std::optional<KeyValue> splitKeyValue(std::string_view s) {
  const size_t eq = s.find('=');
  if (eq == std::string_view::npos || eq == 0) return std::nullopt;
  return KeyValue{std::string(s.substr(0, eq)), std::string(s.substr(eq + 1))};
}

std::vector<Line> contentLines(std::string_view text) {
  std::vector<Line> out;
  int number = 0;
  for (const std::string& raw : split(text, '\n')) {
    ++number;
    std::string t = trim(raw);
    if (!t.empty() && t[0] != '#') out.push_back({number, std::move(t)});
  }
  return out;
}

std::string htmlEscape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string csvField(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::optional<uint64_t> parseUnsigned(std::string_view s) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string_view::npos) return std::nullopt;
  uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

std::string formatted(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

}  // namespace tt::util
