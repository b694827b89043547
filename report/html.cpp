#include "report/html.hpp"

#include <regex>
#include <sstream>

#include "core/atomic_output.hpp"

namespace scincus::report {
namespace {

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; }
th { background: #f2f2f2; } td:first-child, th:first-child { text-align: left; }
caption { text-align: left; font-weight: bold; padding: 0.3em 0; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.9em; color: #555; } .links { font-size: 0.85em; }
p.summary { margin: 0.2em 0; }
)";

void table_html(std::ostringstream& out, const HtmlTable& table) {
  out << "<table>\n";
  if (!table.caption.empty() || !table.csv.empty()) {
    out << "<caption>" << html_escape(table.caption);
    if (!table.csv.empty()) {
      out << " <span class=\"links\">(<a href=\"" << html_escape(table.csv) << "\">CSV</a>)</span>";
    }
    out << "</caption>\n";
  }
  out << "<tr>";
  for (const auto& header : table.headers) out << "<th>" << html_escape(header) << "</th>";
  out << "</tr>\n";
  for (const auto& row : table.rows) {
    out << "<tr>";
    for (const auto& value : row) out << "<td>" << html_escape(value) << "</td>";
    out << "</tr>\n";
  }
  out << "</table>\n";
}

void settings_rows(const nlohmann::json& value, const std::string& prefix,
                   std::vector<std::vector<std::string>>& rows) {
  if (value.is_object()) {
    for (const auto& [key, child] : value.items()) {
      settings_rows(child, prefix.empty() ? key : prefix + "." + key, rows);
    }
    return;
  }
  rows.push_back({prefix, value.is_string() ? value.get<std::string>() : value.dump()});
}

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string render_html(const HtmlReport& report) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << html_escape(report.title) << "</title>\n<style>" << kStyle
      << "</style>\n</head>\n<body>\n";
  out << "<h1>" << html_escape(report.title) << "</h1>\n";
  for (const auto& line : report.summary) {
    out << "<p class=\"summary\">" << html_escape(line) << "</p>\n";
  }
  for (const auto& section : report.sections) {
    out << "<h2>" << html_escape(section.title) << "</h2>\n";
    for (const auto& paragraph : section.paragraphs)
      out << "<p>" << html_escape(paragraph) << "</p>\n";
    for (const auto& table : section.tables) table_html(out, table);
    for (const auto& figure : section.figures) {
      out << "<figure>\n";
      if (!figure.png.empty()) {
        out << "<img src=\"" << html_escape(figure.png) << "\" alt=\""
            << html_escape(figure.caption) << "\">\n";
      }
      out << "<figcaption>" << html_escape(figure.caption) << " <span class=\"links\">";
      if (!figure.svg.empty()) out << "<a href=\"" << html_escape(figure.svg) << "\">SVG</a> ";
      if (!figure.script.empty()) {
        out << "<a href=\"" << html_escape(figure.script) << "\">gnuplot script</a>";
      }
      out << "</span></figcaption>\n</figure>\n";
    }
  }
  if (!report.settings.is_null()) {
    HtmlTable table;
    table.caption = "Settings used";
    table.headers = {"setting", "value"};
    settings_rows(report.settings, "", table.rows);
    out << "<h2>Settings used</h2>\n";
    table_html(out, table);
  }
  out << "</body>\n</html>\n";
  return out.str();
}

void write_html(const std::filesystem::path& path, const HtmlReport& report) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  core::write_text_file(path, render_html(report));
}

std::vector<std::string> html_links(const std::string& html) {
  static const std::regex pattern(R"((?:src|href)=\"([^\"]*)\")");
  std::vector<std::string> links;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), pattern);
       it != std::sregex_iterator(); ++it) {
    links.push_back((*it)[1].str());
  }
  return links;
}

}  // namespace scincus::report
