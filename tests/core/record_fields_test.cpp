// The field lists of the result records (core/record_fields.hpp) against two references built
// without them: the trial-file schema as docs/DESIGN.md documents it by hand, and the compound
// layouts the files had before the layout was derived from the list (C structs written in this
// test). Also: the attribute and table readers refuse what they cannot represent.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"
#include "core/trial_file.hpp"
#include "core/wave_json.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::core {
namespace {

// The member names in the first column of the table that follows `heading` in DESIGN.md, with
// the second column (the type) for each: "`onset_s`, `offset_s`" gives two names.
std::vector<std::pair<std::string, std::string>> documented_members(const std::string& heading) {
  std::ifstream in(testing::source_dir() / "docs" / "DESIGN.md");
  std::string line;
  bool in_section = false, in_table = false;
  std::vector<std::pair<std::string, std::string>> members;
  const std::regex name("`([A-Za-z0-9_]+)`");
  while (std::getline(in, line)) {
    if (!in_section) {
      in_section = line.rfind(heading, 0) == 0;
      continue;
    }
    const bool table_row = line.rfind("|", 0) == 0;
    if (in_table && !table_row) break;
    if (!table_row || line.rfind("|---", 0) == 0) continue;
    if (!in_table) {  // the header row
      in_table = true;
      continue;
    }
    std::stringstream cells(line.substr(1));
    std::string first, second;
    std::getline(cells, first, '|');
    std::getline(cells, second, '|');
    const auto type = std::regex_replace(second, std::regex("^ +| +$"), "");
    for (std::sregex_iterator it(first.begin(), first.end(), name), end; it != end; ++it) {
      members.emplace_back((*it)[1], type);
    }
  }
  return members;
}

template <class Record>
std::vector<std::string> listed_keys() {
  std::vector<std::string> keys;
  Record::visit_fields([&](const FieldInfo& f, auto) { keys.emplace_back(f.key); });
  return keys;
}

std::set<std::string> names_of(const std::vector<std::pair<std::string, std::string>>& members) {
  std::set<std::string> names;
  for (const auto& m : members) names.insert(m.first);
  return names;
}

TEST(RecordFields, TheDocumentedSchemaListsEveryFieldOfEachRecord) {
  const auto meta = listed_keys<TrialMeta>();
  EXPECT_EQ(names_of(documented_members("### `/meta`")),
            std::set<std::string>(meta.begin(), meta.end()));
  const auto xray = listed_keys<XrayInfo>();
  EXPECT_EQ(names_of(documented_members("### `/xray`")),
            std::set<std::string>(xray.begin(), xray.end()));

  // /kinematics holds more than the wave (the fit's termination, heading, ...): every wave field
  // must be there, an Estimate with its _se.
  const auto kinematics = names_of(documented_members("### `/kinematics`"));
  WaveParameters::visit_fields([&](const FieldInfo& f, auto member) {
    EXPECT_TRUE(kinematics.count(f.key)) << f.key;
    if constexpr (std::is_same_v<std::decay_t<decltype(WaveParameters{}.*member)>, Estimate>) {
      EXPECT_TRUE(kinematics.count(std::string(f.key) + "_se")) << f.key;
    }
  });
}

TEST(RecordFields, CompoundTablesHaveTheDocumentedMembersInOrderWithTheirTypes) {
  auto check = [](const std::string& heading, std::vector<std::string> keys,
                  const std::map<std::string, std::string>& types_on_disk) {
    const auto documented = documented_members(heading);
    ASSERT_EQ(documented.size(), keys.size()) << heading;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      EXPECT_EQ(documented[i].first, keys[i]) << heading << " member " << i;
      EXPECT_EQ(documented[i].second, types_on_disk.at(keys[i])) << keys[i];
    }
  };
  // Types as the files have always stored them (the reference layouts below).
  check("`/emg/bursts` members", listed_keys<Burst>(),
        {{"channel", "int32"},
         {"cycle", "int32"},
         {"onset_s", "float64"},
         {"offset_s", "float64"},
         {"duration_s", "float64"},
         {"area", "float64"},
         {"intensity", "float64"},
         {"normalized_intensity", "float64"},
         {"peak", "float64"},
         {"median_frequency_hz", "float64"},
         {"open", "uint8"},
         {"open_onset", "uint8"}});
  check("`/comparison/phase_lag` members", listed_keys<PhaseLagRow>(),
        {{"s_m", "float64"},
         {"s_svl", "float64"},
         {"side", "int32"},
         {"n_cycles", "int32"},
         {"measured_mean", "float64"},
         {"measured_sd", "float64"},
         {"predicted_rft", "float64"},
         {"predicted_dem", "float64"}});
}

// The on-disk rows as they were written before the layout came from the field list.
struct ReferenceBurst {
  std::int32_t channel, cycle;
  double onset_s, offset_s, duration_s, area, intensity, normalized_intensity, peak,
      median_frequency_hz;
  std::uint8_t open, open_onset;
};

hid_t reference_burst_type() {
  const hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(ReferenceBurst));
#define MEMBER(m, h5) H5Tinsert(t, #m, offsetof(ReferenceBurst, m), h5)
  MEMBER(channel, H5T_NATIVE_INT32);
  MEMBER(cycle, H5T_NATIVE_INT32);
  MEMBER(onset_s, H5T_NATIVE_DOUBLE);
  MEMBER(offset_s, H5T_NATIVE_DOUBLE);
  MEMBER(duration_s, H5T_NATIVE_DOUBLE);
  MEMBER(area, H5T_NATIVE_DOUBLE);
  MEMBER(intensity, H5T_NATIVE_DOUBLE);
  MEMBER(normalized_intensity, H5T_NATIVE_DOUBLE);
  MEMBER(peak, H5T_NATIVE_DOUBLE);
  MEMBER(median_frequency_hz, H5T_NATIVE_DOUBLE);
  MEMBER(open, H5T_NATIVE_UINT8);
  MEMBER(open_onset, H5T_NATIVE_UINT8);
#undef MEMBER
  return t;
}

TEST(RecordFields, BurstTableKeepsTheCLayoutAndReadsThroughAnIndependentType) {
  testing::TempDir dir;
  const auto path = dir / "bursts.h5";
  BurstTable bursts(2);
  bursts[0] = {3, 7, 0.25, 0.5, 0.25, 1.5, 6.0, 2.5, 9.0, 120.0, false, true};
  bursts[1] = {1,   std::nullopt, 1.0,  1.2,
               0.2, 0.4,          2.0,  std::numeric_limits<double>::quiet_NaN(),
               3.0, 80.0,         true, false};
  {
    Hdf5File file(path, Hdf5File::Mode::create);
    write_bursts(file, bursts);
  }
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t dataset = H5Dopen2(file, trial_paths::kBursts, H5P_DEFAULT);
  const hid_t stored = H5Dget_type(dataset);
  EXPECT_EQ(H5Tget_size(stored), sizeof(ReferenceBurst));
  EXPECT_EQ(H5Tget_member_offset(stored, unsigned(H5Tget_member_index(stored, "open"))),
            offsetof(ReferenceBurst, open));
  const hid_t reference = reference_burst_type();
  ReferenceBurst rows[2];
  ASSERT_GE(H5Dread(dataset, reference, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows), 0);
  H5Tclose(reference);
  H5Tclose(stored);
  H5Dclose(dataset);
  H5Fclose(file);
  EXPECT_EQ(rows[0].channel, 3);
  EXPECT_EQ(rows[0].cycle, 7);
  EXPECT_EQ(rows[1].cycle, -1);  // absent cycle, as documented
  EXPECT_DOUBLE_EQ(rows[0].median_frequency_hz, 120.0);
  EXPECT_EQ(rows[0].open_onset, 1);
  EXPECT_EQ(rows[1].open, 1);
  EXPECT_TRUE(std::isnan(rows[1].normalized_intensity));
}

TEST(RecordFields, AnIntegerAttributeThatIsNotAWholeNumberIsNamed) {
  testing::TempDir dir;
  const auto path = dir / "trial.h5";
  {
    Hdf5File file(path, Hdf5File::Mode::create);
    XrayInfo xray;
    xray.fps = 250;
    xray.px_per_m = 8000;
    write_xray(file, xray);
    file.write_attribute(trial_paths::kXray, "frame_count", 2.5);
  }
  try {
    read_xray(open_trial(path));
    FAIL() << "2.5 frames read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/xray@frame_count"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2.5"), std::string::npos) << e.what();
  }
}

TEST(RecordFields, ARequiredAttributeThatIsAbsentIsNamed) {
  testing::TempDir dir;
  const auto path = dir / "trial.h5";
  {
    Hdf5File file(path, Hdf5File::Mode::create);
    file.ensure_group(trial_paths::kXray);
    file.write_attribute(trial_paths::kXray, "fps", 250.0);
  }
  try {
    read_xray(open_trial(path));
    FAIL() << "read without px_per_m";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/xray@px_per_m"), std::string::npos) << e.what();
  }
}

TEST(RecordFields, ATableTooLongToBeARealTrialIsRefusedBeforeItsRowsAreAllocated) {
  testing::TempDir dir;
  const auto path = dir / "huge.h5";
  {
    // 2 × 10^8 rows declared, none written: HDF5 allocates no storage for them.
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t emg = H5Gcreate2(file, "/emg", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    hsize_t rows = 200'000'000;
    const hid_t space = H5Screate_simple(1, &rows, nullptr);
    const hid_t type = reference_burst_type();
    const hid_t dataset =
        H5Dcreate2(file, trial_paths::kBursts, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(dataset, 0);
    H5Dclose(dataset);
    H5Tclose(type);
    H5Sclose(space);
    H5Gclose(emg);
    H5Fclose(file);
  }
  EXPECT_LT(std::filesystem::file_size(path), 1u << 20);
  try {
    read_bursts(open_trial(path));
    FAIL() << "a 2e8-row table was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("200000000 rows"), std::string::npos) << e.what();
  }
}

TEST(RecordFields, WaveJsonKeepsTheKeysScriptsReadInMillimetres) {
  WaveParameters wave;
  wave.amplitude_m = {0.004, 0.0002};
  wave.lambda_m = {0.05, 0.001};
  wave.f_hz = {2.5, 0.01};
  wave.v_w_m_s = {0.125, 0.002};
  wave.eta = {0.5, 0.02};
  wave.r2 = 0.97;
  wave.frames = 120;
  const auto json = wave_json(wave);
  // The keys `scincus wave --json` has always printed (the reference list), in mm where a length.
  for (const char* key :
       {"A_mm", "lambda_mm", "f_hz", "v_w_mm_s", "v_x_mm_s", "eta", "a_over_lambda", "r2",
        "A_mm_se", "lambda_mm_se", "f_hz_se", "eta_se", "frames", "markers"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(json["A_mm"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(json["A_mm_se"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(json["v_w_mm_s"].get<double>(), 125.0);
  EXPECT_DOUBLE_EQ(json["lambda_mm_se"].get<double>(), 1.0);
  EXPECT_TRUE(json["v_x_mm_s"].is_null());  // NaN is not JSON
  EXPECT_EQ(json["frames"].get<int>(), 120);
}

}  // namespace
}  // namespace scincus::core
