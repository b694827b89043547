#pragma once
// Small helpers for the CSV-like point files (TRACKS.csv, XMALab, DLTdv, DeepLabCut): lines with
// their 1-based numbers, comma splitting, and number parsing that accepts NaN spellings.
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace scincus::tracking {

inline std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t' || text.front() == '"'))
    text.remove_prefix(1);
  while (!text.empty() &&
         (text.back() == ' ' || text.back() == '\t' || text.back() == '\r' || text.back() == '"'))
    text.remove_suffix(1);
  return text;
}

// Iterates over the lines of a text, skipping blank ones, with 1-based line numbers.
class TextLines {
 public:
  explicit TextLines(std::string_view text) : text_(text) {
    // A UTF-8 byte-order mark (spreadsheet exports) is not part of the first field.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);
  }
  bool next(std::string_view& line, int& number) {
    while (position_ < text_.size()) {
      const std::size_t end = text_.find('\n', position_);
      const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
      line = text_.substr(position_, stop - position_);
      position_ = stop + 1;
      ++line_;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (trim(line).empty()) continue;
      number = line_;
      return true;
    }
    return false;
  }

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  int line_ = 0;
};

inline std::vector<std::string_view> split_fields(std::string_view line, char separator = ',') {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(separator, start);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(start));
      return fields;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

inline bool parse_int(std::string_view text, int& value) {
  text = trim(text);
  if (text.empty()) return false;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

// A number, or a missing value spelled NaN / nan / NA (as XMALab, DLTdv and pandas write them),
// which becomes NaN. Empty text is not a number (callers decide what empty means).
inline bool parse_number(std::string_view text, double& value) {
  text = trim(text);
  if (text.empty()) return false;
  if (text == "NaN" || text == "nan" || text == "NAN" || text == "NA" || text == "-nan") {
    value = std::nan("");
    return true;
  }
  const char* begin = text.data();
  if (*begin == '+') ++begin;
  const auto result = std::from_chars(begin, text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size() && !std::isinf(value);
}

}  // namespace scincus::tracking
