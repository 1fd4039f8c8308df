"""examples/study.py's numbers are those of one solve per design."""
import importlib.util

import numpy as np
import pytest

from conftest import SOURCE_DIR


def test_the_study_grid_is_one_solve_per_design(equibal):
    spec = importlib.util.spec_from_file_location("study", SOURCE_DIR / "examples" / "study.py")
    study = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(study)
    lengths, nus = np.array([0.3, 0.45, 0.6]), np.array([0.0, 0.7])
    objective, reduction = study.study(lengths, nus)
    assert objective.shape == (2, 3)
    for i, nu in enumerate(nus):
        for j, length in enumerate(lengths):
            sol = equibal.solve(equibal.paper().with_values({"mechanism.coupler_length": length, "balancing.nu": nu}))
            assert (sol.nu, sol.mechanism["coupler_length_m"]) == (nu, length)
            assert objective[i, j] == sol.balanced.objective
            for k in ("torque", "force_x", "force_y"):
                expected = sol.reduction_percent[k]
                assert (np.isnan(reduction[k][i, j]) if expected is None else reduction[k][i, j] == expected)
    # the grid's corners are different designs
    assert objective[0, 0] != objective[0, 2] and objective[0, 0] != objective[1, 0]
