"""A Solution read back into the shape of results.json through the module's attributes, and a comparison
that walks results.json number by number. The mapping is written here from results.json's documented keys
(README "Outputs"), independently of the module's C++ code, so that a number the module names wrongly
(or misses) fails the comparison."""
import math

import numpy as np

# Timings: the only numbers of results.json that differ between two runs of one problem.
VOLATILE = {("optimizer", "seconds")}


def listed(value):
    """NumPy arrays as nested lists, dicts and lists recursively, the rest as it is."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, dict):
        return {k: listed(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [listed(v) for v in value]
    return value


def design_point(d):
    return {"z": d.z, "objective": d.objective, "peak": d.peak, "rms": d.rms,
            "rms_force_coefficient": d.rms_force_coefficient, "rms_torque_coefficient": d.rms_torque_coefficient}


def curves(sol, d):
    joints = {name: {c: d.joints[name][:, i] for i, c in enumerate(sol.joint_components[name])}
              for name in sol.joint_components}
    return {"torque": d.torque, "force_x": d.force_x, "force_y": d.force_y, "motor_torque": d.motor_torque,
            "force_coefficient": d.force_coefficient, "torque_coefficient": d.torque_coefficient, "joints": joints}


def geometry(sol):
    g = dict(sol.geometry)
    for label, d in (("initial", sol.initial), ("balanced", sol.balanced)):
        g[label] = {"point_masses": d.point_masses, "centre_of_mass": d.centre_of_mass}
    return g


def kinematic_groups(sol):
    return {name: {**sol.kinematic_group_info[name], "values": values} for name, values in sol.kinematic_groups.items()}


def results_view(sol):
    """Everything results.json holds, read from the Solution's attributes (its strings included)."""
    return listed({
        "name": sol.name, "linkage": sol.linkage, "design_variables": sol.design_variables,
        "nu": sol.nu, "states": sol.states,
        "initial": design_point(sol.initial), "balanced": design_point(sol.balanced),
        "bounds": sol.bounds, "reduction_percent": sol.reduction_percent, "summary": sol.summary,
        "no_effect": sol.no_effect, "optimizer": sol.optimizer, "mechanism": sol.mechanism,
        "curves": {"crank_angle_deg": sol.crank_angle_deg, "initial": curves(sol, sol.initial),
                   "balanced": curves(sol, sol.balanced), "dimensionless": sol.dimensionless,
                   "kinematic_groups": kinematic_groups(sol)},
        "geometry": geometry(sol),
    })


def differences(expected, got, path=()):
    """Where `got` differs from `expected` (results.json): every number must be equal (the same double),
    every string the same; keys of `expected` missing from `got` are differences. Returns a list of paths."""
    if path in VOLATILE:
        return []
    where = ".".join(map(str, path))
    if isinstance(expected, dict):
        if not isinstance(got, dict):
            return [f"{where}: not a dict"]
        out = []
        for k, v in expected.items():
            if k not in got:
                out.append(f"{where}.{k}: missing")
            else:
                out += differences(v, got[k], path + (k,))
        return out
    if isinstance(expected, list):
        if not isinstance(got, list) or len(got) != len(expected):
            return [f"{where}: {len(expected)} elements, got {got if not isinstance(got, list) else len(got)}"]
        out = []
        for i, (a, b) in enumerate(zip(expected, got)):
            out += differences(a, b, path + (i,))
            if len(out) > 20:
                break
        return out
    if isinstance(expected, bool) or isinstance(expected, str) or expected is None:
        return [] if expected == got and type(expected) == type(got) else [f"{where}: {expected!r} != {got!r}"]
    if isinstance(got, bool) or not isinstance(got, (int, float)):
        return [f"{where}: {expected!r} != {got!r}"]
    same = expected == got or (math.isnan(expected) and math.isnan(got))
    return [] if same else [f"{where}: {expected!r} != {got!r}"]


# The keys results.json has that are not numbers of the solution (the version, the units, the conventions'
# words): the only ones results_view leaves out.
NOT_VIEWED = {"equibal_version", "units"}


def compare(results_json, sol):
    """Asserts that every number and string of results.json (less NOT_VIEWED and two sentences: the joints'
    convention and what the RMS is over) is the Solution's, and that the view has nothing results.json lacks."""
    expected = {k: v for k, v in results_json.items() if k not in NOT_VIEWED}
    expected["curves"] = {k: v for k, v in expected["curves"].items() if k != "joints_convention"}
    expected["summary"] = {k: v for k, v in expected["summary"].items() if k != "rms_over"}  # a sentence
    view = results_view(sol)
    problems = differences(expected, view)
    assert not problems, "\n".join(problems[:20])
    assert set(view) == set(expected), set(view) ^ set(expected)
