#!/usr/bin/env python3
"""Binding overhead and a plain numpy/scipy comparison, on one trial file (the sample trial's
analysis, which holds its tracks and EMG).

1. scincus.fit_wave and scincus.emg_bursts against the same library calls from C++
   (binding_overhead_bench, Google Benchmark), measured alike and interleaved: each round runs
   the C++ bench once (one Google Benchmark run of each call: the mean time per call over the
   iterations it chose) and the Python calls for the same number of iterations (the mean time
   per call), in alternating order. Reported: the median over rounds of each, and the overhead as
   the ratio of the medians (with the median of the per-round ratios).
2. scincus.emg_bursts against a plain numpy/scipy rest-threshold detector on the same array:
   time, and the onset error of each against the trial's true bursts (/truth/emg_bursts).

Usage (from the repository root, after building scincus_python and binding_overhead_bench, and
`scincus analyze` on the sample trial into out/sample, as scripts/demo.sh does):
  PYTHONPATH=build/python python3 bench/python/binding_overhead.py \
      out/sample/results.h5 build/python/binding_overhead_bench [rounds]
"""
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np
import scipy.signal

import scincus


def median_time(call, repeats):
    call()  # warm: first-touch allocations, FFTW plans
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def cpp_round(bench, trial, min_time_s):
    """One Google Benchmark run of each C++ call: name -> (mean wall s per call, mean CPU s per
    call of the calling thread, iterations)."""
    output = subprocess.run(
        [bench, f"--benchmark_min_time={min_time_s}", "--benchmark_format=json"],
        check=True, capture_output=True, text=True,
        env={**os.environ, "SCINCUS_BENCH_TRIAL": trial}).stdout
    result = {}
    for b in json.loads(output)["benchmarks"]:
        scale = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}[b["time_unit"]]
        result[b["run_name"]] = (b["real_time"] * scale, b["cpu_time"] * scale,
                                 int(b["iterations"]))
    return result


def python_round(calls, iterations):
    """Each Python call run `iterations[name]` times in a loop: name -> (mean wall s per call,
    mean CPU s per call of this thread), the two times Google Benchmark reports."""
    result = {}
    for name, call in calls.items():
        wall, cpu = time.perf_counter(), time.thread_time()
        for _ in range(iterations[name]):
            call()
        n = iterations[name]
        result[name] = ((time.perf_counter() - wall) / n, (time.thread_time() - cpu) / n)
    return result


def overhead(bench, trial_path, trial, rounds, min_time_s=0.5):
    fs = trial.emg.fs_hz
    # emg_bursts with fs given copies the recording into a new one first (the path a numpy array
    # takes): the cost of an input copy, against the same C++ call.
    calls = {"BM_FitWave": lambda: scincus.fit_wave(trial.tracks, check=False),
             "BM_EmgBursts": lambda: scincus.emg_bursts(trial.emg),
             "BM_EmgBursts copied": lambda: scincus.emg_bursts(trial.emg, fs=fs)}
    for call in calls.values():
        call()  # warm: first-touch allocations, FFTW plans
    # A first C++ run picks the iteration counts (Google Benchmark's own choice) for both halves.
    iterations = {name: n for name, (_, _, n) in cpp_round(bench, trial_path, min_time_s).items()}
    iterations["BM_EmgBursts copied"] = iterations["BM_EmgBursts"]
    cpp = {name: [] for name in calls}
    py = {name: [] for name in calls}
    for r in range(rounds):
        if r % 2 == 0:
            c = cpp_round(bench, trial_path, min_time_s)
            p = python_round(calls, iterations)
        else:
            p = python_round(calls, iterations)
            c = cpp_round(bench, trial_path, min_time_s)
        c["BM_EmgBursts copied"] = c["BM_EmgBursts"]
        for name in calls:
            cpp[name].append(c[name][:2])
            py[name].append(p[name])
    return iterations, cpp, py


def scipy_bursts(x, fs, rest_s, h=4.0, min_duration_s=0.030, min_gap_s=0.050):
    """A plain rest-threshold detector as labs write it: 20-450 Hz Butterworth band-pass
    (zero-phase), full-wave rectification, 50 Hz low-pass envelope, threshold = rest mean + h SD,
    runs shorter than min_duration dropped and gaps shorter than min_gap merged."""
    band = scipy.signal.butter(2, [20.0, 450.0], btype="bandpass", fs=fs, output="sos")
    low = scipy.signal.butter(2, 50.0, btype="lowpass", fs=fs, output="sos")
    envelope = scipy.signal.sosfiltfilt(low, np.abs(scipy.signal.sosfiltfilt(band, x)))
    rest = envelope[int(rest_s[0] * fs):int(rest_s[1] * fs)]
    above = envelope > rest.mean() + h * rest.std()
    edges = np.flatnonzero(np.diff(np.concatenate(([0], above.astype(np.int8), [0]))))
    runs = [(a, b) for a, b in zip(edges[::2], edges[1::2]) if b - a >= min_duration_s * fs]
    merged = []
    for a, b in runs:
        if merged and a - merged[-1][1] < min_gap_s * fs:
            merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    return np.array([a / fs for a, _ in merged])


def onset_errors(found, truth):
    """|found - nearest true onset| for each true onset with a found onset within 0.1 s."""
    errors = []
    for t in truth:
        if len(found):
            nearest = found[np.argmin(np.abs(found - t))]
            if abs(nearest - t) < 0.1:
                errors.append(abs(nearest - t))
    return np.array(errors)


def main():
    trial_path, bench = sys.argv[1], sys.argv[2]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 10
    repeats = 15
    trial = scincus.read_trial(trial_path)
    if trial.tracks is None or trial.emg is None:
        sys.exit(f"{trial_path}: needs /tracking/markers and /emg/raw (the results.h5 of "
                 "`scincus analyze` on the sample trial has both)")
    iterations, cpp, py = overhead(bench, trial_path, trial, rounds)
    print(f"{rounds} interleaved rounds; per round, each call's mean over the iterations Google "
          "Benchmark chose (in brackets). CPU: the calling thread's CPU time (what a loaded "
          "machine disturbs least); wall: elapsed time")
    print()
    print("| call | time | C++ median (ms) | Python median (ms) | Python / C++ (ratio of medians) "
          "| median of per-round ratios | range of per-round ratios | ratio of the fastest rounds |")
    print("|---|---|---|---|---|---|---|---|")
    for label, name in (("fit_wave", "BM_FitWave"), ("emg_bursts", "BM_EmgBursts"),
                        ("emg_bursts, recording copied (fs= given)", "BM_EmgBursts copied")):
        for kind, k in (("CPU", 1), ("wall", 0)):
            c = statistics.median(x[k] for x in cpp[name])
            p = statistics.median(x[k] for x in py[name])
            ratios = [b[k] / a[k] for a, b in zip(cpp[name], py[name])]
            fastest = min(x[k] for x in py[name]) / min(x[k] for x in cpp[name])
            print(f"| {label} [{iterations[name]}] | {kind} | {c * 1e3:.3f} | {p * 1e3:.3f} | "
                  f"{p / c:.3f} | {statistics.median(ratios):.3f} | {min(ratios):.3f} to "
                  f"{max(ratios):.3f} | {fastest:.3f} |")

    # scincus.emg_bursts against the scipy detector, each channel with its own rest window
    # (the quietest one scincus found, so both see the same rest).
    rec = trial.emg
    samples = np.array(rec.samples)
    truth = scincus.read_bursts(trial_path, "/truth/emg_bursts")
    analysis = scincus.emg_bursts(rec)
    rests = [(c.rest_start_s - rec.time_offset_s, c.rest_end_s - rec.time_offset_s)
             for c in analysis.channels]

    def run_scipy():
        return [scipy_bursts(samples[c], rec.fs_hz, rests[c]) for c in range(len(samples))]

    t_scincus = median_time(lambda: scincus.emg_bursts(rec), repeats)
    t_scipy = median_time(run_scipy, repeats)
    found_scipy = run_scipy()
    err_scincus, err_scipy, n_true = [], [], 0
    for c, channel in enumerate(analysis.channels):
        true_onsets = truth.onset_s[truth.channel == c]
        n_true += len(true_onsets)
        err_scincus.append(onset_errors(np.array(channel.bursts.onset_s), true_onsets))
        err_scipy.append(onset_errors(found_scipy[c] + rec.time_offset_s, true_onsets))
    err_scincus, err_scipy = np.concatenate(err_scincus), np.concatenate(err_scipy)
    print()
    print("| detector | time (ms) | onsets found (of true) | median onset error (ms) | "
          "90th percentile (ms) |")
    print("|---|---|---|---|---|")
    for name, t, e in (("scincus.emg_bursts", t_scincus, err_scincus),
                       ("numpy/scipy rest threshold", t_scipy, err_scipy)):
        print(f"| {name} | {t * 1e3:.2f} | {len(e)} of {n_true} | {np.median(e) * 1e3:.2f} | "
              f"{np.percentile(e, 90) * 1e3:.2f} |")


if __name__ == "__main__":
    main()
