#include "report/csv.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "core/atomic_output.hpp"

namespace scincus::report {
namespace {

std::string field_text(const std::string& value) {
  if (value.find_first_of(",\"\n\r") == std::string::npos) return value;
  std::string out = "\"";
  for (char c : value) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string csv_text(const CsvTable& table) {
  std::ostringstream out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << field_text(cells[i]);
    out << "\n";
  };
  line(table.headers);
  for (const auto& row : table.rows) line(row);
  return out.str();
}

void write_csv(const std::filesystem::path& path, const CsvTable& table) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  core::write_text_file(path, csv_text(table));
}

std::string cell(double value, int significant) {
  if (!std::isfinite(value)) return "";
  return fmt::format("{:.{}g}", value, significant);
}

}  // namespace scincus::report
