#pragma once
// Measured and predicted neuromechanical phase lags per electrode.
//
// Measured: for an electrode at s on side σ, every EMG burst onset is matched to the maximal
// convexity of side σ at s nearest to it in time (within half a cycle, so the pair belongs to the
// same cycle in the sense of the wrapped definition), and its lag is core::phase_lag_cycles
// (docs/DESIGN.md §3, the single definition in core/phase.hpp). Offsets are matched the same
// way. Predicted: the same, with the onsets a model's torque field implies.
#include <optional>
#include <string>
#include <vector>

#include "core/body_wave.hpp"
#include "core/burst.hpp"
#include "core/field.hpp"
#include "core/phase_lag.hpp"
#include "core/side.hpp"
#include "core/signal.hpp"
#include "core/trial_meta.hpp"
#include "neuromech/cycles.hpp"
#include "neuromech/events.hpp"

namespace scincus::neuromech {

// An electrode: which EMG channel, where on the body, which side.
struct Electrode {
  int channel = 0;
  std::string name;
  double s_svl = 0.0;
  double s_m = 0.0;
  core::Side side = core::Side::left;
};

// The electrodes of a recording from its channel map; s from SVL fractions with meta.svl_m.
// Every channel must carry a position and a side (InputError naming the channel otherwise), since a
// phase lag needs both; `source` names the file in messages.
std::vector<Electrode> electrodes_from_recording(const core::EmgRecording& recording,
                                                 const core::TrialMeta& meta,
                                                 const std::string& source);

// Circular statistics of phases in cycles: mean on the circle wrapped to (−0.5, 0.5], SD of the
// deviations from that mean (each wrapped to (−0.5, 0.5]), sample SD (n − 1), so a cluster around
// ±0.5 has a small SD instead of a spurious 0.5.
//
// With resamples > 0, a percentile bootstrap 95 % interval of the circular mean: the n phases are
// drawn with replacement `resamples` times (std::mt19937_64 from `seed`, whose output sequence the
// C++ standard fixes, so the interval is the same on every platform), each resample's circular
// mean taken as a deviation from `mean` wrapped to (−0.5, 0.5], and the interval is mean + the
// 2.5th and 97.5th percentiles of those deviations. It is therefore contiguous on the circle and
// its ends may lie outside (−0.5, 0.5] when the mean is near ±0.5. NaN for n < 2.
struct CircularStats {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  int n = 0;
  double ci95_low = std::numeric_limits<double>::quiet_NaN();   // cycles
  double ci95_high = std::numeric_limits<double>::quiet_NaN();  // cycles
};
CircularStats circular_stats(const std::vector<double>& cycles, int resamples = 0,
                             unsigned long long seed = 1);

struct CycleLag {
  // The wave cycle of the crest this onset is matched to, the same number at every electrode: the
  // cut cycle in which that crest passed the most snout-ward electrode with maxima (for an
  // electrode on the other side, the crest of that side half a cycle earlier). A crest that passed
  // it before the record's first cycle gets the index before it. Numbering by onset time instead
  // gave one electrode's cycles as 0, 2, 2 when onsets near a cycle boundary jittered across it.
  std::optional<int> cycle;
  double onset_s = 0.0;  // EMG (or model) onset
  double t_max_convex_s = 0.0;
  double lag_cycles = 0.0;  // (onset − t_max_convex)/T wrapped to (−0.5, 0.5]
  std::optional<double> offset_s;
  std::optional<double> offset_lag_cycles;
};

struct ElectrodeLags {
  Electrode electrode;
  std::vector<double> max_convex_times_s;  // all maxima found at s for this side
  std::vector<CycleLag> cycles;            // one per matched onset (one onset per crest)
  // Bursts matched to a convexity maximum that a larger burst (by area) of this electrode also
  // matched: left out, so that a noise burst or a split burst does not enter a crest's cycle
  // twice (a 38 ms noise burst 66 ms before a real one had moved v_EMG/v_curvature by 6 %).
  int bursts_sharing_a_crest = 0;
  CircularStats onset_lag;   // cycles
  CircularStats offset_lag;  // cycles
  std::string note;          // why an electrode has no lags, when it has none
};

struct PhaseLagOptions {
  EventOptions events;
  // Onsets farther than this from any convexity maximum (in cycles) are not matched; 0.5 matches
  // every onset that has a maximum within the wrapped range.
  double max_match_cycles = 0.5;
  // Skip bursts that touch the start of the record (their onset is the record start, not a real
  // onset).
  bool skip_open_onsets = true;
  // Bootstrap 95 % intervals of each electrode's mean lag (CircularStats): resamples (0: none) and
  // the seed (each electrode draws from seed + its channel, so adding an electrode leaves the
  // others' intervals unchanged).
  int bootstrap_resamples = 2000;
  int bootstrap_seed = 1;

  template <class V>
  void visit(V& v) {
    events.visit(v);
    v("max_match_cycles", max_match_cycles,
      "largest distance in cycles between an onset and the convexity maximum it is matched to");
    v("skip_open_onsets", skip_open_onsets, "ignore bursts whose onset is the record start");
    v("bootstrap_resamples", bootstrap_resamples,
      "bootstrap resamples for the 95 % interval of each mean lag (0: none)");
    v("bootstrap_seed", bootstrap_seed, "seed of the bootstrap (deterministic)");
  }
};

// Measured lags for each electrode from the curvature field and the burst table (Burst::channel
// indexes the electrode's channel). Electrodes outside the curvature field's positions get no lags
// and a note.
std::vector<ElectrodeLags> measure_phase_lags(const core::Field& curvature, double period_s,
                                              const std::vector<Electrode>& electrodes,
                                              const core::BurstTable& bursts,
                                              const std::vector<Cycle>& cycles,
                                              const PhaseLagOptions& options = {});

// Predicted lags from a model's torque field τ(s,t). `curvature` is the body's curvature on the
// torque's clock (the model's own kinematics, e.g. model_curvature_field for the wave it solved).
// When the torque field spans exactly one period it is treated as periodic.
std::vector<ElectrodeLags> predict_phase_lags(const core::Field& torque,
                                              const core::Field& curvature, double period_s,
                                              const std::vector<Electrode>& electrodes,
                                              const PhaseLagOptions& options = {});

// κ(s,t) of a BodyWave sampled on a grid (the model curvature to pair with a model torque).
core::Field model_curvature_field(const core::BodyWave& wave, const std::vector<double>& times_s,
                                  const std::vector<double>& positions_s_m);

// The comparison table: one row per electrode with measured mean, SD, n and the predicted mean
// lags of each model that was given (matched by channel).
core::PhaseLagTable comparison_table(const std::vector<ElectrodeLags>& measured,
                                     const std::vector<ElectrodeLags>* rft = nullptr,
                                     const std::vector<ElectrodeLags>* dem = nullptr);

// Residual measured − predicted per row, wrapped to (−0.5, 0.5]; nullopt where either is absent.
std::optional<double> residual_rft(const core::PhaseLagRow& row);
std::optional<double> residual_dem(const core::PhaseLagRow& row);

}  // namespace scincus::neuromech
