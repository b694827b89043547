#pragma once
// Where a burst's edge is: the maximum-likelihood change point of the variance of the band-passed
// signal near a detector's crossing (Hodges & Bui 1996's rest-vs-active model with the rest
// variance known, maximized exactly over a window as in Staude et al. 2001's AGLR step).
//
// Which band-passed signal: a zero-phase (forward–backward) band-pass is non-causal, so a burst's
// energy reaches ahead of its onset (and past its offset) through the 20 Hz high-pass's long
// impulse response: 8 ms before an onset it still carries −17 to −25 dB of the plateau's power,
// several times the rest variance at 10 dB, and the change point moves there. A causal pass has
// no output before the input's onset, an anti-causal (time-reversed) pass none after its offset:
// onsets are therefore estimated on the causal, offsets on the anti-causal band-pass of the
// unfiltered signal (the same sections; both have the magnitude |H|, so one rest variance serves).
#include <cstddef>
#include <span>
#include <vector>

#include "emg/filters.hpp"

namespace scincus::emg {

// Maximum-likelihood change point of the variance of the zero-mean samples x: on the rest side
// the variance is sigma0_sq, on the other side its own maximum-likelihood estimate. rest_first:
// rest before the change (an onset) or after it (an offset). Returns the index in x of the first
// sample of the second segment. at_bound: the maximum fell on the first or last candidate (the
// true change point likely lies outside x). none: no candidate has active variance above
// sigma0_sq (then at_bound is false).
inline constexpr std::size_t no_change_point = std::size_t(-1);
// block: candidates every `block` samples first, then each sample within a block of the best.
std::size_t variance_change_point(std::span<const double> x, double sigma0_sq, bool rest_first,
                                  bool& at_bound, std::size_t block = 1);

// The rise lengths fitted (0 = a step). A longer limit lets the start of a long rise, whose first
// part lies under the noise and leaves the likelihood flat, wander early; rises of 12 ms and
// shorter cover the 2–10 ms of both test generators. Coarser steps where a millisecond matters
// less.
inline constexpr double rise_lengths_ms[] = {0, 1, 2, 3, 4, 6, 8, 10, 12};
// Starts are searched on blocks of this length first, then sample by sample within one block of
// the best (the cost of the search then hardly grows with the sampling rate).
inline constexpr double rise_block_ms = 0.5;

// What the rise fit needs for one pass and sampling rate, computed once per analysis: per rise
// length, the output's expected power profile (0 → 1) per sample and per block.
struct RiseModel {
  std::size_t block = 1;
  std::vector<std::size_t> rises;
  std::vector<std::vector<double>> profile, block_profile;
};
RiseModel make_rise_model(const Sos& sos, double fs_hz);

// Where a rise begins. A burst's amplitude does not jump: motor units are recruited over
// milliseconds, so the step model above lands inside the rise, where the burst's power has come
// to dominate the rest's (on 8–10 ms linear rises at 10 dB, 4–6 ms after their start), and the
// causal pass adds its own delay. Given the step estimate step_k, this fits the input's variance
// as the rest's, then sigma0² + A²·(t/L)² (an amplitude growing linearly from zero over L samples,
// the simplest rise), then the active variance (A² from the step's active side), seen through
// the pass (that power profile convolved with power_response, the pass's normalized |h|²: exact
// for a white input), and returns the start k of the input's rise maximizing the likelihood over
// the lengths above and k up to step_k. rest_first as above (an offset's fall is the same fit
// read backwards).
std::size_t ramp_start(std::span<const double> x, double sigma0_sq, bool rest_first,
                       std::size_t step_k, const RiseModel& model);

// The causal pass's |h|², normalized to sum 1, cut where it has delivered `fraction` of its energy
// (for the default 20–450 Hz band-pass, half within 0.5 ms, 95 % within ≈ 4.7 ms, 99 % within
// ≈ 10 ms). The last 5 % is the 20 Hz high-pass's slow tail: modelling it moved no median onset
// error of the test generators by more than 0.06 ms and doubles the rise fit's profiles.
std::vector<double> power_response(const Sos& sos, double fraction = 0.95);

// The causal (forward) or anti-causal (backward) pass of sos over conditioned[lo, hi), written
// to out (hi − lo samples). It starts `lead` samples outside the stretch (before lo causally,
// after hi anti-causally, as far as the record allows) from the steady state of the first input
// sample, so its start-up transient has died out by the stretch.
enum class PassDirection { causal, anticausal };
void one_sided_pass(std::span<const double> conditioned, std::size_t lo, std::size_t hi,
                    const Sos& sos, std::size_t lead, PassDirection direction,
                    std::vector<double>& out);

}  // namespace scincus::emg
