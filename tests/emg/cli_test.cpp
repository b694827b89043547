// The command line: synth emg → emg round trip, the output formats, and bad input through the
// executable (non-zero exit, one line naming file/field/value, no partial output).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/trial_file.hpp"
#include "tests/support/test_support.hpp"

namespace {

using scincus::testing::line_count;
using scincus::testing::read_file;
using scincus::testing::run_scincus;
using scincus::testing::TempDir;

std::string q(const std::filesystem::path& p) {
  return scincus::testing::quoted(p);
}

// Scores the CLI's JSON against the generator's truth JSON (constructed ground truth): every true
// burst overlapped by a detection on its channel, no detection overlapping none, and the onset
// errors of the matched pairs (pooled over channels).
struct RoundTripScore {
  int missed = 0, extra = 0;
  std::vector<double> onset_errors_s;
  double median_onset_error_s() const {
    auto e = onset_errors_s;
    std::sort(e.begin(), e.end());
    return e.empty() ? 1.0 : e[e.size() / 2];
  }
};

RoundTripScore score_round_trip(const nlohmann::json& truth, const nlohmann::json& out) {
  RoundTripScore score;
  auto overlaps = [](const nlohmann::json& a, const nlohmann::json& b) {
    return a["onset_s"].get<double>() < b["offset_s"].get<double>() &&
           b["onset_s"].get<double>() < a["offset_s"].get<double>();
  };
  for (std::size_t c = 0; c < truth["channels"].size(); ++c) {
    const auto& t = truth["channels"][c]["bursts"];
    const auto& d = out["channels"][c]["bursts"];
    for (const auto& tb : t) {
      double best = 1e9;
      for (const auto& db : d) {
        if (overlaps(tb, db)) {
          best =
              std::min(best, std::abs(db["onset_s"].get<double>() - tb["onset_s"].get<double>()));
        }
      }
      if (best > 1e8) {
        ++score.missed;
      } else {
        score.onset_errors_s.push_back(best);
      }
    }
    for (const auto& db : d) {
      bool any = false;
      for (const auto& tb : t) any |= overlaps(tb, db);
      score.extra += !any;
    }
  }
  return score;
}

// Constructed ground truth through the executable (synth emg → CSV + truth JSON → emg). Criteria
// from the accuracy targets at 10 dB: no missed burst, no false burst, median onset error ≤ 2 ms; without hum
// every onset within 5 ms (the bench's 90th percentile at 4 kHz is ≈ 3 ms). With 50 Hz hum (3× the
// noise SD, 7× the in-band noise) and --notch 50 the median and the counts must hold too; single
// onsets next to a burst can move by ~10–20 ms there (the notch's ringing, docs/emg.md), which is
// why no per-burst bound is asserted with hum. This was disabled while the notch rang at the
// record's edges (false bursts in the first and last 0.2 s) and all in-band harmonics at Q = 30
// were notched (onsets 15 ms early); without hum it already held.
TEST(EmgCli, SynthThenDetectRoundTrip) {
  for (const bool hum : {false, true}) {
    TempDir dir;
    const auto csv = dir / "rec.csv";
    const auto truth = dir / "truth.json";
    auto r = run_scincus("synth emg --out " + q(csv) +
                         " --seed 3 --fs 4000 --duration-s 4 --channels 2 "
                         "--snr-db 10 --burst-rate-hz 2 --duty 0.35 --truth " +
                         q(truth) + (hum ? " --hum-hz 50" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto truth_json = nlohmann::json::parse(read_file(truth));
    ASSERT_EQ(truth_json["channels"].size(), 2u);
    const auto trial = dir / "trial.h5";
    const auto bursts_csv = dir / "bursts.csv";
    r = run_scincus("emg " + q(csv) + " --positions-svl 0.3,0.5 --side left --out " + q(trial) +
                    " --csv " + q(bursts_csv) + " --json" + (hum ? " --notch 50" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto out = nlohmann::json::parse(r.out);
    ASSERT_EQ(out["channels"].size(), 2u);
    const auto& ch = out["channels"][0];
    EXPECT_EQ(ch["name"], "ch1");
    EXPECT_EQ(ch["fs_hz"], 4000.0);
    EXPECT_TRUE(ch.contains("rest_intensity"));
    const auto score = score_round_trip(truth_json, out);
    EXPECT_EQ(score.missed, 0) << "hum " << hum;
    EXPECT_EQ(score.extra, 0) << "hum " << hum;
    EXPECT_EQ(score.onset_errors_s.size(), 12u) << "hum " << hum;
    EXPECT_LE(score.median_onset_error_s(), 2e-3) << "hum " << hum;
    if (!hum) {
      for (double e : score.onset_errors_s) EXPECT_LT(e, 5e-3);
    }
    for (const auto& b : ch["bursts"]) {
      for (const char* key : {"onset_s", "offset_s", "intensity", "normalized_intensity", "open"}) {
        EXPECT_TRUE(b.contains(key)) << key;
      }
    }
    const std::string table = read_file(bursts_csv);
    EXPECT_EQ(table.substr(0, table.find('\n')),
              "channel,cycle,onset_s,offset_s,duration_s,area,intensity,normalized_intensity,peak,"
              "median_frequency_hz,open,open_onset");
    const auto file = scincus::core::open_trial(trial);
    EXPECT_EQ(scincus::core::read_emg(file).channels[1].s_svl.value(), 0.5);
    EXPECT_FALSE(scincus::core::read_bursts(file).empty());
    EXPECT_TRUE(file.exists("/emg/settings"));
  }
}

TEST(EmgCli, SynthTrialFileHoldsTruth) {
  TempDir dir;
  const auto trial = dir / "synth.h5";
  auto r = run_scincus("synth emg --out " + q(trial) + " --fs 2000 --duration-s 2 --channels 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto file = scincus::core::open_trial(trial);
  EXPECT_FALSE(scincus::core::read_bursts(file, "/truth/emg_bursts").empty());
  r = run_scincus("emg " + q(trial) + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

struct BadCase {
  std::string file_text;
  std::string arguments;
  std::string must_contain;
};

TEST(EmgCli, BadInputFailsCleanly) {
  TempDir dir;
  std::string good = "time,EMG1,EMG2\n";
  for (int i = 0; i < 4000; ++i)
    good += std::to_string(i * 0.001) + "," + std::to_string((i * 7919 % 13) - 6) + ",1\n";
  const std::vector<BadCase> cases = {
      {good, "--channels EMG3", "EMG3"},                                // missing column
      {"time,EMG1\n0,1\n0.001,x1\n0.002,3\n", "", "line 3, column 2"},  // non-numeric cell
      {good, "--positions-svl 0.3,0.5,0.7", "--positions-svl"},         // channel-map length
      {good, "--rest 5:6", "--rest"},         // rest window outside the record
      {good, "--rest 0.1:0.12", "at least"},  // rest too short
      {good, "--band 20:600", "Nyquist"},     // fs too low for the band
      {"time,EMG1\n0,1\n0.001,nan\n0.002,3\n0.003,1\n", "--fs 1000 --rest auto",
       "sample 1"},  // NaN
      {good, "--method nope", "--method"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto input = dir / ("in" + std::to_string(i) + ".csv");
    std::ofstream(input) << cases[i].file_text;
    const auto trial = dir / ("out" + std::to_string(i) + ".h5");
    const auto csv = dir / ("out" + std::to_string(i) + ".csv");
    const auto r = run_scincus("emg " + q(input) + " " + cases[i].arguments + " --out " + q(trial) +
                               " --csv " + q(csv));
    EXPECT_NE(r.exit_code, 0) << cases[i].arguments;
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(cases[i].must_contain), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(trial)) << cases[i].arguments;
    EXPECT_FALSE(std::filesystem::exists(csv)) << cases[i].arguments;
  }
  // The directory holds only the inputs: no temporaries left behind.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    files += entry.is_regular_file();
  EXPECT_EQ(files, int(cases.size()));
}

TEST(EmgCli, FillNanInterpolatesAndSaysSo) {
  TempDir dir;
  std::string text = "time,EMG1\n";
  for (int i = 0; i < 3000; ++i)
    text += std::to_string(i * 0.001) + "," +
            (i == 1500 ? std::string("nan") : std::to_string((i * 7919 % 13) - 6)) + "\n";
  const auto input = dir / "nan.csv";
  std::ofstream(input) << text;
  const auto trial = dir / "nan.h5";
  const auto r = run_scincus("emg " + q(input) + " --fill-nan --json --out " + q(trial));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("filled 1 NaN"), std::string::npos) << r.err;
  // The fill is flagged in the trial file too, and the filled sample is finite there.
  const auto file = scincus::core::open_trial(trial);
  EXPECT_EQ(file.read_double_attribute(scincus::core::trial_paths::kEmgRaw, "filled_nan_samples"),
            1.0);
  EXPECT_TRUE(std::isfinite(scincus::core::read_emg(file).samples(0, 1500)));
  // Without --fill-nan the same file is rejected, naming the first NaN sample.
  const auto rejected = run_scincus("emg " + q(input) + " --json");
  EXPECT_NE(rejected.exit_code, 0);
  EXPECT_NE(rejected.err.find("sample 1500"), std::string::npos) << rejected.err;
}

TEST(EmgCli, SynthRejectsBadFlags) {
  TempDir dir;
  const auto out = dir / "x.csv";
  const auto r = run_scincus("synth emg --out " + q(out) + " --duty 1.5");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--duty"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
