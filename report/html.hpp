#pragma once
// The HTML report: one self-contained index.html (inline CSS, no scripts, no network) that shows
// figures, tables and the settings used, with paths relative to its own folder.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace scincus::report {

struct HtmlTable {
  std::string caption;
  std::vector<std::string> headers;
  std::vector<std::vector<std::string>> rows;
  std::string csv;  // relative link to the same table as CSV, when there is one
};

struct HtmlFigure {
  std::string png, svg, script;  // relative paths
  std::string caption;
};

struct HtmlSection {
  std::string title;
  std::vector<std::string> paragraphs;  // plain text, escaped on output
  std::vector<HtmlTable> tables;
  std::vector<HtmlFigure> figures;
};

struct HtmlReport {
  std::string title;
  std::vector<std::string> summary;  // plain text lines under the title
  std::vector<HtmlSection> sections;
  nlohmann::json settings;  // "settings used": nested objects become sub-tables
};

std::string html_escape(const std::string& text);
std::string render_html(const HtmlReport& report);
// Writes the report atomically to path.
void write_html(const std::filesystem::path& path, const HtmlReport& report);

// Relative links (src= and href=) of an HTML text, for checks that every one resolves.
std::vector<std::string> html_links(const std::string& html);

}  // namespace scincus::report
