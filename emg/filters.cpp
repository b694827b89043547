#include "emg/filters.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "core/error.hpp"
#include "core/units.hpp"

namespace scincus::emg {
namespace {

using Complex = std::complex<double>;

std::complex<double> section_response(const Section& s, Complex z_inv) {
  const Complex z2 = z_inv * z_inv;
  return (s.b0 + s.b1 * z_inv + s.b2 * z2) / (1.0 + s.a1 * z_inv + s.a2 * z2);
}

[[noreturn]] void bad_edge(const std::string& field, double value, const std::string& rule) {
  throw core::InputError("", field, core::format_value(value) + " Hz", rule);
}

// Cascade kernel: every section advanced once per sample, so successive sections overlap in the
// pipeline (a section-by-section pass would serialize on each section's feedback latency).
template <int N, bool Reverse>
void cascade(const Section* sec, double* state, double* x, std::size_t n) {
  double z1[N], z2[N];
  Section s[N];
  for (int k = 0; k < N; ++k) {
    s[k] = sec[k];
    z1[k] = state[2 * k];
    z2[k] = state[2 * k + 1];
  }
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = Reverse ? n - 1 - j : j;
    double v = x[i];
    for (int k = 0; k < N; ++k) {
      const double y = s[k].b0 * v + z1[k];
      z1[k] = s[k].b1 * v - s[k].a1 * y + z2[k];
      z2[k] = s[k].b2 * v - s[k].a2 * y;
      v = y;
    }
    x[i] = v;
  }
  for (int k = 0; k < N; ++k) {
    state[2 * k] = z1[k];
    state[2 * k + 1] = z2[k];
  }
}

// Runs the cascade over x (backwards when reverse). Sections are taken in groups of up to four per
// pass: enough to fill the pipeline, few enough to stay in registers.
template <bool Reverse>
void run_cascade(const std::vector<Section>& sections, double* state, double* x, std::size_t n) {
  std::size_t k = 0;
  while (k < sections.size()) {
    const std::size_t group = std::min<std::size_t>(4, sections.size() - k);
    const Section* s = sections.data() + k;
    double* st = state + 2 * k;
    switch (group) {
      case 1:
        cascade<1, Reverse>(s, st, x, n);
        break;
      case 2:
        cascade<2, Reverse>(s, st, x, n);
        break;
      case 3:
        cascade<3, Reverse>(s, st, x, n);
        break;
      default:
        cascade<4, Reverse>(s, st, x, n);
        break;
    }
    k += group;
  }
}

// Sinusoids at given angular frequencies (rad/sample) fitted by least squares to a stretch of
// samples; t counts samples from the stretch's first one. Phasors are advanced by rotation, not
// by sin/cos per sample (the stretch can be seconds long at 10 kHz).
struct Tones {
  std::vector<double> omega, c, s;
  // The fitted sum at t0, t0 + dt, … (count values).
  std::vector<double> samples(double t0, double dt, std::size_t count) const {
    std::vector<double> out(count, 0.0);
    for (std::size_t j = 0; j < omega.size(); ++j) {
      Complex z = std::polar(1.0, omega[j] * t0);
      const Complex step = std::polar(1.0, omega[j] * dt);
      for (std::size_t i = 0; i < count; ++i) {
        out[i] += c[j] * z.real() + s[j] * z.imag();
        z *= step;
      }
    }
    return out;
  }
};

Tones fit_tones(const double* x, std::size_t length, const std::vector<double>& omega) {
  Tones tones;
  // A tone needs about two periods in the stretch to be told from the others and from noise.
  for (double w : omega) {
    if (double(length) * w >= 4.0 * core::kPi) tones.omega.push_back(w);
  }
  const std::size_t m = tones.omega.size();
  tones.c.assign(m, 0.0);
  tones.s.assign(m, 0.0);
  if (m == 0) return tones;
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(Eigen::Index(2 * m), Eigen::Index(2 * m));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(Eigen::Index(2 * m));
  std::vector<double> basis(2 * m);
  std::vector<Complex> z(m, 1.0), step(m);
  for (std::size_t j = 0; j < m; ++j) step[j] = std::polar(1.0, tones.omega[j]);
  for (std::size_t i = 0; i < length; ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      basis[2 * j] = z[j].real();
      basis[2 * j + 1] = z[j].imag();
      z[j] *= step[j];
    }
    for (std::size_t a = 0; a < 2 * m; ++a) {
      rhs[Eigen::Index(a)] += basis[a] * x[i];
      for (std::size_t b = a; b < 2 * m; ++b)
        normal(Eigen::Index(a), Eigen::Index(b)) += basis[a] * basis[b];
    }
  }
  normal = normal.selfadjointView<Eigen::Upper>();
  const Eigen::VectorXd coef = normal.ldlt().solve(rhs);
  for (std::size_t j = 0; j < m; ++j) {
    tones.c[j] = coef[Eigen::Index(2 * j)];
    tones.s[j] = coef[Eigen::Index(2 * j + 1)];
  }
  return tones;
}

}  // namespace

std::complex<double> Sos::response(double f_hz, double fs_hz) const {
  const Complex z_inv = std::polar(1.0, -2.0 * core::kPi * f_hz / fs_hz);
  Complex h = 1.0;
  for (const auto& s : sections) h *= section_response(s, z_inv);
  return h;
}

std::vector<std::complex<double>> Sos::poles() const {
  std::vector<Complex> result;
  for (const auto& s : sections) {
    if (s.a2 == 0.0) {
      if (s.a1 != 0.0) result.push_back(-s.a1);
      continue;
    }
    const Complex disc = std::sqrt(Complex(s.a1 * s.a1 - 4.0 * s.a2, 0.0));
    result.push_back((-s.a1 + disc) / 2.0);
    result.push_back((-s.a1 - disc) / 2.0);
  }
  return result;
}

Sos butterworth(FilterKind kind, int order, double low_hz, double high_hz, double fs_hz,
                const std::string& field) {
  if (!(fs_hz > 0) || !std::isfinite(fs_hz)) {
    throw core::InputError("", "sampling rate", core::format_value(fs_hz), "a positive number");
  }
  if (order < 1 || order > 32) {
    throw core::InputError("", field + " order", std::to_string(order), "between 1 and 32");
  }
  const double nyquist = fs_hz / 2.0;
  auto check_edge = [&](double f) {
    if (!(f > 0) || !std::isfinite(f)) bad_edge(field, f, "a frequency above 0 Hz");
    if (f >= nyquist) {
      bad_edge(field, f,
               "below the Nyquist frequency fs/2 = " + core::format_value(nyquist) +
                   " Hz (the sampling rate is too low for this band)");
    }
  };
  if (kind == FilterKind::bandpass) {
    if (order % 2 != 0) {
      throw core::InputError("", field + " order", std::to_string(order),
                             "an even order for a band-pass (two poles per prototype pole)");
    }
    check_edge(low_hz);
    check_edge(high_hz);
    if (!(low_hz < high_hz)) bad_edge(field, high_hz, "a high edge above the low edge");
  } else if (kind == FilterKind::lowpass) {
    check_edge(high_hz);
  } else {
    check_edge(low_hz);
  }
  const int prototype_order = kind == FilterKind::bandpass ? order / 2 : order;
  const double k2 = 2.0 * fs_hz;
  // Prewarp: the bilinear transform maps analog ω to digital 2·atan(ω/2fs); choosing
  // ω = 2fs·tan(π f/fs) puts the digital edges exactly at f.
  auto warp = [&](double f) { return k2 * std::tan(core::kPi * f / fs_hz); };

  std::vector<Complex> analog;
  for (int k = 1; k <= prototype_order; ++k) {
    const Complex p =
        std::polar(1.0, core::kPi * double(2 * k + prototype_order - 1) / (2.0 * prototype_order));
    if (kind == FilterKind::lowpass) {
      analog.push_back(warp(high_hz) * p);
    } else if (kind == FilterKind::highpass) {
      analog.push_back(warp(low_hz) / p);
    } else {
      const double w1 = warp(low_hz), w2 = warp(high_hz);
      const double bw = w2 - w1, w0sq = w1 * w2;
      const Complex root = std::sqrt(p * p * bw * bw - 4.0 * w0sq);
      analog.push_back((p * bw + root) / 2.0);
      analog.push_back((p * bw - root) / 2.0);
    }
  }
  std::vector<Complex> upper;
  std::vector<double> real;
  for (const Complex s : analog) {
    const Complex z = (k2 + s) / (k2 - s);
    if (std::abs(z.imag()) > 1e-12 * std::abs(z)) {
      if (z.imag() > 0) upper.push_back(z);
    } else {
      real.push_back(z.real());
    }
  }
  std::sort(real.begin(), real.end());
  Sos sos;
  auto zeros_for = [&](Section& s, bool single) {
    if (kind == FilterKind::lowpass) {
      s.b0 = 1;
      s.b1 = single ? 1 : 2;
      s.b2 = single ? 0 : 1;
    } else if (kind == FilterKind::highpass) {
      s.b0 = 1;
      s.b1 = single ? -1 : -2;
      s.b2 = single ? 0 : 1;
    } else {
      s.b0 = 1;
      s.b1 = 0;
      s.b2 = -1;
    }
  };
  for (const Complex z : upper) {
    Section s;
    s.a1 = -2.0 * z.real();
    s.a2 = std::norm(z);
    zeros_for(s, false);
    sos.sections.push_back(s);
  }
  for (std::size_t i = 0; i < real.size(); i += 2) {
    Section s;
    if (i + 1 < real.size()) {
      s.a1 = -(real[i] + real[i + 1]);
      s.a2 = real[i] * real[i + 1];
      zeros_for(s, false);
    } else {
      s.a1 = -real[i];
      s.a2 = 0;
      zeros_for(s, true);
    }
    sos.sections.push_back(s);
  }
  // Unit gain at the passband reference, spread evenly (each section 1 there).
  double f_ref = 0.0;
  if (kind == FilterKind::highpass) f_ref = nyquist;
  if (kind == FilterKind::bandpass) {
    f_ref = fs_hz / core::kPi * std::atan(std::sqrt(warp(low_hz) * warp(high_hz)) / k2);
  }
  const Complex z_inv = std::polar(1.0, -2.0 * core::kPi * f_ref / fs_hz);
  for (auto& s : sos.sections) {
    const double g = 1.0 / std::abs(section_response(s, z_inv));
    s.b0 *= g;
    s.b1 *= g;
    s.b2 *= g;
  }
  return sos;
}

Section notch(double f0_hz, double q, double fs_hz) {
  const double w0 = 2.0 * core::kPi * f0_hz / fs_hz;
  const double bw = w0 / q;
  const double g = 1.0 / (1.0 + std::tan(bw / 2.0));
  Section s;
  s.b0 = g;
  s.b1 = -2.0 * g * std::cos(w0);
  s.b2 = g;
  s.a1 = -2.0 * g * std::cos(w0);
  s.a2 = 2.0 * g - 1.0;
  return s;
}

void sosfilt(const Sos& sos, std::span<double> x, std::span<const double> zi) {
  std::vector<double> state(2 * sos.sections.size(), 0.0);
  if (!zi.empty()) std::copy(zi.begin(), zi.end(), state.begin());
  run_cascade<false>(sos.sections, state.data(), x.data(), x.size());
}

std::vector<double> sosfilt_zi(const Sos& sos) {
  // Steady state of each section under a constant input equal to the previous sections' DC gain.
  std::vector<double> zi;
  double scale = 1.0;
  for (const auto& s : sos.sections) {
    const double gain = (s.b0 + s.b1 + s.b2) / (1.0 + s.a1 + s.a2);
    zi.push_back(scale * (s.b1 + s.b2 - (s.a1 + s.a2) * gain));
    zi.push_back(scale * (s.b2 - s.a2 * gain));
    scale *= gain;
  }
  return zi;
}

int settling_samples(const Sos& sos, double tolerance) {
  double radius = 0.0;
  for (auto p : sos.poles()) radius = std::max(radius, std::abs(p));
  if (radius <= 0.0) return 1;
  if (radius >= 1.0) return 1 << 30;
  return int(std::ceil(std::log(tolerance) / std::log(radius)));
}

void sosfiltfilt(const Sos& sos, std::vector<double>& x, int padlen, Padding padding,
                 std::span<const double> continued_hz, double fs_hz) {
  const std::size_t n = x.size();
  if (n == 0 || sos.sections.empty()) return;
  if (padlen < 0) padlen = 3 * (2 * int(sos.sections.size()) + 1);
  const std::size_t pad = std::min<std::size_t>(std::size_t(padlen), n - 1);
  // The extension lives in two small buffers and the record is filtered in place: no copy of the
  // whole record (a fresh n-sized buffer costs its page faults on every call).
  std::vector<double> head(pad), tail(pad);
  if (pad > 0) {
    std::vector<double> omega;
    for (double f : continued_hz) {
      if (f > 0 && fs_hz > 0 && f < fs_hz / 2) omega.push_back(2.0 * core::kPi * f / fs_hz);
    }
    // Each end: x = s + r over the pad + 1 samples at that end (s the fitted sinusoids); the
    // extension is s continued plus r reflected. Stretch times: the start's runs 0..pad from
    // x[0], the end's 0..pad from x[n-1-pad].
    const Tones start = fit_tones(x.data(), pad + 1, omega);
    const Tones end = fit_tones(x.data() + (n - 1 - pad), pad + 1, omega);
    const auto start_inside = start.samples(0.0, 1.0, pad + 1);         // at x[k], k = 0..pad
    const auto start_outside = start.samples(-1.0, -1.0, pad);          // k = 1..pad before x[0]
    const auto end_inside = end.samples(double(pad), -1.0, pad + 1);    // at x[n-1-k]
    const auto end_outside = end.samples(double(pad) + 1.0, 1.0, pad);  // k = 1..pad after
    const double r0 = x[0] - start_inside[0], r_last = x[n - 1] - end_inside[0];
    const bool odd = padding == Padding::odd;
    for (std::size_t i = 0; i < pad; ++i) {
      const std::size_t k = pad - i;  // this head sample sits k samples before x[0]
      const double r = x[k] - start_inside[k];
      head[i] = (odd ? 2.0 * r0 - r : r) + start_outside[k - 1];
    }
    for (std::size_t i = 0; i < pad; ++i) {
      const std::size_t k = i + 1;  // k samples after x[n-1]
      const double r = x[n - 1 - k] - end_inside[k];
      tail[i] = (odd ? 2.0 * r_last - r : r) + end_outside[k - 1];
    }
  }
  const auto zi = sosfilt_zi(sos);
  std::vector<double> state(zi.size());
  const double first = pad > 0 ? head[0] : x[0];
  for (std::size_t i = 0; i < zi.size(); ++i) state[i] = zi[i] * first;
  run_cascade<false>(sos.sections, state.data(), head.data(), pad);
  run_cascade<false>(sos.sections, state.data(), x.data(), n);
  run_cascade<false>(sos.sections, state.data(), tail.data(), pad);
  const double last = pad > 0 ? tail[pad - 1] : x[n - 1];
  for (std::size_t i = 0; i < zi.size(); ++i) state[i] = zi[i] * last;
  run_cascade<true>(sos.sections, state.data(), tail.data(), pad);
  run_cascade<true>(sos.sections, state.data(), x.data(), n);
}

void sos_to_tf(const Sos& sos, std::vector<double>& b, std::vector<double>& a) {
  b = {1.0};
  a = {1.0};
  auto multiply = [](const std::vector<double>& p, std::array<double, 3> q) {
    std::vector<double> r(p.size() + 2, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = 0; j < 3; ++j) r[i + j] += p[i] * q[j];
    }
    return r;
  };
  for (const auto& s : sos.sections) {
    b = multiply(b, {s.b0, s.b1, s.b2});
    a = multiply(a, {1.0, s.a1, s.a2});
  }
}

std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& a) {
  std::vector<double> c = a;
  while (c.size() > 1 && c.back() == 0.0) c.pop_back();
  const int degree = int(c.size()) - 1;
  if (degree < 1) return {};
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(degree, degree);
  for (int j = 0; j < degree; ++j) companion(0, j) = -c[std::size_t(j + 1)] / c[0];
  for (int i = 1; i < degree; ++i) companion(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
  std::vector<std::complex<double>> roots;
  for (int i = 0; i < degree; ++i) roots.push_back(solver.eigenvalues()[i]);
  return roots;
}

void tf_filter(const std::vector<double>& b, const std::vector<double>& a, std::vector<double>& x) {
  const std::size_t m = std::max(a.size(), b.size());
  std::vector<double> bb(m, 0.0), aa(m, 0.0), z(m, 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) bb[i] = b[i] / a[0];
  for (std::size_t i = 0; i < a.size(); ++i) aa[i] = a[i] / a[0];
  for (auto& v : x) {
    const double in = v;
    const double y = bb[0] * in + z[0];
    for (std::size_t k = 1; k < m; ++k) {
      z[k - 1] = bb[k] * in - aa[k] * y + (k < m - 1 ? z[k] : 0.0);
    }
    v = y;
  }
}

void remove_dc(std::span<double> x) {
  if (x.empty()) return;
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / double(x.size());
  for (auto& v : x) v -= mean;
}

void remove_linear_trend(std::span<double> x) {
  const std::size_t n = x.size();
  if (n < 2) {
    remove_dc(x);
    return;
  }
  const double tc = double(n - 1) / 2.0;
  double sy = 0, sty = 0, stt = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) - tc;
    sy += x[i];
    sty += t * x[i];
    stt += t * t;
  }
  const double mean = sy / double(n), slope = sty / stt;
  for (std::size_t i = 0; i < n; ++i) x[i] -= mean + slope * (double(i) - tc);
}

}  // namespace scincus::emg
