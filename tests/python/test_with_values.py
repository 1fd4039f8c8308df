"""Mechanism.with_values changes the TOML document by the file's key paths: each kind of key gives what
`equibal solve` gives on the hand-edited file."""
import numpy as np
import pytest

from conftest import SOURCE_DIR, cli_results, edit_toml
from results_view import compare

PAPER = SOURCE_DIR / "examples" / "paper.toml"
FOUR_BAR = SOURCE_DIR / "examples" / "four_bar.toml"


def solve_edited(tmp_path, source, edits):
    """results.json of the command line on `source` edited by hand: edits are (table, key, TOML literal)."""
    text = source.read_text()
    for table, key, literal in edits:
        text = edit_toml(text, table, key, literal)
    edited = tmp_path / source.name  # the same file name: the same default name and messages
    edited.write_text(text)
    return cli_results(tmp_path, edited)


CASES = [
    # (file, {key path: value}, hand edits), one per kind of key
    (PAPER, {"mechanism.coupler_length": 0.45, "balancing.nu": 0.3},
     [("mechanism", "coupler_length", "0.45"), ("balancing", "nu", "0.3")]),                      # numbers
    (PAPER, {"balancing.states": 181}, [("balancing", "states", "181")]),                          # an integer
    (PAPER, {"mechanism.speed_rpm": 800}, [("mechanism", "speed_rpm", "800")]),                    # an integer as a number
    (PAPER, {"name": "renamed"}, [("", "name", '"renamed"')]),                                     # a top-level string
    (FOUR_BAR, {"mechanism.assembly": "crossed"}, [("mechanism", "assembly", '"crossed"')]),      # a string of a four-bar
    (PAPER, {"mechanism.slider_line_point": [0.0, 0.05]},
     [("mechanism", "slider_line_point", "[0.0, 0.05]")]),                                        # an array
    (PAPER, {"design.upper[0]": 0.5},
     [("design", "upper", "[0.5, 0.25, 0.25, 0.630007166350541, 0.4, 0.4]")]),                   # an element
    (PAPER, {"mass.slider": 0.7, "mechanism.triangle_orientation_deg": 30.0},
     [("mass", "slider", "0.7"), ("mechanism", "triangle_orientation_deg", "30.0")]),             # a key the file lacks
    (FOUR_BAR, {"mechanism.rocker_pivot": np.array([0.31, 0.01]), "mass.rocker": np.float64(1.5)},
     [("mechanism", "rocker_pivot", "[0.31, 0.01]"), ("mass", "rocker", "1.5")]),                 # NumPy values
]


@pytest.mark.parametrize("source,values,edits", CASES, ids=[",".join(c[1]) for c in CASES])
def test_each_kind_of_key_gives_the_hand_edited_file(equibal, tmp_path, source, values, edits):
    changed = equibal.load(source).with_values(values)
    sol = equibal.solve(changed)
    compare(solve_edited(tmp_path, source, edits), sol)
    # and the document's own text solves to the same (what the report echoes is what was computed)
    again = tmp_path / "again" / source.name
    again.parent.mkdir()
    again.write_text(changed.toml)
    compare(cli_results(tmp_path / "again", again), sol)


def test_a_table_the_file_lacks_is_made(equibal, tmp_path):
    text = PAPER.read_text().split("[balancing]")[0]
    m = equibal.loads(text, "nobalancing.toml")
    assert m.get("balancing.nu") is None and m.nu == 0.5  # the default
    changed = m.with_values({"balancing.nu": 0.25, "balancing.states": 91})
    assert (changed.nu, changed.states) == (0.25, 91)
    assert changed.get("balancing.states") == 91


def test_copies_are_independent_and_later_values_win(equibal):
    paper = equibal.paper()
    a = paper.with_values({"balancing.nu": 0.2})
    b = a.with_values({"balancing.nu": 0.9, "mechanism.coupler_length": 0.5})
    assert (paper.nu, a.nu, b.nu) == (0.5, 0.2, 0.9)
    assert paper.get("mechanism.coupler_length") == 0.4 and b.get("mechanism.coupler_length") == 0.5
    assert equibal.solve(b).mechanism["coupler_length_m"] == 0.5
    assert paper.get("design.upper[1]") == 0.25 and paper.get("design.upper") == [0.780044250948621, 0.25, 0.25,
                                                                                 0.630007166350541, 0.4, 0.4]
