#include "emg/edge_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/thread_scratch.hpp"

namespace scincus::emg {
namespace {

// Each function's buffers, one set per thread (core/thread_scratch.hpp).
struct ChangePointScratch {
  std::vector<double> prefix_sq;
};
struct RampScratch {
  std::vector<double> sq, prefix, block_sq, score, u;
};
struct PassScratch {
  std::vector<double> segment;
};

}  // namespace

std::size_t variance_change_point(std::span<const double> x, double sigma0_sq, bool rest_first,
                                  bool& at_bound, std::size_t block) {
  at_bound = false;
  const std::size_t n = x.size();
  if (n <= 4 || !(sigma0_sq > 0)) return no_change_point;
  block = std::max<std::size_t>(1, block);
  std::vector<double>& prefix_sq = core::thread_scratch<ChangePointScratch>().prefix_sq;
  prefix_sq.assign(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix_sq[i + 1] = prefix_sq[i] + x[i] * x[i];
  const double log_s0 = std::log(sigma0_sq);
  // Gaussian log-likelihood with the change at k: the rest side −½(S/σ0² + m·log σ0²), the active
  // side at its own estimate v = S/m, −½·m·(log v + 1). The "+1" depends on where the change is:
  // without it every sample moved to the active side gains ½ and the estimate drifts early at
  // low SNR. −inf where the active side is not above the rest.
  auto likelihood = [&](std::size_t k) {
    const double s_before = prefix_sq[k], s_after = prefix_sq[n] - prefix_sq[k];
    const double m_rest = double(rest_first ? k : n - k), m_active = double(n) - m_rest;
    const double v = (rest_first ? s_after : s_before) / m_active;
    if (!(v > sigma0_sq)) return -std::numeric_limits<double>::infinity();
    return -0.5 * ((rest_first ? s_before : s_after) / sigma0_sq + m_rest * log_s0) -
           0.5 * m_active * (std::log(v) + 1);
  };
  double best = -std::numeric_limits<double>::infinity();
  std::size_t best_k = no_change_point;
  auto consider = [&](std::size_t k) {
    const double ll = likelihood(k);
    if (ll > best) {
      best = ll;
      best_k = k;
    }
  };
  // Every block-th candidate, then every sample within a block of the best (the likelihood is
  // smooth on that scale; a logarithm per candidate is most of the cost).
  for (std::size_t k = 2; k + 2 <= n; k += block) consider(k);
  if (best_k != no_change_point && block > 1) {
    const std::size_t centre = best_k;
    const std::size_t lo = std::max<std::size_t>(2, centre > block ? centre - block + 1 : 0);
    for (std::size_t k = lo; k + 2 <= n && k < centre + block; ++k) consider(k);
  }
  if (best_k != no_change_point && (best_k == 2 || best_k + 2 == n)) at_bound = true;
  return best_k;
}

RiseModel make_rise_model(const Sos& sos, double fs_hz) {
  RiseModel model;
  model.block = std::size_t(std::max(1L, std::lround(rise_block_ms * 1e-3 * fs_hz)));
  const std::vector<double> spread = power_response(sos);
  for (double ms : rise_lengths_ms) {
    const std::size_t rise = std::size_t(std::lround(ms * 1e-3 * fs_hz));
    if (!model.rises.empty() && rise == model.rises.back()) continue;
    // The input's power rise (0 before the start, ((t + ½)/L)² during it, 1 after), convolved
    // with the pass's normalized |h|²: the output's expected power over its first `span` samples.
    const std::size_t span = rise + spread.size() - 1;
    std::vector<double> profile(span, 0.0);
    for (std::size_t j = 0; j < span; ++j) {
      for (std::size_t tau = 0; tau < spread.size() && tau <= j; ++tau) {
        const std::size_t t = j - tau;
        const double shape = t < rise ? (double(t) + 0.5) / double(rise) : 1.0;
        profile[j] += spread[tau] * shape * shape;
      }
    }
    std::vector<double> blocks((span + model.block - 1) / model.block, 0.0);
    for (std::size_t j = 0; j < blocks.size() * model.block; ++j) {
      blocks[j / model.block] += (j < span ? profile[j] : 1.0) / double(model.block);
    }
    model.rises.push_back(rise);
    model.profile.push_back(std::move(profile));
    model.block_profile.push_back(std::move(blocks));
  }
  return model;
}

std::size_t ramp_start(std::span<const double> x, double sigma0_sq, bool rest_first,
                       std::size_t step_k, const RiseModel& model) {
  const std::size_t n = x.size(), b = model.block;
  if (step_k == no_change_point || step_k >= n || !(sigma0_sq > 0) || model.rises.empty()) {
    return step_k;
  }
  // Squares in onset orientation (rest first; an offset's window is read backwards).
  RampScratch& work = core::thread_scratch<RampScratch>();
  std::vector<double>&sq = work.sq, &prefix = work.prefix, &block_sq = work.block_sq,
  &score = work.score;
  sq.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = rest_first ? x[i] : x[n - 1 - i];
    sq[i] = v * v;
  }
  const std::size_t step = rest_first ? step_k : n - step_k;
  prefix.assign(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + sq[i];
  const double active = (prefix[n] - prefix[step]) / double(n - step);
  const double a2 = active - sigma0_sq;
  if (!(a2 > 0)) return step_k;
  // A sample of variance σ0² + A²·p gains x²·u − c in log-likelihood over the rest model, with
  // u = ½(1/σ0² − 1/(σ0² + A²·p)) and c = ½·log(1 + ρ·p), ρ = A²/σ0².
  auto u_of = [&](double p) { return 0.5 * (1.0 / sigma0_sq - 1.0 / (sigma0_sq + a2 * p)); };
  const double ratio = a2 / sigma0_sq;
  const double u_active = u_of(1.0), c_active = 0.5 * std::log1p(ratio);
  auto tail = [&](std::size_t from) {  // the active samples from `from` on
    return (prefix[n] - prefix[from]) * u_active - double(n - from) * c_active;
  };
  // Coarse: starts on blocks of b samples aligned with the step estimate, the profile averaged
  // per block (the likelihood of a block's sum of squares at its mean variance).
  const std::size_t origin = step % b;
  block_sq.resize((n - origin) / b);
  for (std::size_t i = 0; i < block_sq.size(); ++i) {
    block_sq[i] = prefix[origin + (i + 1) * b] - prefix[origin + i * b];
  }
  const std::size_t step_block = (step - origin) / b;
  double best = -std::numeric_limits<double>::infinity();
  std::size_t best_k = step, best_rise = 0;
  for (std::size_t r = 0; r < model.rises.size(); ++r) {
    const auto& profile = model.block_profile[r];
    const std::size_t blocks = profile.size();
    if ((step_block + blocks) * b + origin > n) break;
    const std::size_t first = step_block > blocks ? step_block - blocks : 0;
    const std::size_t count = step_block - first + 1;
    score.resize(count);
    for (std::size_t m = 0; m < count; ++m) score[m] = tail(origin + (first + m + blocks) * b);
    // Σ c over the rise, as logs of products of eight factors (1 + ρ·p ≤ 1 + ρ each: no overflow
    // below ρ = 1e38): an eighth of the logarithms, which otherwise cost as much as the search.
    double c_sum = 0.0, product = 1.0;
    for (std::size_t j = 0; j < blocks; ++j) {
      product *= 1.0 + ratio * profile[j];
      if (j % 8 == 7 || j + 1 == blocks) {
        c_sum += 0.5 * std::log(product);
        product = 1.0;
      }
    }
    for (std::size_t j = 0; j < blocks; ++j) {
      const double u = u_of(profile[j]);
      const double* in = block_sq.data() + first + j;
      for (std::size_t m = 0; m < count; ++m) score[m] += in[m] * u;  // vectorizes over m
    }
    for (std::size_t m = 0; m < count; ++m) {
      const std::size_t k = origin + (first + m) * b;
      if (k >= 2 && score[m] - double(b) * c_sum > best) {
        best = score[m] - double(b) * c_sum;
        best_k = k;
        best_rise = r;
      }
    }
  }
  // Fine: every sample within a block of the coarse start, at the best rise, per sample.
  if (b > 1) {
    const auto& profile = model.profile[best_rise];
    const std::size_t span = profile.size();
    // One rise: the log terms are the same for every start and drop out of the comparison.
    std::vector<double>& u = work.u;
    u.resize(span);
    for (std::size_t j = 0; j < span; ++j) u[j] = u_of(profile[j]);
    const std::size_t lo = std::max<std::size_t>(2, best_k > b ? best_k - b + 1 : 0);
    const std::size_t hi = std::min(step, best_k + b - 1);
    double fine_best = -std::numeric_limits<double>::infinity();
    for (std::size_t k = lo; k <= hi && k + span <= n; ++k) {
      double value = tail(k + span);
      for (std::size_t j = 0; j < span; ++j) value += sq[k + j] * u[j];
      if (value > fine_best) {
        fine_best = value;
        best_k = k;
      }
    }
  }
  return rest_first ? best_k : n - best_k;
}

std::vector<double> power_response(const Sos& sos, double fraction) {
  std::vector<double> h(std::size_t(std::max(1, settling_samples(sos, 1e-6))), 0.0);
  h[0] = 1.0;
  sosfilt(sos, h);
  double total = 0.0;
  for (double& v : h) total += (v *= v);
  double sum = 0.0;
  std::size_t length = h.size();
  for (std::size_t i = 0; i < h.size(); ++i) {
    sum += h[i];
    if (sum >= fraction * total) {
      length = i + 1;
      break;
    }
  }
  h.resize(length);
  for (double& v : h) v /= sum;
  return h;
}

void one_sided_pass(std::span<const double> conditioned, std::size_t lo, std::size_t hi,
                    const Sos& sos, std::size_t lead, PassDirection direction,
                    std::vector<double>& out) {
  std::vector<double>& segment = core::thread_scratch<PassScratch>().segment;
  const std::size_t n = conditioned.size();
  hi = std::min(hi, n);
  lo = std::min(lo, hi);
  if (direction == PassDirection::causal) {
    const std::size_t from = lo > lead ? lo - lead : 0;
    segment.assign(conditioned.begin() + std::ptrdiff_t(from),
                   conditioned.begin() + std::ptrdiff_t(hi));
  } else {
    const std::size_t to = std::min(n, hi + lead);
    segment.assign(conditioned.rbegin() + std::ptrdiff_t(n - to),
                   conditioned.rbegin() + std::ptrdiff_t(n - lo));
  }
  if (!segment.empty()) {
    auto zi = sosfilt_zi(sos);
    for (double& z : zi) z *= segment.front();
    sosfilt(sos, segment, zi);
  }
  const std::size_t count = hi - lo;
  out.resize(count);
  if (direction == PassDirection::causal) {
    std::copy(segment.end() - std::ptrdiff_t(count), segment.end(), out.begin());
  } else {
    // The reversed pass ends at lo: its last `count` samples, back in time order.
    std::reverse_copy(segment.end() - std::ptrdiff_t(count), segment.end(), out.begin());
  }
}

}  // namespace scincus::emg
