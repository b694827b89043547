"""scincus.dem.run against `scincus dem run --json` on the same small scene: the same summary,
bit for bit (one thread, so the run is deterministic), and the run's arrays as numpy views."""
import numpy as np
import pytest

import scincus
from conftest import cli_error

# A reduced rod-drag scene (a few hundred grains, a short settle) so that both runs take seconds.
SCENE = """
[container]
size_m = [0.03, 0.03, 0.05]
floor = true
walls_x = true
walls_y = true

[[species]]
name = "glass_3.0"
diameter_m = 3.0e-3
density_kg_m3 = 2470.0
k = 2.0e6
g_n = 15.0
mu = 0.10

[contact]
normal = "hertz"
tangential = "coulomb"
rotation = true

[gravity]
acceleration_m_s2 = [0.0, 0.0, -9.80665]

[bed]
source = "generate"
count = 300
seed = 2
max_settle_s = 0.02

[[intruder]]
name = "rod"
kind = "rod"
size_m = [0.012, 0.004, 0.004]
depth_m = 0.003
psi_deg = 90.0
speed_m_s = 0.1
start_x_m = 0.009

[recorders]
interval_s = 1e-4

[run]
duration_s = 0.002
threads = 1
"""


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("dem") / "scene.toml"
    path.write_text(SCENE)
    return path


def test_run_matches_cli(cli_json, scene_file, tmp_path):
    expected = cli_json("dem", "run", scene_file, "--steps", "1000", "--out", tmp_path / "run.h5")
    result = scincus.dem.run(scene_file, steps=1000)
    assert result.particles == expected["particles"] > 0
    assert result.steps == expected["steps"] == 1000
    assert result.dt_s == expected["dt_s"]
    assert result.collision_time_s == expected["collision_time_s"]
    assert result.effects == expected["effects"]
    assert result.max_overlap_over_radius == expected["max_overlap_over_radius"]
    assert result.termination == expected["termination"] == "converged"
    assert result.message == expected["message"]
    assert len(result.intruders) == len(expected["intruders"]) == 1
    rod = result.intruders[0]
    assert rod.name == expected["intruders"][0]["name"]
    assert list(rod.mean_force_n) == expected["intruders"][0]["mean_force_n"]
    # The arrays: intruder forces over time (n x 3) and the final grains, as views.
    assert rod.forces_n.shape == (len(rod.times_s), 3)
    assert np.abs(rod.forces_n).max() > 0  # the rod is in the grains
    grains = result.grains
    assert len(grains) == result.particles and grains.z.shape == (result.particles,)
    assert not grains.z.flags.owndata
    assert np.all(grains.radius > 0)


def test_scene_text(scene_file):
    """The scene's TOML text runs as the file does."""
    a = scincus.dem.run(SCENE, steps=50)
    b = scincus.dem.run(str(scene_file), steps=50)
    assert a.particles == b.particles
    assert list(a.intruders[0].mean_force_n) == list(b.intruders[0].mean_force_n)


def test_bad_scene(cli, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(SCENE.replace("count = 300", "count = -3"))
    message = cli_error(cli("dem", "run", path, "--out", tmp_path / "o.h5", check=False))
    with pytest.raises(ValueError) as error:
        scincus.dem.run(path)
    assert str(error.value) == message
    with pytest.raises(FileNotFoundError):
        scincus.dem.run(tmp_path / "missing.toml")
    with pytest.raises(ValueError, match="non-negative"):
        scincus.dem.run(SCENE, steps=-1)
