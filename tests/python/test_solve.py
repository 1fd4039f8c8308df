"""equibal.solve gives results.json's numbers, number for number, on every example and the paper's case."""
import json

import numpy as np
import pytest

from conftest import EXAMPLES, cli_results
from results_view import compare


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.stem)
def test_solve_equals_the_command_line_on_every_example(equibal, tmp_path, example):
    sol = equibal.solve(equibal.load(str(example)))
    compare(cli_results(tmp_path, example), sol)


def test_the_paper_embedded_is_the_command_line_without_a_file(equibal, tmp_path):
    sol = equibal.solve(equibal.paper())
    compare(cli_results(tmp_path), sol)
    # the paper's reported optimum of xC2 (Table 2), and r1 without effect (kept at z0), as a check of the case
    assert sol.balanced.z[4] == pytest.approx(0.134781419546191, rel=1e-4)
    assert sol.no_effect == ["r1"] and sol.balanced.z[0] == sol.initial.z[0]


def test_to_json_is_results_json(equibal, tmp_path):
    example = next(p for p in EXAMPLES if p.stem == "four_bar")
    cli = cli_results(tmp_path, example)
    ours = json.loads(equibal.solve(equibal.load(example)).to_json())
    for doc in (cli, ours):
        doc["optimizer"]["seconds"] = 0.0
    assert ours == cli


def test_curves_are_arrays_of_one_entry_per_state(equibal):
    sol = equibal.solve(equibal.paper().with_values({"balancing.states": 73}))
    assert sol.crank_angle_deg.shape == (73,)
    for d in (sol.initial, sol.balanced):
        for series in (d.torque, d.force_x, d.force_y, d.motor_torque):
            assert isinstance(series, np.ndarray) and series.shape == (73,)
        assert d.joints["B"].shape == (73, len(sol.joint_components["B"]))
        # the peak is the largest |value| of its curve, the RMS over each pose once (the last state repeats
        # the first)
        assert d.peak["torque"] == np.max(np.abs(d.torque))
        assert d.rms["force_x"] == pytest.approx(np.sqrt(np.mean(d.force_x[:-1] ** 2)), rel=1e-12)
