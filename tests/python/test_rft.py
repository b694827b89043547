"""scincus.rft.solve and sweep against `scincus rft --json` / `scincus rft sweep --json` on the same
body, wave, medium and solver settings: bit-identical numbers. The command line takes mm where the
module takes m (--length-mm 90 is length_m = 90 * 1e-3, as core::mm_to_m converts it)."""
import pytest

import scincus
from conftest import cli_error

# One setting of every kind the command line passes on: wave, body (mm -> m), solver, head drag.
CLI_ARGS = ["--a-over-lambda", "0.25", "--xi", "1.2", "--length-mm", "90", "--width-mm", "12",
            "--head-drag", "0.5", "--elements", "40", "--phases", "48",
            "--positions-svl", "0.3,0.6,0.9", "--svl-over-length", "0.62"]
KEYWORDS = dict(a_over_lambda=0.25, xi=1.2, length_m=90 * 1e-3, width_m=12 * 1e-3, head_drag=0.5,
                elements=40, phases=48, positions_svl=[0.3, 0.6, 0.9], svl_over_length=0.62)


def assert_same_solve(p, expected):
    assert p.termination == expected["termination"] == "converged"
    assert p.message == expected["message"]
    assert p.eta == expected["eta"]
    assert p.speed_bl_per_cycle == expected["speed_bl_per_cycle"]
    assert p.lambda_over_length == expected["lambda_over_L"]
    assert p.power_w == expected["power_w"]
    assert p.cost_of_transport == expected["cot"]
    assert p.v_torque_over_v_curvature == expected["v_torque_over_v_curvature"]
    assert p.side_mismatch == expected["torque_side_mismatch"]
    assert p.recoil_fallback_phases == expected["recoil_fallback_phases"]
    assert len(p.positions) == len(expected["positions"])
    for q, want in zip(p.positions, expected["positions"]):
        assert q.s_svl == want["s_svl"] and q.s_m == want["s_m"]
        assert q.left.onset_phase == want["onset_phase"]
        assert q.left.offset_phase == want["offset_phase"]
        assert q.left.phase_lag == want["phase_lag"]


def test_solve_matches_cli(cli_json):
    expected = cli_json("rft", *CLI_ARGS)
    assert_same_solve(scincus.rft.solve(**KEYWORDS), expected)
    assert expected["settings"]["elements"] == 40 and expected["settings"]["phases"] == 48


def test_solve_defaults_and_media_match_cli(cli_json):
    # No settings: the command line's defaults are the structs' defaults; the default medium and
    # a shipped one by name, as --medium.
    assert_same_solve(scincus.rft.solve(), cli_json("rft"))
    assert_same_solve(scincus.rft.solve("placeholder", elements=24),
                      cli_json("rft", "--medium", "placeholder", "--elements", "24"))


def test_solve_recoil_matches_cli(cli_json):
    expected = cli_json("rft", "--recoil", "--elements", "24", "--phases", "32")
    assert_same_solve(scincus.rft.solve(recoil=True, elements=24, phases=32), expected)


def test_sweep_matches_cli(cli_json):
    expected = cli_json("rft", "sweep", "--from", "0.1", "--to", "0.4", "--steps", "4",
                        "--elements", "24", "--phases", "32")
    s = scincus.rft.sweep(0.1, 0.4, 4, elements=24, phases=32)
    rows = expected["rows"]
    assert s.parameter == expected["parameter"] == "a-over-lambda"
    assert [r.value for r in s.rows] == [r["a_over_lambda"] for r in rows]
    assert [r.eta for r in s.rows] == [r["eta"] for r in rows]
    assert [r.speed_bl_per_cycle for r in s.rows] == [r["speed_bl_per_cycle"] for r in rows]
    assert [r.termination for r in s.rows] == [r["termination"] for r in rows]
    assert s.peak_value == expected["peak_a_over_lambda"]
    assert s.peak_speed_bl_per_cycle == expected["peak_speed_bl_per_cycle"]
    assert s.peak_at_edge == expected["peak_at_edge"]


def test_solve_bad_arguments(cli):
    # The library's validation, with the message the command line prints for the same value
    # (which names the flag where the module names the keyword).
    with pytest.raises(ValueError) as error:
        scincus.rft.solve(elements=0)
    assert str(error.value) == "elements = 0: must be in [1, 100000]"
    assert cli_error(cli("rft", "--elements", "0", check=False)) == \
        "command line: --" + str(error.value)
    # The body and wave checks name the keyword a caller typed (the TOML key), not a flag.
    for keyword, value, message in [
            ("a_over_lambda", -1.0, "a_over_lambda = -1: must be finite and >= 0"),
            ("length_m", -0.1, "length_m = -0.1: must be finite and > 0"),
            ("width_m", 0.0, "width_m = 0: must be finite and > 0"),
            ("head_drag", -1.0, "head_drag = -1: must be none, plate or a finite fraction >= 0")]:
        with pytest.raises(ValueError) as error:
            scincus.rft.solve(**{keyword: value})
        assert str(error.value) == message
    with pytest.raises(FileNotFoundError) as error:
        scincus.rft.solve("no_such_medium.toml")
    assert str(error.value) == cli_error(cli("rft", "--medium", "no_such_medium.toml",
                                             check=False))
    with pytest.raises(TypeError, match="unexpected keyword argument 'length_mm'"):
        scincus.rft.solve(length_mm=90)
    with pytest.raises(TypeError, match="an integer"):
        scincus.rft.solve(elements=40.0)
