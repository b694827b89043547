#include "report/burst_csv.hpp"

#include <optional>
#include <string_view>
#include <type_traits>

namespace scincus::report {

CsvTable burst_csv(const core::BurstTable& bursts, const std::vector<std::string>& channel_names) {
  CsvTable table;
  core::Burst::visit_fields(
      [&](const core::FieldInfo& field, auto) { table.headers.emplace_back(field.key); });
  for (const auto& burst : bursts) {
    std::vector<std::string> row;
    core::Burst::visit_fields([&](const core::FieldInfo& field, auto member) {
      using M = std::decay_t<decltype(burst.*member)>;
      const auto& value = burst.*member;
      if constexpr (std::is_same_v<M, bool>) {
        row.emplace_back(value ? "1" : "0");
      } else if constexpr (std::is_same_v<M, std::optional<int>>) {
        row.push_back(value ? std::to_string(*value) : std::string());
      } else if constexpr (std::is_same_v<M, int>) {  // the channel
        const auto index = std::size_t(value);
        row.push_back(value >= 0 && index < channel_names.size() ? channel_names[index]
                                                                 : std::to_string(value));
      } else {
        row.push_back(cell(value, std::string_view(field.unit) == "s" ? 9 : 6));
      }
    });
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace scincus::report
