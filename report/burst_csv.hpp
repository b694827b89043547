#pragma once
// The burst table as CSV, one column per core::Burst field (Burst::visit_fields), the channel by
// name: what `scincus emg --csv` writes and what `analyze` writes to tables/bursts.csv.
#include <string>
#include <vector>

#include "core/burst.hpp"
#include "report/csv.hpp"

namespace scincus::report {

// channel_names[b.channel] names each burst's channel (its index where the list is shorter).
// Times with 9 significant digits (sub-millisecond over a long record), other numbers 6; a cycle
// not assigned is empty; flags 1 or 0.
CsvTable burst_csv(const core::BurstTable& bursts, const std::vector<std::string>& channel_names);

}  // namespace scincus::report
