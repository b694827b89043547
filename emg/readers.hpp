#pragma once
// EMG input: CSV with a header row (a time column in seconds, or none with --fs), headerless
// numeric CSV (time,value as BMClab writes it, CRLF and exponents accepted), BioSPPy's text format
// with `#` header lines, Vicon/Nexus "Devices" CSV, and the /emg/raw dataset of a trial file.
// Every error names the file, the line and the column.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/signal.hpp"

namespace scincus::emg {

enum class InputFormat { csv, headerless_csv, biosppy_text, vicon_devices, trial };
const char* to_string(InputFormat format);

struct ReadResult {
  core::EmgRecording recording;
  InputFormat format = InputFormat::csv;
};

// fs_hz overrides (or, without a time column, supplies) the sampling rate. Cells may be NaN or
// empty (read as NaN; see check_finite).
ReadResult read_emg_file(const std::filesystem::path& path, std::optional<double> fs_hz = {});

// Keeps the named channels, in the given order (names as in the file; "3" also selects the third
// channel by 1-based number). InputError naming the missing column.
void select_channels(core::EmgRecording& recording, const std::vector<std::string>& names,
                     const std::string& file);

// Removes the named channel and returns its samples (a trigger channel).
std::vector<double> take_channel(core::EmgRecording& recording, const std::string& name,
                                 const std::string& file);

// NaN or infinite samples: an InputError naming the channel and the first index, unless fill is
// set, in which case each gap is interpolated linearly (ends: nearest value) and the count of
// filled samples is returned.
int check_finite(core::EmgRecording& recording, const std::string& file, bool fill);
// The check alone (check_finite without fill), on a recording it does not modify.
void require_finite(const core::EmgRecording& recording, const std::string& file);

// Channel map from flags: one position per channel (SVL fraction), one side for all.
void apply_channel_map(core::EmgRecording& recording, const std::vector<double>& positions_svl,
                       std::optional<core::Side> side,
                       const std::string& field = "--positions-svl");

// Channel map from a TOML file: [[channel]] tables with name, side ("left"/"right"), s_svl.
void apply_channel_map_file(core::EmgRecording& recording, const std::filesystem::path& path);

// Splits "a,b,c" (empty items rejected, naming the field).
std::vector<std::string> split_list(const std::string& text, const std::string& field);
std::vector<double> parse_number_list(const std::string& text, const std::string& field);

}  // namespace scincus::emg

namespace scincus::emg {

// A recording as CSV text: header `time_s,<name>,…`, one row per sample (shortest round-trip
// numbers), readable back by read_emg_file.
std::string recording_csv_text(const core::EmgRecording& recording);

}  // namespace scincus::emg
