#include "tracking/wave_fit_steps.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <mutex>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/units.hpp"

namespace scincus::tracking::wave_fit_steps {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double> values) {
  if (values.empty()) return kNan;
  const auto middle = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// Robust σ of residuals: 1.4826 × median absolute deviation from zero.
double mad_sigma(const std::vector<double>& residuals) {
  std::vector<double> magnitudes(residuals.size());
  for (std::size_t i = 0; i < residuals.size(); ++i) magnitudes[i] = std::abs(residuals[i]);
  return 1.4826 * median(std::move(magnitudes));
}

// Mean motion from all markers at once: for each lab coordinate q ∈ {x, y},
// q_m(t) = a_m + v_q t + Σ_h (b_hm cos 2πhft + c_hm sin 2πhft), fitted by least squares with each
// marker's own offset and harmonics of f (the material points of an undulating body wobble along
// the body at 2f and its harmonics, and a plain straight-line fit would alias that wobble into the
// speed). With f = 0 it is a straight-line fit per marker with a common slope. Computed from each
// marker's Gram matrix of [basis, t, x, y]: the common slope is Σ⟨t⊥, q⊥⟩ / Σ⟨t⊥, t⊥⟩, ⊥ the
// complement of the marker's basis (Schur complements of the Gram matrix).
MeanMotion pooled_velocity(const std::vector<std::vector<double>>& times,
                           const std::vector<std::vector<double>>& x_values,
                           const std::vector<std::vector<double>>& y_values, double f_hz,
                           int harmonics) {
  const int h_count = f_hz > 0.0 ? std::min(harmonics, 8) : 0;
  const int nb = 1 + 2 * h_count;  // basis columns
  double tt = 0.0, tx = 0.0, ty = 0.0, xx = 0.0, yy = 0.0;
  int n_total = 0, nuisance_total = 0;
  // The basis (1, cos h ωt, sin h ωt) depends on the times only, and markers usually share
  // them: its Gram block and its products with t are computed once per distinct time vector, and
  // per marker only the products with its x and y.
  const std::vector<double>* shared_times = nullptr;
  std::vector<double> basis;  // n × nb
  Eigen::MatrixXd shared_bb(nb, nb);
  Eigen::VectorXd shared_bt(nb);
  double shared_tt = 0.0;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(nb);  // of shared_bb, factored once per time vector
  for (std::size_t m = 0; m < times.size(); ++m) {
    const auto& t = times[m];
    const int n = int(t.size());
    if (n < nb + 2) continue;
    if (!shared_times || *shared_times != t) {
      shared_times = &t;
      basis.assign(std::size_t(n) * std::size_t(nb), 0.0);
      shared_bb.setZero();
      shared_bt.setZero();
      shared_tt = 0.0;
      for (int i = 0; i < n; ++i) {
        double* row = basis.data() + std::size_t(i) * std::size_t(nb);
        row[0] = 1.0;
        const double w = core::kTwoPi * f_hz * t[std::size_t(i)];
        const double c1 = std::cos(w), s1 = std::sin(w);
        double ch = 1.0, sh = 0.0;
        for (int h = 1; h <= h_count; ++h) {  // angle addition: cos, sin of h w
          const double cn = ch * c1 - sh * s1;
          sh = sh * c1 + ch * s1;
          ch = cn;
          row[2 * h - 1] = ch;
          row[2 * h] = sh;
        }
        const Eigen::Map<const Eigen::VectorXd> r(row, nb);
        shared_bb.noalias() += r * r.transpose();
        shared_bt += r * t[std::size_t(i)];
        shared_tt += t[std::size_t(i)] * t[std::size_t(i)];
      }
      ldlt.compute(shared_bb);
    }
    double x_mean = 0.0, y_mean = 0.0;
    for (int i = 0; i < n; ++i) {
      x_mean += x_values[m][std::size_t(i)];
      y_mean += y_values[m][std::size_t(i)];
    }
    x_mean /= n;
    y_mean /= n;
    Eigen::VectorXd bx = Eigen::VectorXd::Zero(nb), by = Eigen::VectorXd::Zero(nb);
    double q_tx = 0.0, q_ty = 0.0, q_xx = 0.0, q_yy = 0.0;
    for (int i = 0; i < n; ++i) {
      const double x = x_values[m][std::size_t(i)] - x_mean;
      const double y = y_values[m][std::size_t(i)] - y_mean;
      const double ti = t[std::size_t(i)];
      const Eigen::Map<const Eigen::VectorXd> r(basis.data() + std::size_t(i) * std::size_t(nb),
                                                nb);
      bx += r * x;
      by += r * y;
      q_tx += ti * x, q_ty += ti * y, q_xx += x * x, q_yy += y * y;
    }
    Eigen::MatrixXd bq(nb, 3);
    bq.col(0) = shared_bt;
    bq.col(1) = bx;
    bq.col(2) = by;
    Eigen::Matrix3d qq;
    qq << shared_tt, q_tx, q_ty, q_tx, q_xx, 0.0, q_ty, 0.0, q_yy;  // x·y unused below
    const Eigen::Matrix3d schur = qq - bq.transpose() * ldlt.solve(bq);
    tt += schur(0, 0);
    tx += schur(0, 1);
    ty += schur(0, 2);
    xx += schur(1, 1);
    yy += schur(2, 2);
    n_total += n;
    nuisance_total += nb;
  }
  MeanMotion result;
  if (!(tt > 0.0)) return result;
  result.x.v = tx / tt;
  result.y.v = ty / tt;
  const int dof = n_total - nuisance_total - 1;
  if (dof > 0) {
    // Residual sums of squares after the common slope: ⟨q⊥, q⊥⟩ − v² ⟨t⊥, t⊥⟩.
    result.x.se = std::sqrt(std::max(0.0, xx - result.x.v * tx) / dof / tt);
    result.y.se = std::sqrt(std::max(0.0, yy - result.y.v * ty) / dof / tt);
  }
  return result;
}

std::mutex& fftw_planner_mutex() {
  static std::mutex mutex;  // FFTW's planner is not thread-safe; execution is
  return mutex;
}

// FFTW plans per (length, count), destroyed at exit (so a leak checker sees none).
struct FftwPlanCache {
  std::map<std::pair<int, int>, fftw_plan> plans;
  FftwPlanCache() = default;
  FftwPlanCache(const FftwPlanCache&) = delete;
  FftwPlanCache& operator=(const FftwPlanCache&) = delete;
  ~FftwPlanCache() {
    for (auto& [size, plan] : plans) fftw_destroy_plan(plan);
  }
};

// Peak of the summed power spectrum of the markers' lateral motion (Hann window, zero-padded),
// refined by Gaussian (log-parabolic) interpolation. series: markers × frames, mean removed,
// 0 where missing.
double spectral_peak_hz(const std::vector<std::vector<double>>& series, int frames, double fps,
                        double min_hz) {
  int n_fft = 1;
  while (n_fft < 4 * frames) n_fft *= 2;
  const int bins = n_fft / 2 + 1;
  const int howmany = int(series.size());
  double* input = fftw_alloc_real(std::size_t(n_fft) * std::size_t(howmany));
  fftw_complex* output = fftw_alloc_complex(std::size_t(bins) * std::size_t(howmany));
  std::fill(input, input + std::size_t(n_fft) * std::size_t(howmany), 0.0);
  for (int m = 0; m < howmany; ++m) {
    for (int i = 0; i < frames; ++i) {
      const double hann = 0.5 - 0.5 * std::cos(core::kTwoPi * (i + 0.5) / frames);
      input[std::size_t(m) * std::size_t(n_fft) + std::size_t(i)] = hann * series[m][i];
    }
  }
  {
    // Plans are kept per (length, count) and executed on these arrays (fftw_alloc_* aligns them
    // as the plan's were): planning costs more than the transform itself at these sizes.
    static FftwPlanCache cache;
    fftw_plan plan = nullptr;
    {
      std::lock_guard<std::mutex> lock(fftw_planner_mutex());
      auto& cached = cache.plans[{n_fft, howmany}];
      if (!cached) {
        cached = fftw_plan_many_dft_r2c(1, &n_fft, howmany, input, nullptr, 1, n_fft, output,
                                        nullptr, 1, bins, FFTW_ESTIMATE);
      }
      plan = cached;
    }
    fftw_execute_dft_r2c(plan, input, output);
  }
  std::vector<double> power(std::size_t(bins), 0.0);
  for (int m = 0; m < howmany; ++m) {
    for (int k = 0; k < bins; ++k) {
      const fftw_complex& z = output[std::size_t(m) * std::size_t(bins) + std::size_t(k)];
      power[std::size_t(k)] += z[0] * z[0] + z[1] * z[1];
    }
  }
  fftw_free(input);
  fftw_free(output);

  const double df = fps / n_fft;
  const int k_min = std::max(1, int(std::ceil(min_hz / df)));
  int best = -1;
  for (int k = k_min; k < bins; ++k) {
    if (best < 0 || power[std::size_t(k)] > power[std::size_t(best)]) best = k;
  }
  if (best < 0 || !(power[std::size_t(best)] > 0.0)) return kNan;
  double delta = 0.0;
  if (best > 0 && best + 1 < bins) {
    const double a = std::log(power[std::size_t(best - 1)] + 1e-300);
    const double b = std::log(power[std::size_t(best)] + 1e-300);
    const double c = std::log(power[std::size_t(best + 1)] + 1e-300);
    const double denominator = a - 2.0 * b + c;
    if (denominator < 0.0) delta = std::clamp(0.5 * (a - c) / denominator, -0.5, 0.5);
  }
  return (best + delta) * df;
}

[[noreturn]] void refuse(const std::string& source, const std::string& field,
                         const std::string& value, const std::string& why) {
  throw core::SolveError(source, field, value, why);
}

// JᵀJ of the wave parameters {A, λ, f, φ} at `parameters`, summed over the frames' cost
// functions (each with the one parameter block; offsets, when fitted, are eliminated inside).
Eigen::Matrix4d wave_information(const std::vector<const ceres::CostFunction*>& frames,
                                 const double* parameters) {
  Eigen::Matrix4d information = Eigen::Matrix4d::Zero();
  std::vector<double> residuals, jacobian;
  for (const auto* cost : frames) {
    const auto n = std::size_t(cost->num_residuals());
    residuals.resize(n);
    jacobian.resize(4 * n);
    const double* blocks[1] = {parameters};
    double* jacobians[1] = {jacobian.data()};
    cost->Evaluate(blocks, residuals.data(), jacobians);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>> J(
        jacobian.data(), Eigen::Index(n), 4);
    information.noalias() += J.transpose() * J;
  }
  return information;
}

// Step 1's mean motion of the markers' lab-frame series, with 4 harmonics of f_hz.
MeanMotion mean_motion(const LabSeries& lab, double f_hz) {
  return pooled_velocity(lab.t_of, lab.x_of, lab.y_of, f_hz, 4);
}

// Lateral series for the FFT (mean removed, 0 where missing); mean_X, when given, receives each
// marker's mean forward position.
std::vector<std::vector<double>> lateral_series(const std::vector<Observation>& observations,
                                                std::size_t n_markers, std::size_t n_frames,
                                                std::vector<double>* mean_X) {
  std::vector<std::vector<double>> series(n_markers, std::vector<double>(n_frames, 0.0));
  std::vector<double> sum_Y(n_markers, 0.0), sum_X(n_markers, 0.0);
  std::vector<int> n(n_markers, 0);
  for (const auto& o : observations) {
    sum_Y[std::size_t(o.marker)] += o.Y;
    sum_X[std::size_t(o.marker)] += o.X;
    ++n[std::size_t(o.marker)];
  }
  for (const auto& o : observations) {
    series[std::size_t(o.marker)][std::size_t(o.frame)] =
        o.Y - sum_Y[std::size_t(o.marker)] / n[std::size_t(o.marker)];
  }
  if (mean_X) {
    mean_X->resize(n_markers);
    for (int j = 0; j < int(n_markers); ++j)
      (*mean_X)[std::size_t(j)] = sum_X[std::size_t(j)] / n[std::size_t(j)];
  }
  return series;
}

// Phase of each marker's lateral motion at f0 against its mean forward position: the slope is
// the wavenumber (Y = A sin(kX + ωt + φ) has phase kX + φ − π/2 in e^{iωt}).
struct PhaseLine {
  double slope = 0.0, intercept = 0.0;
};
PhaseLine phase_against_position(const std::vector<Observation>& observations,
                                 const std::vector<std::vector<double>>& series,
                                 const std::vector<double>& mean_X, const Window& w, double f0) {
  const std::size_t n_frames = w.frames.size(), n_markers = w.markers.size();
  std::vector<std::complex<double>> phasor(n_markers, 0.0);
  {
    // e^{−iωt} depends on the frame only: once per frame, not once per observation.
    std::vector<std::complex<double>> rotation(n_frames);
    for (std::size_t i = 0; i < n_frames; ++i) {
      rotation[i] = std::polar(1.0, -core::kTwoPi * f0 * (w.times_s[i] - w.t_mid));
    }
    for (const auto& o : observations) {
      phasor[std::size_t(o.marker)] +=
          series[std::size_t(o.marker)][std::size_t(o.frame)] * rotation[std::size_t(o.frame)];
    }
  }
  std::vector<int> order(n_markers);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return mean_X[std::size_t(a)] < mean_X[std::size_t(b)]; });
  std::vector<double> phase(n_markers), weight(n_markers);
  double previous = 0.0;
  for (std::size_t r = 0; r < order.size(); ++r) {
    const auto z = phasor[std::size_t(order[r])];
    double angle = std::arg(z);
    if (r > 0) angle += core::kTwoPi * std::round((previous - angle) / core::kTwoPi);
    phase[r] = angle;
    weight[r] = std::abs(z);
    previous = angle;
  }
  double sw = 0, sx = 0, sp = 0, sxx = 0, sxp = 0;
  for (std::size_t r = 0; r < order.size(); ++r) {
    const double x = mean_X[std::size_t(order[r])];
    sw += weight[r];
    sx += weight[r] * x;
    sp += weight[r] * phase[r];
    sxx += weight[r] * x * x;
    sxp += weight[r] * x * phase[r];
  }
  PhaseLine line;
  line.slope = (sw * sxp - sx * sp) / (sw * sxx - sx * sx);
  line.intercept = (sp - line.slope * sx) / sw;
  return line;
}

// The model's residual at one observation and at all of them (in observation order), at its
// current parameters and offsets.
double residual_at(const Observation& o, const WaveModel& model, bool per_frame_offset) {
  const double* parameters = model.parameters;
  const double u = core::kTwoPi * (o.X / parameters[1] + parameters[2] * o.t) + parameters[3];
  return parameters[0] * std::sin(u) +
         (per_frame_offset ? model.offsets[std::size_t(o.frame)] : 0.0) - o.Y;
}
std::vector<double> residuals_now(const std::vector<Observation>& observations,
                                  const WaveModel& model, bool per_frame_offset) {
  std::vector<double> r(observations.size());
  for (std::size_t i = 0; i < observations.size(); ++i)
    r[i] = residual_at(observations[i], model, per_frame_offset);
  return r;
}

ceres::LossFunction* make_loss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::none:
      return nullptr;
    case RobustLoss::huber:
      return new ceres::HuberLoss(scale);
    case RobustLoss::cauchy:
      return new ceres::CauchyLoss(scale);
  }
  return nullptr;
}

void update_offsets(const CeresFit& ceres_fit, WaveModel& model) {
  for (const auto& [cost, frame] : ceres_fit.projected)
    model.offsets[std::size_t(frame)] = cost->offset(model.parameters);
}

// Step 4 (start): A, φ and the offsets at their linear least-squares values for the model's λ and
// f.
void linear_amplitude_phase_offsets(const std::vector<Observation>& observations,
                                    const WaveFitOptions& options, std::size_t n_frames,
                                    WaveModel& model) {
  double* parameters = model.parameters;
  std::vector<double>& offsets = model.offsets;
  // With λ and f from the spectrum, A, φ and the offsets enter linearly:
  // A sin(u0 + φ) + c_t = a sin u0 + b cos u0 + c_t with a = A cos φ, b = A sin φ. Their exact
  // least-squares values (offsets eliminated frame by frame) start the solve near the minimum,
  // so the noise estimate (noise_sigma_at_start) is close to the real one and Ceres needs few
  // iterations.
  std::vector<double> sum_s(n_frames, 0.0), sum_c(n_frames, 0.0), sum_y(n_frames, 0.0);
  std::vector<int> n(n_frames, 0);
  std::vector<double> sines(observations.size()), cosines(observations.size());
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const auto& o = observations[i];
    const double u = core::kTwoPi * (o.X / parameters[1] + parameters[2] * o.t);
    sines[i] = std::sin(u);
    cosines[i] = std::cos(u);
    if (options.per_frame_offset) {
      sum_s[std::size_t(o.frame)] += sines[i];
      sum_c[std::size_t(o.frame)] += cosines[i];
      sum_y[std::size_t(o.frame)] += o.Y;
      ++n[std::size_t(o.frame)];
    }
  }
  double ss = 0, sc = 0, cc = 0, sy = 0, cy = 0;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const auto& o = observations[i];
    double si = sines[i], ci = cosines[i], yi = o.Y;
    if (options.per_frame_offset) {
      const double count_f = n[std::size_t(o.frame)];
      si -= sum_s[std::size_t(o.frame)] / count_f;
      ci -= sum_c[std::size_t(o.frame)] / count_f;
      yi -= sum_y[std::size_t(o.frame)] / count_f;
    }
    ss += si * si;
    sc += si * ci;
    cc += ci * ci;
    sy += si * yi;
    cy += ci * yi;
  }
  const double det = ss * cc - sc * sc;
  if (det > 0.0) {
    const double a = (cc * sy - sc * cy) / det, b = (ss * cy - sc * sy) / det;
    parameters[0] = std::hypot(a, b);
    parameters[3] = std::atan2(b, a);
    if (options.per_frame_offset) {
      for (std::size_t i = 0; i < n_frames; ++i) {
        if (n[i] > 0) offsets[i] = (sum_y[i] - a * sum_s[i] - b * sum_c[i]) / n[i];
      }
    }
  }
}

}  // namespace

// ---- Before step 1: the window ----

Window select_window(const core::MarkerTracks& tracks, const WaveFitOptions& options,
                     const std::string& source) {
  Window w;
  w.fps = tracks.fps;
  for (int f = 0; f < tracks.frames(); ++f) {
    const double t = tracks.time_s(f);
    if (t >= options.start_s - 1e-12 && t <= options.end_s + 1e-12) {
      w.frames.push_back(f);
      w.times_s.push_back(t);
    }
  }
  if (w.frames.size() < 8) {
    refuse(source, "frames", std::to_string(w.frames.size()),
           fmt::format("wave fit needs at least 8 frames in the window [{}, {}] s", options.start_s,
                       std::min(options.end_s, 1e30)));
  }
  for (int m = 0; m < tracks.markers(); ++m) {
    int present = 0;
    for (int f : w.frames) present += tracks.present(f, m);
    if (present >= 8) w.markers.push_back(m);
  }
  if (int(w.markers.size()) < options.min_markers) {
    refuse(source, "markers", std::to_string(w.markers.size()),
           fmt::format("wave fit needs at least {} markers with 8 or more points in the window",
                       options.min_markers));
  }
  w.t_mid = 0.5 * (w.times_s.front() + w.times_s.back());
  w.duration_s = double(w.frames.size()) / w.fps;
  return w;
}

// ---- Step 1: heading and forward speed ----

LabSeries lab_series(const core::MarkerTracks& tracks, const Window& w, const std::string& source) {
  const int frames = int(w.frames.size());
  const int markers = int(w.markers.size());
  const std::size_t n_markers = w.markers.size();
  LabSeries lab;
  auto& t_of = lab.t_of;
  auto& x_of = lab.x_of;
  auto& y_of = lab.y_of;
  t_of.resize(n_markers);
  x_of.resize(n_markers);
  y_of.resize(n_markers);
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  int count = 0;
  for (int j = 0; j < markers; ++j) {
    const int m = w.markers[std::size_t(j)];
    for (int i = 0; i < frames; ++i) {
      const int f = w.frames[std::size_t(i)];
      if (!tracks.present(f, m)) continue;
      t_of[std::size_t(j)].push_back(w.times_s[std::size_t(i)] - w.t_mid);
      x_of[std::size_t(j)].push_back(tracks.x_m(f, m));
      y_of[std::size_t(j)].push_back(tracks.y_m(f, m));
      origin += Eigen::Vector2d(tracks.x_m(f, m), tracks.y_m(f, m));
      ++count;
    }
  }
  origin /= double(count);
  lab.origin = origin;

  // Body axis: from the most tailward to the most snoutward marker's mean position.
  auto mean_of = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
  };
  const Eigen::Vector2d head(mean_of(x_of.front()), mean_of(y_of.front()));
  const Eigen::Vector2d tail(mean_of(x_of.back()), mean_of(y_of.back()));
  Eigen::Vector2d body_axis = head - tail;
  const double body_span = body_axis.norm();
  if (!(body_span > 0.0)) {
    refuse(source, "markers", "coincident", "the markers' mean positions do not span a body");
  }
  body_axis /= body_span;
  lab.body_axis = body_axis;
  lab.body_span = body_span;
  return lab;
}

Travel heading_and_speed(const LabSeries& lab, const Window& w, double f_hz) {
  Travel travel;
  travel.motion = mean_motion(lab, f_hz);
  const Eigen::Vector2d v(travel.motion.x.v, travel.motion.y.v);
  // A body that barely moves (less than a tenth of its span over the window) or moves tail
  // first has no useful direction of travel: the body axis serves instead.
  if (v.norm() * w.duration_s < 0.1 * lab.body_span || v.dot(lab.body_axis) <= 0.0) {
    travel.heading_rad = std::atan2(lab.body_axis.y(), lab.body_axis.x());
  } else {
    travel.heading_rad = std::atan2(v.y(), v.x());
  }
  return travel;
}

// ---- Step 2: co-moving coordinates ----

std::vector<Observation> co_moving(const core::MarkerTracks& tracks, const Window& w,
                                   const LabSeries& lab, const Travel& travel) {
  const Eigen::Vector2d& origin = lab.origin;
  const double vx_lab = travel.motion.x.v, vy_lab = travel.motion.y.v;
  std::vector<Observation> observations;
  observations.reserve(w.frames.size() * w.markers.size());
  const double c = std::cos(travel.heading_rad), s = std::sin(travel.heading_rad);
  for (int i = 0; i < int(w.frames.size()); ++i) {
    const int f = w.frames[std::size_t(i)];
    const double t = w.times_s[std::size_t(i)] - w.t_mid;
    for (int j = 0; j < int(w.markers.size()); ++j) {
      const int m = w.markers[std::size_t(j)];
      if (!tracks.present(f, m)) continue;
      const double dx = tracks.x_m(f, m) - origin.x() - vx_lab * t;
      const double dy = tracks.y_m(f, m) - origin.y() - vy_lab * t;
      observations.push_back({i, j, t, c * dx + s * dy, -s * dx + c * dy});
    }
  }
  return observations;
}

// ---- Step 3: initial f by FFT, λ from the phase slope, A from the RMS ----

double initial_frequency(const std::vector<Observation>& observations, const Window& w,
                         const WaveFitOptions& options, const std::string& source) {
  double f0 = options.initial_f_hz;
  if (std::isnan(f0)) {
    f0 = spectral_peak_hz(lateral_series(observations, w.markers.size(), w.frames.size(), nullptr),
                          int(w.frames.size()), w.fps, 0.5 / w.duration_s);
  }
  if (!std::isfinite(f0)) {
    refuse(source, "f", "no lateral motion", "the markers do not undulate; f is not determined");
  }
  return f0;
}

void refuse_undetermined_frequency(double f0, const Window& w, const WaveFitOptions& options,
                                   const std::string& source) {
  const double nyquist = 0.5 * w.fps;
  if (f0 * w.duration_s < options.min_cycles) {
    refuse(source, "f", fmt::format("{:.4g} Hz", f0),
           fmt::format("{:.3g} cycles in {:.4g} s of data; at least {} are needed to determine f",
                       f0 * w.duration_s, w.duration_s, options.min_cycles));
  }
  if (f0 > options.max_nyquist_fraction * nyquist) {
    refuse(source, "f", fmt::format("{:.4g} Hz", f0),
           fmt::format("at or above {} of the Nyquist frequency {:.4g} Hz: the frame rate is too "
                       "low to determine f",
                       options.max_nyquist_fraction, nyquist));
  }
}

InitialGuess initial_wavelength_and_amplitude(const std::vector<Observation>& observations,
                                              const Window& w, double f0,
                                              const WaveFitOptions& options,
                                              const std::string& source) {
  std::vector<double> mean_X;
  const auto series = lateral_series(observations, w.markers.size(), w.frames.size(), &mean_X);
  const PhaseLine line = phase_against_position(observations, series, mean_X, w, f0);
  const double slope = line.slope;
  double lambda0 = options.initial_lambda_m;
  if (std::isnan(lambda0)) lambda0 = core::kTwoPi / std::abs(slope);
  // A negative slope means the wave runs snoutward in the co-moving frame: f < 0 with λ > 0.
  const double direction = slope < 0.0 ? -1.0 : 1.0;
  const double f_signed = direction * f0;
  const double x_span = *std::max_element(mean_X.begin(), mean_X.end()) -
                        *std::min_element(mean_X.begin(), mean_X.end());
  if (!std::isfinite(lambda0) || x_span < options.min_wavelength_fraction * lambda0) {
    refuse(source, "lambda", fmt::format("{:.4g} m", lambda0),
           fmt::format("the markers span {:.3g} of a wavelength; at least {:.3g} is needed to "
                       "determine it",
                       x_span / lambda0, options.min_wavelength_fraction));
  }
  double sum_sq = 0.0;
  for (const auto& row : series)
    for (double y : row) sum_sq += y * y;
  const double amplitude0 = std::sqrt(2.0 * sum_sq / double(observations.size()));
  InitialGuess guess;
  guess.f_hz = f_signed;
  guess.lambda_m = lambda0;
  guess.amplitude_m = amplitude0;
  guess.direction = direction;
  guess.intercept = line.intercept;
  guess.x_span_m = x_span;
  return guess;
}

// ---- Step 4: the Ceres fit ----

WaveModel start_model(const InitialGuess& guess, std::vector<Observation>& observations,
                      const WaveFitOptions& options, std::size_t n_frames) {
  const double direction = guess.direction, amplitude0 = guess.amplitude_m;
  const double lambda0 = guess.lambda_m, f_signed = guess.f_hz, intercept = guess.intercept;
  WaveModel model;
  double* parameters = model.parameters;
  // sin(−u) = −sin(u): a snoutward wave flips the signs of A, f and φ together.
  parameters[0] = direction * amplitude0;
  parameters[1] = lambda0;
  parameters[2] = f_signed;
  parameters[3] = direction * (intercept + 0.5 * core::kPi);
  model.offsets.assign(n_frames, 0.0);
  // Centre the forward coordinate: φ then refers to the body's middle, which decorrelates it
  // from λ.
  {
    double X_mean = 0.0;
    for (const auto& o : observations) X_mean += o.X;
    X_mean /= double(observations.size());
    for (auto& o : observations) o.X -= X_mean;
    parameters[3] += core::kTwoPi * X_mean / lambda0;
  }
  linear_amplitude_phase_offsets(observations, options, n_frames, model);
  return model;
}

double noise_sigma_at_start(const std::vector<Observation>& observations, const WaveModel& model,
                            const WaveFitOptions& options, double amplitude0) {
  return std::max(mad_sigma(residuals_now(observations, model, options.per_frame_offset)),
                  1e-12 * std::abs(amplitude0) + 1e-300);
}

CeresFit::CeresFit(const WaveFitOptions& options, double noise_sigma)
    : sigma(noise_sigma),
      loss(make_loss(options.loss, options.loss_scale_sigma * noise_sigma), ceres::TAKE_OWNERSHIP) {
}

void add_frame_residuals(CeresFit& ceres_fit, const std::vector<Observation>& observations,
                         WaveModel& model, const WaveFitOptions& options) {
  const ceres::LossFunction* loss_used =
      options.loss == RobustLoss::none ? nullptr : &ceres_fit.loss;
  // One residual block per frame (observations are in frame order).
  std::size_t i = 0;
  while (i < observations.size()) {
    const int frame = observations[i].frame;
    std::vector<double> X, Y;
    const double t = observations[i].t;
    for (; i < observations.size() && observations[i].frame == frame; ++i) {
      X.push_back(observations[i].X);
      Y.push_back(observations[i].Y);
    }
    ceres::CostFunction* cost = nullptr;
    if (options.per_frame_offset) {
      auto* frame_cost = new ProjectedFrameWaveResidual(t, std::move(X), std::move(Y), loss_used);
      ceres_fit.projected.emplace_back(frame_cost, frame);
      cost = frame_cost;
    } else {
      cost = new FrameWaveResidual(t, std::move(X), std::move(Y), false, loss_used);
    }
    ceres_fit.frame_costs.push_back(cost);
    ceres_fit.problem.AddResidualBlock(cost, nullptr, model.parameters);
  }
}

void solve(CeresFit& ceres_fit, WaveModel& model, const std::vector<Observation>& observations,
           const WaveFitOptions& options) {
  ceres::Solver::Options solver;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  solver.num_threads = 1;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.gradient_tolerance = 1e-14;
  // The reduced problem has 4 parameters: the 4 × 4 normal equations are far cheaper than a
  // Householder QR of the 5000 × 4 Jacobian, and well conditioned with φ referred to the body's
  // middle (see the centring in start_model).
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  ceres::Solver::Summary& summary = ceres_fit.summary;
  ceres::Solve(solver, &ceres_fit.problem, &summary);
  update_offsets(ceres_fit, model);
  int iterations = int(summary.iterations.size());
  bool usable = summary.IsSolutionUsable();
  // The residuals at the solution, kept for R² (the sign canonicalization leaves them
  // unchanged), so the 5000 sines are not evaluated twice.
  auto r = residuals_now(observations, model, options.per_frame_offset);
  if (usable && options.loss != RobustLoss::none) {
    // The noise estimate at the initial guess includes the guess's misfit; re-estimate it at the
    // solution and polish once when it changed much, so the loss scale tracks the real noise.
    double& sigma = ceres_fit.sigma;
    const double sigma_fit = mad_sigma(r);
    if (sigma_fit > 0.0 && (sigma_fit < 0.5 * sigma || sigma_fit > 2.0 * sigma)) {
      sigma = sigma_fit;
      ceres_fit.loss.Reset(make_loss(options.loss, options.loss_scale_sigma * sigma),
                           ceres::TAKE_OWNERSHIP);
      ceres::Solve(solver, &ceres_fit.problem, &summary);
      update_offsets(ceres_fit, model);
      r = residuals_now(observations, model, options.per_frame_offset);
      iterations += int(summary.iterations.size());
      usable = summary.IsSolutionUsable();
    }
  }
  ceres_fit.iterations = iterations;
  ceres_fit.usable = usable;
  ceres_fit.residuals = std::move(r);
}

void canonicalize_signs(WaveModel& model) {
  double* parameters = model.parameters;
  // Canonical signs: A > 0, λ > 0.
  if (parameters[1] < 0.0) {
    parameters[1] = -parameters[1];
    parameters[2] = -parameters[2];
    parameters[3] = -parameters[3];
    parameters[0] = -parameters[0];
  }
  if (parameters[0] < 0.0) {
    parameters[0] = -parameters[0];
    parameters[3] += core::kPi;
  }
  parameters[3] = std::remainder(parameters[3], core::kTwoPi);
}

void refuse_undetermined_fit(const WaveModel& model, bool usable, const Window& w,
                             const InitialGuess& guess, const WaveFitOptions& options,
                             const std::string& source) {
  const double lambda = model.parameters[1], f = model.parameters[2];
  const double nyquist = 0.5 * w.fps;
  const double x_span = guess.x_span_m;
  if (usable && std::isfinite(f) && std::isfinite(lambda)) {
    if (std::abs(f) * w.duration_s < options.min_cycles) {
      refuse(source, "f", fmt::format("{:.4g} Hz", f),
             fmt::format("{:.3g} cycles in {:.4g} s of data; at least {} are needed to determine f",
                         std::abs(f) * w.duration_s, w.duration_s, options.min_cycles));
    }
    if (std::abs(f) > options.max_nyquist_fraction * nyquist) {
      refuse(source, "f", fmt::format("{:.4g} Hz", f),
             fmt::format("at or above {} of the Nyquist frequency {:.4g} Hz",
                         options.max_nyquist_fraction, nyquist));
    }
    if (x_span < options.min_wavelength_fraction * lambda) {
      refuse(source, "lambda", fmt::format("{:.4g} m", lambda),
             fmt::format("the markers span {:.3g} of the fitted wavelength; at least {:.3g} is "
                         "needed to determine it",
                         x_span / lambda, options.min_wavelength_fraction));
    }
  }
}

// ---- Step 5: R² and standard errors; the derived quantities and the termination ----

double goodness_of_fit(const std::vector<Observation>& observations,
                       const std::vector<double>& residuals, const WaveFitOptions& options,
                       std::size_t n_frames, WaveFit& fit) {
  const std::vector<double>& r = residuals;
  const int frames = int(n_frames);
  // R², overall and per frame (per-frame mean as the baseline).
  std::vector<double> frame_sum(n_frames, 0.0), frame_ss_res(n_frames, 0.0),
      frame_ss_tot(n_frames, 0.0);
  std::vector<int> frame_n(n_frames, 0);
  for (const auto& o : observations) {
    frame_sum[std::size_t(o.frame)] += o.Y;
    ++frame_n[std::size_t(o.frame)];
  }
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const auto& o = observations[i];
    const double mean = frame_sum[std::size_t(o.frame)] / frame_n[std::size_t(o.frame)];
    frame_ss_res[std::size_t(o.frame)] += r[i] * r[i];
    frame_ss_tot[std::size_t(o.frame)] += (o.Y - mean) * (o.Y - mean);
  }
  fit.r2_per_frame.assign(n_frames, kNan);
  for (int i = 0; i < frames; ++i) {
    ss_res += frame_ss_res[std::size_t(i)];
    ss_tot += frame_ss_tot[std::size_t(i)];
    if (frame_n[std::size_t(i)] >= 3 && frame_ss_tot[std::size_t(i)] > 0.0) {
      fit.r2_per_frame[std::size_t(i)] =
          1.0 - frame_ss_res[std::size_t(i)] / frame_ss_tot[std::size_t(i)];
    }
  }
  const double r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : kNan;
  fit.noise_sigma_m = mad_sigma(r);
  {
    double inlying = 0.0;
    int n_in = 0;
    for (double value : r) {
      if (std::abs(value) <= options.loss_scale_sigma * fit.noise_sigma_m) {
        inlying += value * value;
        ++n_in;
      }
    }
    fit.residual_rms_m = n_in ? std::sqrt(inlying / n_in) : kNan;
  }
  return r2;
}

StandardErrors standard_errors(const CeresFit& ceres_fit, const WaveModel& model,
                               const WaveFitOptions& options, int observations, int frames) {
  StandardErrors result;
  Eigen::Matrix4d& covariance = result.covariance;
  covariance = Eigen::Matrix4d::Constant(kNan);
  std::string& se_note = result.note;
  const int dof = observations - 4 - (options.per_frame_offset ? frames : 0);
  if (!options.standard_errors) {
    se_note = "standard errors not requested";
  } else if (!ceres_fit.usable) {
    se_note = "no standard errors: the solve failed";
  } else if (dof <= 0) {
    se_note = "no standard errors: no residual degrees of freedom";
  } else {
    // (JᵀJ)⁻¹ of the wave parameters. With per-frame offsets the Jacobian is the projected one
    // (wave_residual.hpp), whose JᵀJ is the Schur complement of the joint JᵀJ: the wave block of
    // the joint covariance, without forming the 5000 × 504 Jacobian ceres::Covariance would.
    const Eigen::Matrix4d information = wave_information(ceres_fit.frame_costs, model.parameters);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(information);
    const double largest = eigen.eigenvalues().maxCoeff();
    if (eigen.info() == Eigen::Success && largest > 0.0 &&
        eigen.eigenvalues().minCoeff() > 1e-12 * largest) {
      // Residual variance: 2 × Ceres's cost (½ Σ r̃²) over the degrees of freedom.
      const double variance = 2.0 * ceres_fit.summary.final_cost / dof;
      covariance = information.inverse() * variance;
      result.ok = covariance.allFinite() && (covariance.diagonal().array() >= 0).all();
      if (!result.ok) se_note = "no standard errors: the covariance is not finite";
    } else {
      se_note =
          "no standard errors: the Jacobian is rank deficient (a parameter is not determined)";
    }
  }
  if (!result.ok) covariance = Eigen::Matrix4d::Constant(kNan);
  return result;
}

void derive_wave_parameters(const LabSeries& lab, const Travel& travel, const WaveModel& model,
                            const Eigen::Matrix4d& covariance, double r2, const Window& w,
                            WaveFit& fit) {
  const double A = model.parameters[0], lambda = model.parameters[1], f = model.parameters[2];
  const double heading = travel.heading_rad;
  // The forward speed is re-estimated with the fitted f, which removes the wobble at its
  // harmonics exactly.
  const MeanMotion final_motion = mean_motion(lab, std::abs(f));
  const Velocity &vx_final = final_motion.x, &vy_final = final_motion.y;
  const double c = std::cos(heading), s = std::sin(heading);
  const double v_x = c * vx_final.v + s * vy_final.v;
  const double v_x_se = std::hypot(c * vx_final.se, s * vy_final.se);
  const double v_w = lambda * f;
  const double rel_l = std::sqrt(covariance(1, 1)) / lambda;
  const double rel_f = std::sqrt(covariance(2, 2)) / std::abs(f);
  const double rel_lf = covariance(1, 2) / (lambda * f);
  const double rel_vw = std::sqrt(std::max(0.0, rel_l * rel_l + rel_f * rel_f + 2.0 * rel_lf));
  const double eta = v_x / v_w;
  const double rel_vx = v_x_se / std::abs(v_x);
  auto& wave = fit.wave;
  wave.amplitude_m = {A, std::sqrt(covariance(0, 0))};
  wave.lambda_m = {lambda, std::sqrt(covariance(1, 1))};
  wave.f_hz = {f, std::sqrt(covariance(2, 2))};
  wave.v_w_m_s = {v_w, std::abs(v_w) * rel_vw};
  wave.v_x_m_s = {v_x, fit.standard_errors_ok ? v_x_se : kNan};
  // v_x's error is independent of the lateral fit's (different coordinates of the data).
  wave.eta = {eta, std::abs(eta) * std::sqrt(rel_vw * rel_vw + rel_vx * rel_vx)};
  const double rel_a = std::sqrt(covariance(0, 0)) / A;
  const double rel_al = covariance(0, 1) / (A * lambda);
  wave.a_over_lambda = {
      A / lambda,
      (A / lambda) * std::sqrt(std::max(0.0, rel_a * rel_a + rel_l * rel_l - 2.0 * rel_al))};
  wave.r2 = r2;
  wave.frames = int(w.frames.size());
  wave.markers = int(w.markers.size());
}

void set_termination(const CeresFit& ceres_fit, const WaveFitOptions& options,
                     const std::string& se_note, WaveFit& fit) {
  const ceres::Solver::Summary& summary = ceres_fit.summary;
  const int iterations = ceres_fit.iterations;
  const double A = fit.wave.amplitude_m.value, lambda = fit.wave.lambda_m.value,
               f = fit.wave.f_hz.value, v_x = fit.wave.v_x_m_s.value, r2 = fit.wave.r2;
  const bool finite = std::isfinite(A) && std::isfinite(lambda) && std::isfinite(f) &&
                      std::isfinite(v_x) && std::isfinite(r2);
  if (!ceres_fit.usable || !finite) {
    fit.termination = WaveFit::Termination::not_converged;
    fit.message = fmt::format("wave fit did not converge: {}", summary.message);
  } else if (summary.termination_type == ceres::NO_CONVERGENCE) {
    fit.termination = WaveFit::Termination::not_converged;
    fit.message = fmt::format(
        "wave fit stopped after {} iterations without converging "
        "(max_iterations); R^2 = {:.4f}",
        iterations, r2);
  } else if (!(r2 >= options.min_r2)) {
    fit.termination = WaveFit::Termination::poor_fit;
    fit.message = fmt::format(
        "wave fit converged to a poor fit: R^2 = {:.4f} < min_r2 = {} (a local minimum from a bad "
        "initial guess, or markers that do not follow a travelling sine wave)",
        r2, options.min_r2);
  } else {
    fit.termination = WaveFit::Termination::converged;
    fit.message = fmt::format("converged in {} iterations; R^2 = {:.4f}", iterations, r2);
  }
  if (f < 0.0) fit.message += "; the wave travels snoutward (f < 0)";
  if (!se_note.empty()) fit.message += "; " + se_note;
}

}  // namespace scincus::tracking::wave_fit_steps
