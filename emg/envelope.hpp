#pragma once
// Amplitude envelopes of a filtered EMG channel, and Teager–Kaiser energy conditioning.
#include <span>
#include <vector>

namespace scincus::emg {

// |x| low-passed zero-phase with a Butterworth of the given order at cutoff_hz (the "linear
// envelope"). The zero-phase pass keeps a burst's rise centred where it happens.
std::vector<double> rectify_lowpass(std::span<const double> x, double fs_hz, double cutoff_hz,
                                    int order = 2);
// Low-pass in place (zero-phase), for an already rectified or conditioned signal.
void lowpass_in_place(std::vector<double>& x, double fs_hz, double cutoff_hz, int order = 2);

// Centred moving RMS over window_samples (odd windows are exactly centred), shrinking at the ends.
std::vector<double> moving_rms(std::span<const double> x, int window_samples);

// Teager–Kaiser energy operator ψ[n] = x[n]² − x[n−1]·x[n+1] (Solnik 2008 conditioning); the end
// samples repeat their neighbours.
std::vector<double> tkeo(std::span<const double> x);

}  // namespace scincus::emg
