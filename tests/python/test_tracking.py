"""scincus.track, fit_wave and curvature against `scincus track` / `scincus wave` on the same
input: bit-identical tracks, wave parameters and curvature. The wave input is a travelling wave
the test constructs (y = A sin(2 pi (x/lambda + f t)) on markers moving forward, with noise)."""
import numpy as np
import pytest

import scincus
from conftest import cli_error

FPS = 250.0


def wave_tracks(frames=250, markers=10, seed=2):
    """Markers on y = A sin(2 pi (X/lambda + f t)), X the body-frame position, moving at v_x."""
    rng = np.random.default_rng(seed)
    amplitude, wavelength, frequency, v_x = 0.016, 0.08, 3.0, 0.12
    t = np.arange(frames)[:, None] / FPS
    body_x = -np.linspace(0.0, 0.09, markers)[None, :]  # marker 0 the most snout-ward
    x = body_x + v_x * t
    y = amplitude * np.sin(2 * np.pi * (body_x / wavelength + frequency * t))
    x = x + rng.normal(0.0, 2e-4, x.shape)
    y = y + rng.normal(0.0, 2e-4, y.shape)
    return scincus.MarkerTracks(x, y, fps=FPS)


@pytest.fixture(scope="module")
def tracks_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("wave") / "tracks.h5"
    trial = scincus.Trial()
    trial.tracks = wave_tracks()
    scincus.write_trial(path, trial)
    return path


def test_fit_wave_matches_cli(cli_json, tracks_file):
    expected = cli_json("wave", tracks_file)
    fit = scincus.fit_wave(scincus.read_trial(tracks_file).tracks)
    w = fit.wave
    assert fit.ok and fit.termination == "converged" and fit.message
    assert w.amplitude_m.value * 1e3 == expected["A_mm"]
    assert w.lambda_m.value * 1e3 == expected["lambda_mm"]
    assert w.f_hz.value == expected["f_hz"]
    assert w.v_w_m_s.value * 1e3 == expected["v_w_mm_s"]
    assert w.v_x_m_s.value * 1e3 == expected["v_x_mm_s"]
    assert w.eta.value == expected["eta"]
    assert w.a_over_lambda.value == expected["a_over_lambda"]
    assert w.r2 == expected["r2"]
    assert w.amplitude_m.se * 1e3 == expected["A_mm_se"]
    assert w.f_hz.se == expected["f_hz_se"]
    assert (w.frames, w.markers) == (expected["frames"], expected["markers"])
    # The constructed wave (not the generator's claim: the numbers put into it).
    assert w.f_hz.value == pytest.approx(3.0, rel=1e-3)
    assert w.lambda_m.value == pytest.approx(0.08, rel=1e-2)


def test_fit_wave_settings(cli_json, tracks_file):
    expected = cli_json("wave", tracks_file, "--loss", "cauchy", "--no-offset",
                        "--start-s", "0.1", "--end-s", "0.9")
    fit = scincus.fit_wave(scincus.read_trial(tracks_file).tracks, loss="cauchy",
                           per_frame_offset=False, start_s=0.1, end_s=0.9)
    assert fit.wave.eta.value == expected["eta"]
    assert fit.wave.lambda_m.value * 1e3 == expected["lambda_mm"]
    assert fit.wave.frames == expected["frames"]


def test_curvature_matches_cli(cli, tracks_file, tmp_path):
    out = tmp_path / "out.h5"
    cli("wave", tracks_file, "--out", out)
    written = scincus.read_trial(out).curvature
    tracks = scincus.read_trial(tracks_file).tracks
    # `scincus wave` times the curvature in the wave fit's heading frame.
    kappa = scincus.curvature(tracks, heading_rad=scincus.fit_wave(tracks).heading_rad)
    assert kappa.units == written.units and kappa.sign_convention == written.sign_convention
    assert np.array_equal(kappa.values, written.values, equal_nan=True)
    assert np.array_equal(kappa.times_s, written.times_s)
    assert np.array_equal(kappa.positions_s_m, written.positions_s_m)
    assert np.isfinite(kappa.values).mean() > 0.9


def test_fit_wave_bad_arguments(tracks_file):
    tracks = scincus.read_trial(tracks_file).tracks
    with pytest.raises(ValueError, match="not a known choice"):
        scincus.fit_wave(tracks, loss="bogus")
    with pytest.raises(TypeError, match="unexpected keyword argument 'los'"):
        scincus.fit_wave(tracks, los="huber")
    with pytest.raises(ValueError, match="min_markers"):
        scincus.fit_wave(tracks, min_markers=0)
    short = scincus.MarkerTracks(np.array(tracks.x_m)[:40], np.array(tracks.y_m)[:40], fps=FPS)
    with pytest.raises(ValueError, match="cycles"):
        scincus.fit_wave(short)


@pytest.fixture(scope="module")
def video(cli, tmp_path_factory):
    folder = tmp_path_factory.mktemp("xray")
    cli("synth", "xray", "--out", folder, "--frames", "40", "--markers", "6", "--seed", "3")
    return folder / "xray.avi"


def test_track_matches_cli(cli, cli_json, video, tmp_path):
    out = tmp_path / "tracked.h5"
    expected = cli_json("track", video, "--fps", FPS, "--px-per-mm", "4", "--out", out)
    result = scincus.track(str(video), fps=FPS, px_per_mm=4.0)
    written = scincus.read_trial(out).tracks
    assert result.tracks.frames == expected["frames"] == 40
    assert result.tracks.markers == expected["markers"] == 6
    assert result.detected_fraction == expected["detected_fraction"]
    assert result.identity_breaks == expected["identity_breaks"]
    assert result.termination == expected["termination"] == "converged"
    assert result.message == expected["message"]
    assert np.array_equal(result.tracks.x_m, written.x_m, equal_nan=True)
    assert np.array_equal(result.tracks.y_m, written.y_m, equal_nan=True)
    assert np.array_equal(result.tracks.quality, written.quality)
    # Settings by their TOML keys.
    three = scincus.track(video, fps=FPS, px_per_mm=4.0, markers=3)
    assert three.tracks.markers == 3


def test_track_bad_arguments(cli, video, tmp_path):
    message = cli_error(cli("track", video, "--fps", "0", "--px-per-mm", "4", check=False))
    with pytest.raises(ValueError) as error:
        scincus.track(video, fps=0.0, px_per_mm=4.0)
    assert str(error.value) == message
    missing = tmp_path / "missing.avi"
    message = cli_error(cli("track", missing, "--fps", "250", "--px-per-mm", "4", check=False))
    with pytest.raises(FileNotFoundError) as error:
        scincus.track(missing, fps=FPS, px_per_mm=4.0)
    assert str(error.value) == message
    with pytest.raises(TypeError, match="path"):
        scincus.track([[0.0]], fps=FPS, px_per_mm=4.0)
    with pytest.raises(TypeError, match="unexpected keyword argument 'marker'"):
        scincus.track(video, fps=FPS, px_per_mm=4.0, marker=3)


def drawn_frames(frames=30, markers=5, seed=4):
    """Frames drawn here with numpy, not by the scincus renderer: dark Gaussian markers (sigma
    2.2 px, depth 0.45) drifting forward on a travelling wave, over a shaded background with
    Gaussian noise. Returns the frames in [0, 1] and the true centres (frames x markers, px)."""
    rng = np.random.default_rng(seed)
    height, width = 96, 180
    yy, xx = np.mgrid[0:height, 0:width].astype(float)
    background = 0.72 + 0.1 * np.sin(xx / 37.0) * np.cos(yy / 23.0)
    t = np.arange(frames)[:, None]
    true_x = 35.0 + 24.0 * np.arange(markers)[None, :] + 0.55 * t
    true_y = 48.0 + 9.0 * np.sin(2 * np.pi * (t / 20.0 - np.arange(markers)[None, :] / 6.0))
    stack = np.empty((frames, height, width))
    for k in range(frames):
        image = background.copy()
        for j in range(markers):
            r2 = (xx - true_x[k, j]) ** 2 + (yy - true_y[k, j]) ** 2
            image -= 0.45 * np.exp(-r2 / (2 * 2.2 ** 2))
        stack[k] = image + rng.normal(0.0, 0.01, image.shape)
    return np.clip(stack, 0.0, 1.0), true_x, true_y


def position_errors(result, true_x, true_y):
    """Distance of each tracked marker to the nearest true centre in its frame, px."""
    px = result.pixels
    errors = []
    for k in range(px.x_px.shape[0]):
        for j in range(px.x_px.shape[1]):
            d = np.hypot(true_x[k] - px.x_px[k, j], true_y[k] - px.y_px[k, j])
            errors.append(d.min())
    return np.array(errors)


def test_track_reads_frames_held_as_arrays():
    frames, true_x, true_y = drawn_frames()
    settings = dict(fps=FPS, px_per_mm=4.0, markers=5, marker_diameter_px=6.0,
                    field_automatic=False)
    u16 = np.round(frames * 65535).astype(np.uint16)
    r16 = scincus.track(u16, **settings)
    assert (r16.tracks.frames, r16.tracks.markers) == (30, 5)
    assert r16.detected_fraction == 1.0
    errors = position_errors(r16, true_x, true_y)
    # Against the centres the test drew (not a renderer's claim).
    assert np.median(errors) < 0.15 and errors.max() < 0.5
    # The same pixels as float32 in [0, 1] and in another memory order give the same tracks.
    rf = scincus.track((u16 / 65535.0).astype(np.float32), **settings)
    assert np.allclose(rf.pixels.x_px, r16.pixels.x_px, atol=1e-3)
    assert np.allclose(rf.pixels.y_px, r16.pixels.y_px, atol=1e-3)
    rt = scincus.track(np.asfortranarray(u16), **settings)
    assert np.array_equal(rt.pixels.x_px, r16.pixels.x_px)
    # 8-bit quantisation costs little on markers of this contrast.
    r8 = scincus.track(np.round(frames * 255).astype(np.uint8), **settings)
    assert np.median(position_errors(r8, true_x, true_y)) < 0.2


def test_track_refuses_frames_it_cannot_read():
    frames, _, _ = drawn_frames(frames=3)
    bright = frames.astype(np.float32)
    bright[1, 2, 3] = 1.5
    with pytest.raises(ValueError, match=r"frame 1 pixel 363.*1\.5.*from 0 to 1"):
        scincus.track(bright, fps=FPS, px_per_mm=4.0)
    with pytest.raises(ValueError, match="frames x height x width"):
        scincus.track(frames[0], fps=FPS, px_per_mm=4.0)
    with pytest.raises(TypeError, match="dtype bool"):
        scincus.track(frames > 0.5, fps=FPS, px_per_mm=4.0)


def test_curvature_representations(tracks_file):
    tracks = scincus.read_trial(tracks_file).tracks
    auto = scincus.curvature(tracks)
    natural = scincus.curvature(tracks, representation="natural")
    assert np.isfinite(natural.values).mean() > 0.9
    # Two estimators of one midline: close inside the body, not the same numbers. (At the end
    # markers the natural spline's kappa is 0 by its end condition.)
    a, n = auto.values[:, 1:-1], natural.values[:, 1:-1]
    both = np.isfinite(a) & np.isfinite(n)
    assert both.mean() > 0.9
    assert not np.array_equal(a[both], n[both])
    assert np.corrcoef(a[both], n[both])[0, 1] > 0.9
    with pytest.raises(ValueError, match="representation"):
        scincus.curvature(tracks, representation="spline")
    with pytest.raises(ValueError, match="smoothing"):
        scincus.curvature(tracks, smoothing=0.5)  # the midline estimators interpolate
    smoothed = scincus.curvature(tracks, representation="natural", smoothing=0.5)
    assert np.nanstd(smoothed.values) < np.nanstd(natural.values)
