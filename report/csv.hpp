#pragma once
// CSV tables (RFC 4180 quoting), written atomically, readable by Python, R and MATLAB.
#include <filesystem>
#include <string>
#include <vector>

namespace scincus::report {

struct CsvTable {
  std::vector<std::string> headers;  // name with unit, e.g. "s_svl", "lag_cycles"
  std::vector<std::vector<std::string>> rows;
};

std::string csv_text(const CsvTable& table);
void write_csv(const std::filesystem::path& path, const CsvTable& table);

// A number for a table cell: shortest round-trip form, empty for NaN (a missing value).
std::string cell(double value, int significant = 6);

}  // namespace scincus::report
