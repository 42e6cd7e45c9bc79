// Small string helpers shared by the parsers and writers: trimming, splitting, key=value,
// escaping for HTML and CSV, unsigned integers. Standard library only (the bottom layer).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tt::util {

// Without leading and trailing spaces, tabs, CR and LF.
std::string trim(std::string_view s);

// Fields between `sep`, like repeated std::getline: "" gives no field, "a|" gives {"a"}, "a||b"
// gives {"a", "", "b"}. With `trimFields`, each field is trimmed.
std::vector<std::string> split(std::string_view s, char sep, bool trimFields = false);

// A comma list (or `sep` list) without its empty items: "a,,b," gives {"a", "b"}.
std::vector<std::string> splitList(std::string_view s, char sep = ',');

// The items with `sep` between them: {"a", "b"} gives "a, b" with ", ".
std::string join(const std::vector<std::string>& items, std::string_view sep);

// Whitespace-separated words.
std::vector<std::string> words(std::string_view s);

// The first word and the trimmed rest: "row  A | b" gives {"row", "A | b"}.
std::pair<std::string, std::string> firstWord(std::string_view s);

// "key=value" split at the first '='; nullopt without '=' or with an empty key.
struct KeyValue {
  std::string key, value;
};
std::optional<KeyValue> splitKeyValue(std::string_view s);

// The non-blank lines of a text that do not start with '#', trimmed, with their 1-based numbers.
struct Line {
  int number = 0;
  std::string text;
};
std::vector<Line> contentLines(std::string_view text);

// & < > " ' as entities: safe in element text and in single- or double-quoted attributes.
std::string htmlEscape(std::string_view s);

// One CSV field (RFC 4180): quoted, with quotes doubled, when it holds a comma, a quote, CR or LF.
std::string csvField(std::string_view s);

// One number printed with a printf format for a double: formatted("%.2f", 1.5) gives "1.50".
std::string formatted(const char* format, double v);

// A decimal unsigned 64-bit number, digits only (no sign, no spaces); nullopt when out of range.
std::optional<uint64_t> parseUnsigned(std::string_view s);

}  // namespace tt::util
