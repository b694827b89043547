"""scincus.emg_bursts against `scincus emg --json` on the same recording (a synthetic one the
executable writes): bit-identical onsets, offsets and intensities; settings as keywords with the
TOML keys; bad arguments raising TypeError / ValueError with the command line's message."""
import numpy as np
import pytest

import scincus
from conftest import cli_error


@pytest.fixture(scope="module")
def recording_file(cli, tmp_path_factory):
    path = tmp_path_factory.mktemp("emg") / "emg.h5"
    cli("synth", "emg", "--out", path, "--duration-s", "3", "--channels", "2", "--seed", "5")
    return path


def assert_same(analysis, expected):
    """The binding's result equals the --json document exactly (no tolerance)."""
    assert len(analysis.channels) == len(expected["channels"])
    for channel, want in zip(analysis.channels, expected["channels"]):
        assert channel.name == want["name"]
        assert channel.fs_hz == want["fs_hz"]
        assert channel.rest_intensity == want["rest_intensity"]
        assert channel.termination == want["termination"] == "converged"
        assert channel.message == want["message"] and "bursts above" in channel.message
        bursts = channel.bursts
        assert len(bursts) == len(want["bursts"]) > 0
        assert list(bursts.onset_s) == [b["onset_s"] for b in want["bursts"]]
        assert list(bursts.offset_s) == [b["offset_s"] for b in want["bursts"]]
        assert list(bursts.intensity) == [b["intensity"] for b in want["bursts"]]
        assert list(bursts.normalized_intensity) == [b["normalized_intensity"]
                                                     for b in want["bursts"]]
        assert list(bursts.open) == [b["open"] for b in want["bursts"]]


def test_recording_matches_cli(cli_json, recording_file):
    expected = cli_json("emg", recording_file)
    recording = scincus.read_trial(recording_file).emg
    assert_same(scincus.emg_bursts(recording), expected)


def test_array_matches_cli(cli_json, recording_file):
    """channels x samples array, and one channel as a 1-D array."""
    expected = cli_json("emg", recording_file)
    recording = scincus.read_trial(recording_file).emg
    samples = np.array(recording.samples)
    analysis = scincus.emg_bursts(samples, recording.fs_hz,
                                  time_offset_s=recording.time_offset_s,
                                  channels=[c.name for c in recording.channels])
    assert_same(analysis, expected)
    one = scincus.emg_bursts(samples[1], recording.fs_hz, time_offset_s=recording.time_offset_s,
                             channels=[recording.channels[1].name])
    assert_same(one, {"channels": expected["channels"][1:]})


def test_settings_are_the_toml_keys(cli_json, recording_file, tmp_path):
    settings = {"h": 3.0, "min_duration_ms": 40.0, "band_low_hz": 30.0, "envelope": "rms",
                "refine": False}
    config = tmp_path / "emg.toml"
    config.write_text("[emg]\nh = 3.0\nmin_duration_ms = 40.0\nband_low_hz = 30.0\n"
                      "envelope = \"rms\"\nrefine = false\n")
    expected = cli_json("emg", recording_file, "--config", config)
    recording = scincus.read_trial(recording_file).emg
    assert_same(scincus.emg_bursts(recording, **settings), expected)
    # The same keywords with their defaults give the default result.
    defaults = scincus.emg_settings()
    assert set(settings) <= set(defaults)
    assert_same(scincus.emg_bursts(recording, **defaults), cli_json("emg", recording_file))


def test_explicit_rest_window(cli_json, recording_file):
    expected = cli_json("emg", recording_file, "--rest", "0:0.4")
    recording = scincus.read_trial(recording_file).emg
    assert_same(scincus.emg_bursts(recording, rest=(0.0, 0.4)), expected)


def test_bursts_are_zero_copy_columns(recording_file):
    analysis = scincus.emg_bursts(scincus.read_trial(recording_file).emg)
    table = analysis.channels[0].bursts
    onsets = table.onset_s
    assert not onsets.flags.owndata and onsets.base is not None
    assert table[0].onset_s == onsets[0]


def test_bad_settings(cli, recording_file, tmp_path):
    recording = scincus.read_trial(recording_file).emg
    with pytest.raises(TypeError, match="unexpected keyword argument 'bogus'"):
        scincus.emg_bursts(recording, bogus=1)
    with pytest.raises(TypeError, match="h: expected a number"):
        scincus.emg_bursts(recording, h="3")
    with pytest.raises(TypeError, match="order: expected an integer"):
        scincus.emg_bursts(recording, order=4.0)
    with pytest.raises(ValueError, match="not a known choice"):
        scincus.emg_bursts(recording, method="bogus")
    with pytest.raises(TypeError, match="fs is required"):
        scincus.emg_bursts(np.zeros(100))
    # A value the library's validation refuses: the same message as the command line's.
    config = tmp_path / "bad.toml"
    config.write_text("[emg]\nband_high_hz = 5000.0\n")
    message = cli_error(cli("emg", recording_file, "--config", config, check=False))
    with pytest.raises(ValueError) as error:
        scincus.emg_bursts(recording, band_high_hz=5000.0)
    assert str(error.value) == message


def test_nan_samples_refused(recording_file):
    samples = np.array(scincus.read_trial(recording_file).emg.samples)
    samples[0, 10] = np.nan
    with pytest.raises(ValueError, match="NaN|finite"):
        scincus.emg_bursts(samples, 2000.0)
