"""scincus.analyze against `scincus analyze --json` on the sample trial (sample_data/, the trial
scripts/demo.sh analyses, made from its recipe when sample_data/trial/ is absent) with
sample_data/analysis.toml: the same phase-lag table and summary, bit for bit; table keywords over
the TOML; bad arguments raising the command line's errors; the output-folder rule (a folder of the
user's is refused and nothing in it touched). About 10 s per analysis on one core; three run."""
import os
import pathlib
import subprocess

import h5py
import numpy as np
import pytest

import scincus
from conftest import cli_error, executable

ROOT = pathlib.Path(__file__).resolve().parents[2]
CONFIG = ROOT / "sample_data" / "analysis.toml"


@pytest.fixture(scope="module")
def sample_trial(tmp_path_factory):
    shipped = ROOT / "sample_data" / "trial" / "trial.h5"
    if shipped.exists():
        return shipped
    exe = executable()
    if exe is None:
        pytest.skip("no sample trial and no scincus executable to make one")
    folder = tmp_path_factory.mktemp("sample") / "trial"
    subprocess.run([str(ROOT / "sample_data" / "make_sample.sh"), exe, str(folder)], check=True,
                   capture_output=True, timeout=600)
    return folder / "trial.h5"


@pytest.fixture(scope="module")
def cli_run(cli, sample_trial, tmp_path_factory):
    """The command line's report folder and --json document."""
    import json
    out = tmp_path_factory.mktemp("cli") / "report"
    result = cli("analyze", sample_trial, "--config", CONFIG, "--out", out, "--json")
    return out, json.loads(result.stdout)


@pytest.fixture(scope="module")
def py_run(sample_trial, tmp_path_factory):
    out = tmp_path_factory.mktemp("py") / "report"
    return scincus.analyze(sample_trial, config=CONFIG, out_dir=out)


def without_timings(summary):
    return {k: v for k, v in summary.items() if k != "timings_s"}


def test_phase_lag_table_matches_cli(cli_run, py_run):
    cli_out, expected = cli_run
    table = py_run.phase_lag
    electrodes = expected["electrodes"]
    assert len(table) == len(electrodes) == 5
    # The table's numbers are the --json document's, exactly.
    assert list(table.s_svl) == [e["s_svl"] for e in electrodes]
    assert table.side == [e["side"] for e in electrodes]
    assert list(table.n_cycles) == [e["n_cycles"] for e in electrodes]
    assert list(table.measured_mean) == [e["measured_lag_mean"] for e in electrodes]
    assert list(table.measured_sd) == [e["measured_lag_sd"] for e in electrodes]
    assert list(table.predicted_rft) == [e["predicted_lag_rft"] for e in electrodes]
    assert np.isnan(table.predicted_dem).all()
    assert all(e["predicted_lag_dem"] is None for e in electrodes)
    # And the table the command line wrote to its results.h5, array for array.
    written = scincus.read_phase_lags(cli_out / "results.h5")
    for column in ("s_m", "s_svl", "n_cycles", "measured_mean", "measured_sd", "predicted_rft"):
        assert np.array_equal(getattr(table, column), getattr(written, column)), column
    # The whole summary but the wall-clock timings.
    assert without_timings(py_run.summary) == without_timings(expected)
    assert set(py_run.timings) == set(expected["timings_s"])
    assert py_run.skipped == expected["skipped"] and py_run.warnings == expected["warnings"]
    # The report folder holds what the command line's holds.
    py_files = sorted(p.relative_to(py_run.out_dir).as_posix()
                      for p in pathlib.Path(py_run.out_dir).rglob("*") if p.is_file())
    cli_files = sorted(p.relative_to(cli_out).as_posix() for p in cli_out.rglob("*")
                       if p.is_file())
    assert py_files == cli_files and "index.html" in py_files
    # The sample's constructed lags (0.15 - 0.3 (s - 0.3) cycles), not only agreement.
    truth = 0.15 - 0.3 * (table.s_svl - 0.3)
    assert np.abs(table.measured_mean - truth).max() < 0.03


def test_table_keywords_override_the_toml(sample_trial, py_run, tmp_path):
    out = tmp_path / "report"
    a = scincus.analyze(sample_trial, CONFIG, out, analysis={"sweep": False,
                                                             "rft_curve_positions": 9})
    with h5py.File(out / "results.h5", "r") as f:
        used = f["/analysis/settings"].attrs
        assert used["sweep"] == 0 and used["rft_curve_positions"] == 9
        assert used["curvature_positions"] == 41  # from the TOML
    # The sweep is only the figure's: the lags are the same.
    assert list(a.phase_lag.measured_mean) == list(py_run.phase_lag.measured_mean)
    assert list(a.phase_lag.predicted_rft) == list(py_run.phase_lag.predicted_rft)
    assert set(scincus.analysis_settings()) == {"analysis", "tracking", "wave_fit", "curvature",
                                                "emg", "phase", "body", "rft", "figures"}
    assert scincus.analysis_settings()["analysis"]["sweep_steps"] == 9


def test_electrode_map_keyword(sample_trial, py_run, tmp_path):
    # As [[electrodes]] in the TOML: the listed channels get these positions (one named by its
    # 1-based index); the others keep theirs, and so their lags (each electrode's own).
    a = scincus.analyze(sample_trial, CONFIG, tmp_path / "moved",
                        electrodes=[{"channel": "ch1", "s_svl": 0.35, "side": "left"},
                                    {"channel": 3, "s_svl": 0.75, "side": "left"}])
    full = py_run.phase_lag
    assert list(a.phase_lag.s_svl) == [0.35, 0.5, 0.75, 0.9, 1.1]
    for k in (1, 3, 4):
        assert a.phase_lag.measured_mean[k] == full.measured_mean[k]
        assert a.phase_lag.predicted_rft[k] == full.predicted_rft[k]
    for k in (0, 2):  # moved along the body: the curvature crest passes them later
        assert a.phase_lag.predicted_rft[k] != full.predicted_rft[k]
    with pytest.raises(ValueError, match=r"electrodes\[1\]\.side = up: .*left or right"):
        scincus.analyze(sample_trial, CONFIG, tmp_path / "bad_side",
                        electrodes=[{"channel": "ch1", "s_svl": 0.3, "side": "left"},
                                    {"channel": "ch2", "s_svl": 0.5, "side": "up"}])
    with pytest.raises(ValueError, match=r"electrodes\[0\]\.s_svl = -0\.1"):
        scincus.analyze(sample_trial, CONFIG, tmp_path / "bad_s",
                        electrodes=[{"channel": "ch1", "s_svl": -0.1, "side": "left"}])
    with pytest.raises(TypeError, match=r"'electrodes\[0\]\.position'"):
        scincus.analyze(sample_trial, CONFIG, tmp_path / "bad_key",
                        electrodes=[{"channel": "ch1", "position": 0.3, "side": "left"}])
    with pytest.raises(TypeError, match="list of dicts"):
        scincus.analyze(sample_trial, CONFIG, tmp_path / "bad_type", electrodes="ch1")
    assert not any((tmp_path / n).exists() for n in ("bad_side", "bad_s", "bad_key", "bad_type"))


def test_bad_arguments(cli, sample_trial, tmp_path):
    missing = tmp_path / "missing.h5"
    with pytest.raises(FileNotFoundError) as error:
        scincus.analyze(missing, out_dir=tmp_path / "a")
    assert str(error.value) == cli_error(cli("analyze", missing, "--out", tmp_path / "a",
                                             check=False))
    missing_config = tmp_path / "missing.toml"
    with pytest.raises(FileNotFoundError) as error:
        scincus.analyze(sample_trial, config=missing_config, out_dir=tmp_path / "b")
    assert str(error.value) == cli_error(cli("analyze", sample_trial, "--config", missing_config,
                                             "--out", tmp_path / "b", check=False))
    bad = tmp_path / "bad.toml"
    bad.write_text("[analysis]\nsweep_steps = 1\n")
    with pytest.raises(ValueError) as error:
        scincus.analyze(sample_trial, config=bad, out_dir=tmp_path / "c")
    assert str(error.value) == cli_error(cli("analyze", sample_trial, "--config", bad,
                                             "--out", tmp_path / "c", check=False))
    assert "from 2 to 10000" in str(error.value)
    with pytest.raises(ValueError, match="sweep_steps.*from 2 to 10000"):
        scincus.analyze(sample_trial, analysis={"sweep_steps": 1}, out_dir=tmp_path / "d")
    with pytest.raises(ValueError, match=r"^elements = 0: must be in \[1, 100000\]$"):
        scincus.analyze(sample_trial, rft={"elements": 0}, out_dir=tmp_path / "e")
    with pytest.raises(TypeError, match="unexpected keyword argument 'analysis.nope'"):
        scincus.analyze(sample_trial, analysis={"nope": 1})
    with pytest.raises(TypeError, match="unexpected keyword argument 'nope'"):
        scincus.analyze(sample_trial, nope={})
    with pytest.raises(TypeError, match="expected a dict"):
        scincus.analyze(sample_trial, emg=3.0)
    with pytest.raises(TypeError, match="True or False"):
        scincus.analyze(sample_trial, analysis={"sweep": 1})
    with pytest.raises(TypeError, match="config is a path"):
        scincus.analyze(sample_trial, config={"analysis": {}})
    # None of those made a report folder.
    assert not any((tmp_path / name).exists() for name in "abcde")


def snapshot(folder):
    """Every entry below folder with its bytes and modification time."""
    entries = {}
    for path in sorted(folder.rglob("*")):
        stat = path.lstat()
        entries[path.relative_to(folder).as_posix()] = (
            path.read_bytes() if path.is_file() else None, stat.st_mtime_ns, stat.st_mode)
    return entries, folder.stat().st_mtime_ns


def test_refuses_a_folder_of_the_users(cli, sample_trial, tmp_path):
    parent = tmp_path / "parent"
    user = parent / "my_notes"
    (user / "sub").mkdir(parents=True)
    (user / "notes.txt").write_text("field notes\n")
    (user / "sub" / "data.csv").write_text("1,2\n")
    os.utime(user / "notes.txt", ns=(1_000_000_000, 1_000_000_000))
    before, parent_before = snapshot(user), snapshot(parent)
    with pytest.raises(ValueError) as error:
        scincus.analyze(sample_trial, config=CONFIG, out_dir=user)
    assert "holds other files" in str(error.value)
    assert snapshot(user) == before and snapshot(parent) == parent_before
    assert str(error.value) == cli_error(cli("analyze", sample_trial, "--config", CONFIG,
                                             "--out", user, check=False))
    assert snapshot(user) == before and snapshot(parent) == parent_before
    # The trial's own folder holds the trial: refused too, before anything is written.
    trial_folder = sample_trial.parent
    listing = sorted(p.name for p in trial_folder.iterdir())
    with pytest.raises(ValueError, match="does not hold the input"):
        scincus.analyze(sample_trial, out_dir=trial_folder)
    assert sorted(p.name for p in trial_folder.iterdir()) == listing


def test_temporary_folder_by_default(tmp_path):
    # Without out_dir the report goes to a new temporary folder, which a failed run removes.
    import tempfile
    not_a_trial = tmp_path / "not_a_trial.h5"
    not_a_trial.write_bytes(b"not HDF5\n")
    before = set(pathlib.Path(tempfile.gettempdir()).glob("scincus-*"))
    with pytest.raises(ValueError):
        scincus.analyze(not_a_trial)
    assert set(pathlib.Path(tempfile.gettempdir()).glob("scincus-*")) == before
