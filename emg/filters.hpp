#pragma once
// IIR filters as cascades of second-order sections (SOS), designed from the Butterworth analog
// prototype by the bilinear transform with prewarped edges, and applied zero-phase.
//
// Why sections: a high-order band-pass expanded into one transfer function b(z)/a(z) clusters its
// poles near z = 1 (10 Hz at 10 kHz is 0.006 from the unit circle); rounding the expanded
// coefficients moves them by far more than that, so the polynomial form is unstable or wrong while
// the same filter as sections is exact to rounding (tests/emg/filters_test.cpp shows both).
#include <array>
#include <complex>
#include <span>
#include <string>
#include <vector>

namespace scincus::emg {

// One biquad: y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x (a0 normalized to 1).
struct Section {
  double b0 = 1, b1 = 0, b2 = 0;
  double a1 = 0, a2 = 0;
};

struct Sos {
  std::vector<Section> sections;
  // Complex response at f_hz for sampling rate fs_hz.
  std::complex<double> response(double f_hz, double fs_hz) const;
  double magnitude(double f_hz, double fs_hz) const { return std::abs(response(f_hz, fs_hz)); }
  // The poles of every section (what stability depends on: all strictly inside |z| = 1).
  std::vector<std::complex<double>> poles() const;
};

enum class FilterKind { lowpass, highpass, bandpass };

// Butterworth filter of the given order (the order of the whole filter: a band-pass of order 8 has
// 8 poles, i.e. a 4th-order prototype, as BioSPPy and MATLAB count it; band-pass needs an even
// order). Edges in Hz, strictly between 0 and fs/2; for low/high-pass only low_hz or high_hz is
// used (lowpass: high_hz; highpass: low_hz). The gain is 1 at the passband reference (DC, Nyquist
// or the band centre) and 1/sqrt(2) at each edge. Throws InputError (field `field`) on impossible
// edges.
Sos butterworth(FilterKind kind, int order, double low_hz, double high_hz, double fs_hz,
                const std::string& field = "filter");

// Second-order IIR notch at f0_hz with quality factor q (bandwidth f0/q at −3 dB), unit gain at
// DC and Nyquist (the standard design, e.g. scipy.signal.iirnotch).
Section notch(double f0_hz, double q, double fs_hz);

// Single pass, causal (direct form II transposed per section, the cascade run sample by sample).
// zi: initial state per section (2 values each), or empty for zero state.
void sosfilt(const Sos& sos, std::span<double> x, std::span<const double> zi = {});

// The initial state of each section for a unit step at steady state (scipy.signal.sosfilt_zi).
std::vector<double> sosfilt_zi(const Sos& sos);

// How the ends are extended before forward–backward filtering. odd: 2·x[0] − x[k] (scipy's default;
// exact for smooth signals and ramps). even: x[k] mirrored (for noise-like signals such as EMG,
// where odd reflection about one noisy end sample shifts the extension's mean by twice that sample
// and the high-pass rings for its time constant: a false "burst" at the record's edge).
enum class Padding { odd, even };

// Zero-phase forward–backward filtering with padding of padlen samples at each end and steady-state
// initial conditions (scipy.signal.sosfiltfilt's method). padlen < 0 chooses scipy's default
// 3·(2·sections + 1); every padlen is capped at size − 1. The magnitude response is |H|² (−6 dB at
// a Butterworth edge) with no phase shift.
//
// continued_hz: frequencies (Hz, with fs_hz) whose sinusoids are fitted (least squares) over the
// stretch each end is reflected from and continued across the end, so only the remainder is
// reflected. Any reflection of a sinusoid jumps in phase at the end; a narrow notch at that
// frequency then rings for ~Q/(π f0) (0.2 s for 50 Hz at Q = 30) with up to twice the hum's
// amplitude, which a detector reads as a burst. Pass the notched mains frequencies here.
void sosfiltfilt(const Sos& sos, std::vector<double>& x, int padlen = -1,
                 Padding padding = Padding::odd, std::span<const double> continued_hz = {},
                 double fs_hz = 0.0);

// Samples for the slowest pole to decay to `tolerance` (a padding long enough for any start-up
// transient to die out before the record begins).
int settling_samples(const Sos& sos, double tolerance = 1e-3);

// Expands the sections into one transfer function (b, a), highest power of z^-1 last: only to show
// why the project does not filter in this form.
void sos_to_tf(const Sos& sos, std::vector<double>& b, std::vector<double>& a);
// Roots of a polynomial a[0] + a[1] z^-1 + … (as poles in z), via the companion matrix.
std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& a);
// Direct-form filtering with a transfer function (the unstable form, for the demonstration).
void tf_filter(const std::vector<double>& b, const std::vector<double>& a, std::vector<double>& x);

// Removes the mean.
void remove_dc(std::span<double> x);
// Removes the least-squares straight line (DC and linear drift).
void remove_linear_trend(std::span<double> x);

}  // namespace scincus::emg
