#!/usr/bin/env python3
"""The bad-input corpus: a table of bad inputs run through the real scincus executable.

Each case runs one command line and checks
  - the exit status (2 for bad input),
  - that the one-line message names what to fix (every listed fragment appears in stderr),
  - that every input file is unchanged (SHA-256 before and after),
  - that no partial output remains (the outputs the command was asked for do not exist, or an
    existing output folder holds exactly what it held before; no hidden staging folder is left).

Each case is classified as in docs/RELIABILITY.md:
  clear    exit 2, message names the file/field/value, inputs unchanged, no partial output
  unclear  refused, but the message lacks an expected fragment or the exit status is not 2
  crash    killed by a signal, or "internal error" (an exception nobody turned into a message)
  partial  an input changed or an output was left behind
  silent   exit 0: the bad input was accepted

Usage: run_bad_inputs.py --scincus PATH [--work DIR] [--only SUBSTRING] [--table]
Exit status 0 when every case is clear (or is a listed known failure that still fails), else 1.
"""
import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import textwrap

# Cases that are known to fail until the work named in `why` lands. A known failure that starts
# passing is reported (remove it from this list); it does not fail the run.
KNOWN_FAILURES = {}

TINY_SCENE = textwrap.dedent("""\
    [container]
    size_m = [0.02, 0.01, 0.03]
    [[species]]
    name = "glass"
    diameter_m = 0.002
    density_kg_m3 = 2500.0
    k = 1e6
    [gravity]
    [bed]
    count = 50
    [run]
    duration_s = 0.001
    """)

SWIMMER = textwrap.dedent("""\
    [swimmer]
    segments = 4
    length_m = 0.01
    width_m = 0.002
    height_m = 0.002
    mass_kg = 0.0001
    depth_m = 0.005
    """)


def sha256(path):
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def tree_state(path):
    """Names, sizes and hashes of everything under path (hidden entries included)."""
    state = {}
    for root, dirs, files in os.walk(path):
        dirs.sort()
        for name in sorted(files + dirs):
            full = os.path.join(root, name)
            rel = os.path.relpath(full, path)
            state[rel] = sha256(full) if os.path.isfile(full) else "dir"
    return state


class Corpus:
    def __init__(self, scincus, work):
        self.scincus = scincus
        self.work = work
        self.cases = []

    def path(self, *parts):
        return os.path.join(self.work, *parts)

    def write(self, name, text, mode="w"):
        path = self.path("inputs", name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, mode) as stream:
            stream.write(text)
        return path

    def run(self, args, timeout=120):
        return subprocess.run([self.scincus] + args, capture_output=True, text=True,
                              timeout=timeout, stdin=subprocess.DEVNULL, cwd=self.path("cwd"))

    def case(self, name, kind, args, expect, inputs=(), outputs=(), folders=(), code=2,
             max_memory=None, timeout=120):
        """One row: args (list), expected message fragments, input files to hash, outputs that
        must not exist afterwards, folders whose contents must be unchanged."""
        self.cases.append(dict(name=name, kind=kind, args=args, expect=expect, inputs=inputs,
                               outputs=outputs, folders=folders, code=code,
                               max_memory=max_memory, timeout=timeout))

    def check(self, case):
        before = {p: sha256(p) for p in case["inputs"] if os.path.isfile(p)}
        folders_before = {f: tree_state(f) for f in case["folders"]}
        cwd_before = tree_state(self.path("cwd"))
        args = list(case["args"])
        if case["max_memory"]:
            args += ["--max-memory", case["max_memory"]]
        try:
            result = self.run(args, case["timeout"])
            status, err = result.returncode, result.stderr
        except subprocess.TimeoutExpired:
            status, err = None, "(timed out: a size that was not refused?)"
        problems = []
        verdict = "clear"
        if status is None or status < 0 or status >= 128 or "internal error" in err:
            verdict = "crash"
            problems.append(f"exit {status}: {err.strip()[:300]}")
        elif status == 0:
            verdict = "silent"
            problems.append("exit 0")
        changed = [p for p, h in before.items() if not os.path.isfile(p) or sha256(p) != h]
        left = [p for p in case["outputs"] if os.path.exists(p)]
        touched = [f for f, s in folders_before.items() if tree_state(f) != s]
        stray = sorted(set(tree_state(self.path("cwd"))) - set(cwd_before))
        for parent in {os.path.dirname(p) for p in list(case["outputs"]) + list(case["folders"])}:
            if os.path.isdir(parent):
                stray += [os.path.join(parent, n) for n in os.listdir(parent)
                          if n.startswith(".") and ("staging" in n or ".old" in n or "tmp" in n)]
        if changed or left or touched or stray:
            if verdict == "clear":
                verdict = "partial"
            problems += [f"input changed: {p}" for p in changed]
            problems += [f"output left: {p}" for p in left]
            problems += [f"folder changed: {f}" for f in touched]
            problems += [f"stray file: {p}" for p in stray]
        if verdict == "clear":
            missing = [e for e in case["expect"] if e not in err]
            if status != case["code"] or missing:
                verdict = "unclear"
                problems.append(f"exit {status} (want {case['code']})" if status != case["code"]
                                else "")
                problems += [f"message lacks {e!r}" for e in missing]
                problems.append(f"stderr: {err.strip()[:300]}")
        # Clean what a failing case left, so the next case starts from the same state.
        for p in case["outputs"]:
            if os.path.isdir(p):
                shutil.rmtree(p, ignore_errors=True)
            elif os.path.exists(p):
                os.remove(p)
        return verdict, [p for p in problems if p], err.strip().splitlines()[-1:] if err else []


def build_fixtures(c):
    """Small valid inputs that the bad cases break one thing at a time."""
    os.makedirs(c.path("cwd"), exist_ok=True)
    os.makedirs(c.path("inputs"), exist_ok=True)
    trial_dir = c.path("inputs", "synth")
    if not os.path.isfile(os.path.join(trial_dir, "trial.h5")):
        result = c.run(["synth", "trial", "--out", trial_dir, "--frames", "60", "--width", "160",
                        "--height", "120"], timeout=600)
        if result.returncode != 0:
            sys.exit(f"fixture: scincus synth trial failed: {result.stderr}")
    emg_csv = c.path("inputs", "emg.csv")
    if not os.path.isfile(emg_csv):
        result = c.run(["synth", "emg", "--out", emg_csv, "--duration-s", "2", "--channels", "2"])
        if result.returncode != 0:
            sys.exit(f"fixture: scincus synth emg failed: {result.stderr}")
    return trial_dir


def add_cases(c, trial_dir):
    trial = os.path.join(trial_dir, "trial.h5")
    video = os.path.join(trial_dir, "xray.avi")
    out = c.path("out")  # never created by the fixtures: every refusal must leave it absent
    scene_ok = c.write("scene_ok.toml", TINY_SCENE)

    def scene(name, replace=None, append=""):
        text = TINY_SCENE
        for old, new in (replace or {}).items():
            assert old in text, old
            text = text.replace(old, new)
        return c.write(name, text + append)

    def config(name, text):
        return c.write(name, textwrap.dedent(text))

    # --- the command line: CLI11's own errors are bad input (exit 2) -----------------------
    c.case("no subcommand", "cli", [], ["subcommand"])
    c.case("unknown subcommand", "cli", ["frobnicate"], ["frobnicate"])
    c.case("misspelt subcommand", "cli", ["analyse", trial], ["'analyse'", "did you mean analyze?"],
           inputs=[trial])
    c.case("misspelt nested subcommand", "cli", ["synth", "xrya", "--out", c.path("sx")],
           ["'xrya'", "scincus synth", "xray, emg, trial"], outputs=[c.path("sx")])
    c.case("unknown flag", "cli", ["info", trial, "--frobnicate"], ["--frobnicate"],
           inputs=[trial])
    c.case("missing required option", "cli", ["dem", "run", scene_ok], ["--out"],
           inputs=[scene_ok])
    c.case("flag value not a number", "cli", ["synth", "emg", "--out", c.path("o.csv"),
                                              "--channels", "many"],
           ["--channels", "many"], outputs=[c.path("o.csv")])
    c.case("integer flag that would wrap", "cli",
           ["synth", "emg", "--out", c.path("o.csv"), "--channels", "4294970296"],
           ["--channels", "4294970296"], outputs=[c.path("o.csv")])
    c.case("bad --max-memory", "cli", ["info", trial, "--max-memory", "lots"],
           ["--max-memory", "lots"], inputs=[trial])
    c.case("missing input file", "cli", ["info", c.path("inputs", "nope.h5")], ["nope.h5"])

    # --- info / wave / track ---------------------------------------------------------------
    not_h5 = c.write("not_a_trial.h5", "this is text, not HDF5\n")
    c.case("info on a text file", "info", ["info", not_h5], ["not_a_trial.h5"], inputs=[not_h5])
    bad_tracks = c.write("bad_tracks.csv", "frame,marker,x_px,y_px,quality\n0,0,1,abc,1\n")
    c.case("wave: non-numeric cell", "wave",
           ["wave", bad_tracks, "--fps", "100", "--px-per-mm", "5", "--out", c.path("w.h5")],
           ["bad_tracks.csv", "abc"], inputs=[bad_tracks], outputs=[c.path("w.h5")])
    c.case("wave: zero fps", "wave", ["wave", bad_tracks, "--fps", "0", "--px-per-mm", "5"],
           ["--fps", "0"], inputs=[bad_tracks])
    c.case("track: missing video", "track",
           ["track", c.path("inputs", "none.avi"), "--fps", "100", "--px-per-mm", "5",
            "--out", c.path("t.h5")], ["none.avi"], outputs=[c.path("t.h5")])
    c.case("track: marker diameter out of range", "track",
           ["track", video, "--fps", "100", "--px-per-mm", "5", "--marker-diameter-px", "1000",
            "--out", c.path("t.h5")], ["--marker-diameter-px", "1000"], inputs=[video],
           outputs=[c.path("t.h5")])

    # --- emg -------------------------------------------------------------------------------
    nan_csv = c.write("nan_emg.csv", "time_s,ch1\n0,1\n0.001,nan\n0.002,3\n0.003,4\n")
    c.case("emg: NaN sample", "emg", ["emg", nan_csv, "--out", c.path("e.h5")],
           ["nan_emg.csv", "nan"], inputs=[nan_csv], outputs=[c.path("e.h5")])
    emg_csv = c.path("inputs", "emg.csv")
    psd0 = config("psd0.toml", "[emg]\npsd_segment = 0\n")
    c.case("emg: psd_segment = 0 (was SIGSEGV)", "emg",
           ["emg", emg_csv, "--config", psd0, "--out", c.path("e.h5")],
           ["psd0.toml", "psd_segment", "0"], inputs=[emg_csv, psd0], outputs=[c.path("e.h5")])
    wrap = config("wrap.toml", "[emg]\norder = 4294970296\n")
    c.case("emg: integer that would wrap in TOML", "emg", ["emg", emg_csv, "--config", wrap],
           ["wrap.toml", "emg.order", "line 2", "4294970296"], inputs=[emg_csv, wrap])
    min_dur = config("min_dur.toml", "[emg]\nmin_duration_ms = -5\n")
    c.case("emg: config value validated later names file and line", "emg",
           ["emg", emg_csv, "--config", min_dur], ["min_dur.toml", "min_duration_ms", "line 2"],
           inputs=[emg_csv, min_dur])
    c.case("emg: bad --band", "emg", ["emg", emg_csv, "--band", "450:20"], ["--band"],
           inputs=[emg_csv])

    # --- synth -----------------------------------------------------------------------------
    c.case("synth emg: zero channels", "synth", ["synth", "emg", "--out", c.path("s.csv"),
                                                 "--channels", "0"],
           ["--channels", "0"], outputs=[c.path("s.csv")])
    c.case("synth emg: more samples than memory", "synth",
           ["synth", "emg", "--out", c.path("s.csv"), "--duration-s", "100000", "--fs", "10000",
            "--channels", "64"], ["--duration-s", "memory", "--max-memory"],
           outputs=[c.path("s.csv")], max_memory="1G")
    c.case("synth xray: image too small", "synth",
           ["synth", "xray", "--out", c.path("sx"), "--size", "10x10"], ["--size", "10x10"],
           outputs=[c.path("sx")])

    c.case("synth xray: 2e9 frames (sizes checked before allocation)", "synth",
           ["synth", "xray", "--out", c.path("sx"), "--frames", "2000000000"],
           ["--frames", "2000000000", "memory", "set by --max-memory"], outputs=[c.path("sx")],
           max_memory="1G")

    # --- rft -------------------------------------------------------------------------------
    c.case("rft: zero elements", "rft", ["rft", "--elements", "0"], ["--elements", "0"])
    c.case("rft: elements x phases beyond memory", "rft",
           ["rft", "--elements", "100000", "--gauss-points", "16", "--phases", "100000"],
           ["--elements", "100000", "memory", "set by --max-memory"], max_memory="1G")
    c.case("rft sweep: phases beyond memory", "rft",
           ["rft", "sweep", "--from", "0.1", "--to", "0.3", "--steps", "3", "--phases",
            "100000", "--elements", "20000", "--gauss-points", "16"],
           ["--phases", "100000", "memory", "set by --max-memory"], max_memory="1G")
    c.case("rft sweep: one step", "rft",
           ["rft", "sweep", "--from", "0.1", "--to", "0.3", "--steps", "1"], ["--steps", "1"])
    drag = c.write("drag.csv", "psi_deg,f_perp,f_par\n0,abc,1\n")
    c.case("rft fit-forcelaw: bad table", "rft", ["rft", "fit-forcelaw", drag], ["drag.csv"],
           inputs=[drag])

    # --- dem: sizes checked before allocation ----------------------------------------------
    s = scene("count_huge.toml", {"count = 50": "count = 2000000000"})
    c.case("dem prepare: count = 2000000000 (was unbounded growth)", "dem size",
           ["dem", "prepare", s, "--out", c.path("bed.h5")],
           ["count_huge.toml", "bed.count", "2000000000", "memory", "limit"], inputs=[s],
           outputs=[c.path("bed.h5")], max_memory="4G")
    s = scene("count_wrap.toml", {"count = 50": "count = 4294970296"})
    c.case("dem prepare: count = 4294970296 (was a silent wrap to 3000)", "dem size",
           ["dem", "prepare", s, "--out", c.path("bed.h5")],
           ["count_wrap.toml", "bed.count", "line 10", "4294970296"], inputs=[s],
           outputs=[c.path("bed.h5")])
    s = scene("segments_huge.toml", append=SWIMMER.replace("segments = 4",
                                                           "segments = 1000000000"))
    c.case("dem run: segments = 1e9 (was unbounded growth)", "dem size",
           ["dem", "run", s, "--out", c.path("run.h5")],
           ["segments_huge.toml", "memory", "limit"], inputs=[s], outputs=[c.path("run.h5")],
           max_memory="4G")
    s = scene("speed_tiny.toml", {"duration_s = 0.001": "duration_s = 0.001\nexpected_speed_m_s = 1e-6"})
    c.case("dem run: expected_speed_m_s = 1e-6 (was unbounded growth)", "dem size",
           ["dem", "run", s, "--out", c.path("run.h5")],
           ["speed_tiny.toml", "run.expected_speed_m_s", "1e-06"], inputs=[s],
           outputs=[c.path("run.h5")])
    s = scene("box_huge.toml", {"size_m = [0.02, 0.01, 0.03]": "size_m = [1000.0, 1000.0, 1000.0]"})
    c.case("dem prepare: a box of 1e18 cells", "dem size",
           ["dem", "prepare", s, "--out", c.path("bed.h5")],
           ["box_huge.toml", "memory", "cell grid"], inputs=[s], outputs=[c.path("bed.h5")],
           max_memory="4G")
    s = scene("unknown_key.toml", {"count = 50": "count = 50\ncuont = 3"})
    c.case("dem prepare: unknown key", "dem", ["dem", "prepare", s, "--out", c.path("bed.h5")],
           ["unknown_key.toml", "bed.cuont", "line 11", "unknown key"], inputs=[s],
           outputs=[c.path("bed.h5")])
    s = scene("syntax.toml", {"count = 50": "count = = 50"})
    c.case("dem prepare: TOML syntax error", "dem", ["dem", "prepare", s, "--out", c.path("bed.h5")],
           ["syntax.toml", "line 10"], inputs=[s], outputs=[c.path("bed.h5")])
    s = scene("type.toml", {"count = 50": "count = \"fifty\""})
    c.case("dem prepare: wrong type", "dem", ["dem", "prepare", s, "--out", c.path("bed.h5")],
           ["type.toml", "bed.count", "line 10", "an integer"], inputs=[s],
           outputs=[c.path("bed.h5")])
    c.case("dem prepare: run over --max-memory", "dem size",
           ["dem", "prepare", scene_ok, "--out", c.path("bed.h5")],
           ["scene_ok.toml", "memory", "set by --max-memory"], inputs=[scene_ok],
           outputs=[c.path("bed.h5")], max_memory="1K")
    c.case("dem calibrate: scene without a rod", "dem",
           ["dem", "calibrate", scene_ok, "--angles-deg", "120", "--out", c.path("drag.csv")],
           ["scene_ok.toml", "intruder"], inputs=[scene_ok], outputs=[c.path("drag.csv")])

    # --- analyze / batch: configuration errors name the file, key and line -----------------
    cfg = config("diameter.toml", "[tracking]\nmarker_diameter_px = 100\n")
    c.case("analyze: [tracking] value names file and line (was 'command line')", "analyze",
           ["analyze", trial, "--config", cfg, "--out", out],
           ["diameter.toml", "tracking.marker_diameter_px", "line 2", "100"],
           inputs=[trial, cfg], outputs=[out])
    cfg = config("curv.toml", "[analysis]\ncurvature_positions = 1000000000\n")
    c.case("analyze: curvature_positions = 1e9 (was unbounded growth)", "analyze",
           ["analyze", trial, "--config", cfg, "--out", out],
           ["curv.toml", "curvature_positions", "1000000000"], inputs=[trial, cfg],
           outputs=[out], max_memory="4G")
    cfg = config("section.toml", "[trackign]\nmarkers = 3\n")
    c.case("analyze: unknown section", "analyze", ["analyze", trial, "--config", cfg, "--out", out],
           ["section.toml", "trackign", "line 1"], inputs=[trial, cfg], outputs=[out])
    c.case("analyze: missing trial", "analyze",
           ["analyze", c.path("inputs", "missing.h5"), "--out", out], ["missing.h5"],
           outputs=[out])
    c.case("analyze: --emg with a NaN", "analyze",
           ["analyze", "--emg", nan_csv, "--out", out], ["nan_emg.csv", "nan"],
           inputs=[nan_csv], outputs=[out])
    c.case("analyze: --video naming a missing file", "analyze",
           ["analyze", "--video", c.path("inputs", "gone.avi"), "--emg", emg_csv, "--out", out],
           ["gone.avi"], inputs=[emg_csv], outputs=[out])
    # Output folders never destroy what scincus did not write.
    thesis = c.path("thesis")
    os.makedirs(thesis, exist_ok=True)
    with open(os.path.join(thesis, "draft.tex"), "w") as stream:
        stream.write("\\chapter{Sand}\n")
    c.case("analyze --out into a non-empty folder without manifest", "output folder",
           ["analyze", trial, "--out", thesis], [thesis], inputs=[trial], folders=[thesis])
    c.case("analyze --out the folder holding the input", "output folder",
           ["analyze", trial, "--out", trial_dir], [trial_dir], inputs=[trial],
           folders=[trial_dir])
    c.case("batch --out into a non-empty folder without manifest", "output folder",
           ["batch", trial, "--out", thesis], [thesis], inputs=[trial], folders=[thesis])
    # A user's file with the same name as an output: the folder is refused, the file kept.
    def users_folder(name, file_name, text):
        folder = c.path(name)
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, file_name), "w") as stream:
            stream.write(text)
        return folder

    mine = users_folder("mine_xray", "truth.json", '{"my": "measurements"}\n')
    c.case("synth xray --out a folder holding the user's truth.json", "output folder",
           ["synth", "xray", "--out", mine, "--frames", "10", "--size", "64x64"],
           [mine, ".scincus-manifest"], folders=[mine])
    mine = users_folder("mine_deck", "in.scincus", "# my hand-tuned LAMMPS input\n")
    c.case("dem export-lammps --out a folder holding the user's in.scincus", "output folder",
           ["dem", "export-lammps", scene_ok, "--out", mine], [mine, ".scincus-manifest"],
           inputs=[scene_ok], folders=[mine])
    c.case("dem export-lammps --out the folder holding the scene", "output folder",
           ["dem", "export-lammps", scene_ok, "--out", c.path("inputs")],
           [c.path("inputs"), "scene_ok.toml"], inputs=[scene_ok], folders=[c.path("inputs")])
    mine = users_folder("mine_docs", "ACCURACY.md", "# my own accuracy notes\n")
    c.case("bench accuracy --out a folder holding the user's ACCURACY.md", "output folder",
           ["bench", "accuracy", "--quick", "--out", mine], [mine, ".scincus-manifest"],
           folders=[mine])
    c.case("batch: missing input folder", "batch",
           ["batch", c.path("inputs", "no_trials"), "--out", c.path("b")], ["no_trials"],
           outputs=[c.path("b")])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scincus", required=True)
    parser.add_argument("--work", default="bad-inputs-work")
    parser.add_argument("--only", default="")
    parser.add_argument("--table", action="store_true", help="print the Markdown table")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    corpus = Corpus(os.path.abspath(args.scincus), os.path.abspath(args.work))
    for stale in ("out", "thesis", "cwd", "mine_xray", "mine_deck", "mine_docs"):
        shutil.rmtree(corpus.path(stale), ignore_errors=True)
    trial_dir = build_fixtures(corpus)
    add_cases(corpus, trial_dir)
    counts = {"tried": 0, "clear": 0, "unclear": 0, "crash": 0, "partial": 0, "silent": 0}
    failures, rows = [], []
    for case in corpus.cases:
        if args.only and args.only not in case["name"]:
            continue
        verdict, problems, last = corpus.check(case)
        counts["tried"] += 1
        counts[verdict] += 1
        known = KNOWN_FAILURES.get(case["name"])
        if verdict != "clear" and known:
            print(f"known failure ({known}): {case['name']}: {verdict}: " + "; ".join(problems))
        elif verdict != "clear":
            failures.append(f"{verdict.upper()}: {case['name']}: " + "; ".join(problems))
        elif known:
            print(f"now passes, remove from KNOWN_FAILURES: {case['name']}")
        rows.append((case["kind"], case["name"], verdict, last[0] if last else ""))
    if args.table:
        print("| kind | input | result | message |")
        print("|---|---|---|---|")
        for kind, name, verdict, message in rows:
            message = message.replace(corpus.work + "/", "").replace("|", "\\|")
            print(f"| {kind} | {name} | {verdict} | `{message}` |")
    for failure in failures:
        print(failure)
    print(json.dumps(counts))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
