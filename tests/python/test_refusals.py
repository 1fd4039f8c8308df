"""Every refusal raises equibal.InputError (a ValueError) with the command line's one line, and leaves the
interpreter and the mechanism as they were."""
import re
import shutil

import pytest

from conftest import SOURCE_DIR, cli_error, edit_toml

PAPER = SOURCE_DIR / "examples" / "paper.toml"


def without_line(message, file_name):
    """The command line's message about `file_name` without its line number: a value set by with_values is
    on no line of the file, so the module names the file and the key only."""
    return re.sub(rf"^{re.escape(file_name)}:\d+: ", f"{file_name}: ", message)


def test_input_error_is_a_value_error(equibal):
    assert issubclass(equibal.InputError, ValueError)
    assert issubclass(equibal.OutputError, OSError)


@pytest.mark.parametrize("name,text", [
    ("negative_mass.toml", PAPER.read_text().replace("crank = 1.64346901", "crank = -1")),
    ("syntax.toml", PAPER.read_text().replace("[mass]", "[mass")),
    ("typo.toml", PAPER.read_text().replace("coupler_length", "coupler_lenght")),
    ("dead_point.toml", PAPER.read_text().replace("coupler_length = 0.4", "coupler_length = 0.2")),
    ("four_bar_keys.toml", PAPER.read_text().replace("[mass]", "[mass]\nrocker = 1.0")),
    ("not_grashof.toml", (SOURCE_DIR / "examples" / "four_bar.toml").read_text().replace(
        "rocker_length = 0.2", "rocker_length = 0.05")),
])
def test_a_bad_file_is_refused_with_the_command_line_message(equibal, tmp_path, name, text):
    (tmp_path / name).write_text(text)
    expected = cli_error("solve", name, "--out", "out", cwd=tmp_path)
    with pytest.raises(equibal.InputError) as loaded:
        equibal.load(tmp_path / name)
    with pytest.raises(equibal.InputError) as parsed:
        equibal.loads(text, name)
    assert str(loaded.value).replace(str(tmp_path / name), name) == expected
    assert str(parsed.value) == expected


def test_a_missing_file_and_a_folder(equibal, tmp_path):
    for path in ("missing.toml", "."):
        expected = cli_error("solve", path, "--out", "out", cwd=tmp_path)
        with pytest.raises(equibal.InputError) as e:
            equibal.load(tmp_path / path)
        assert str(e.value).replace(str(tmp_path / path), path).replace(str(tmp_path), ".") == expected


# (key path, value, the same as a hand edit (table, key, TOML literal))
VALUE_REFUSALS = [
    ("balancing.nu", 1.5, ("balancing", "nu", "1.5")),
    ("balancing.states", 2, ("balancing", "states", "2")),
    ("balancing.states", 90.0, ("balancing", "states", "90.0")),
    ("mass.crank", -1.0, ("mass", "crank", "-1.0")),
    ("mechanism.coupler_length", "long", ("mechanism", "coupler_length", '"long"')),
    ("mechanism.linkage", "six_bar", ("mechanism", "linkage", '"six_bar"')),
    ("mechanism.coupler_lenght", 0.4, ("mechanism", "coupler_lenght", "0.4")),
    ("design.initial", [0.1, 0.1], ("design", "initial", "[0.1, 0.1]")),
    ("name", "a/b", ("", "name", '"a/b"')),
    ("balancing.nu", float("nan"), ("balancing", "nu", "nan")),
]


@pytest.mark.parametrize("key,value,edit", VALUE_REFUSALS, ids=[f"{k}={v!r}" for k, v, _ in VALUE_REFUSALS])
def test_a_bad_value_is_refused_with_the_command_line_message(equibal, tmp_path, key, value, edit):
    shutil.copy(PAPER, tmp_path / "paper.toml")
    (tmp_path / "paper.toml").write_text(edit_toml(PAPER.read_text(), *edit))
    expected = without_line(cli_error("solve", "paper.toml", "--out", "out", cwd=tmp_path), "paper.toml")
    m = equibal.loads(PAPER.read_text(), "paper.toml")
    with pytest.raises(equibal.InputError) as e:
        m.with_values({key: value})
    assert str(e.value) == expected
    assert equibal.solve(m).nu == 0.5  # the mechanism is as it was


def test_an_element_of_a_refused_array_keeps_its_line(equibal, tmp_path):
    # design.upper[0] below design.lower[0]: the reader names lower's element, on its line in the file
    (tmp_path / "paper.toml").write_text(PAPER.read_text().replace("[0.780044250948621,", "[-1.0,"))
    expected = cli_error("solve", "paper.toml", "--out", "out", cwd=tmp_path)
    assert re.match(r"paper\.toml:\d+: ", expected)
    with pytest.raises(equibal.InputError) as e:
        equibal.loads(PAPER.read_text(), "paper.toml").with_values({"design.upper[0]": -1.0})
    assert str(e.value) == expected


@pytest.mark.parametrize("key,value,words", [
    ("design.upper[6]", 0.1, "cannot set element 6: design.upper has 6 elements"),
    ("mechanism.coupler_length[0]", 0.1, "cannot set an element: mechanism.coupler_length is a number"),
    ("balancing.nu.x", 0.1, "cannot be set: balancing.nu is a number, not a table"),
    ("mechanism..x", 0.1, "not a key path"),
    ("design.upper[x]", 0.1, "an index must be written [N]"),
    ("balancing.nu", {"a": 1}, "cannot be set to a dict"),
    ("balancing.states", 2**70, "does not fit in 64 bits"),
])
def test_a_key_path_that_cannot_be_set_names_the_key(equibal, key, value, words):
    with pytest.raises(equibal.InputError) as e:
        equibal.paper().with_values({key: value})
    assert str(e.value).startswith(f"paper.toml (embedded): {key}: ") and words in str(e.value), str(e.value)


@pytest.mark.parametrize("method,kwargs,command", [
    ("plot", {"dpi": 10}, ["plot", "--dpi", "10"]),
    ("plot", {"size": "a4"}, ["plot", "--size", "a4"]),
    ("plot", {"format": "gif"}, ["plot", "--format", "gif"]),
    ("plot", {"pose": -5}, ["plot", "--pose", "-5"]),
    ("animate", {"resolution": "9x9"}, ["animate", "--resolution", "9x9"]),
    ("animate", {"fps": 0.5}, ["animate", "--fps", "0.5"]),
    ("animate", {"gl": "vulkan"}, ["animate", "--gl", "vulkan"]),
    ("report", {"nu_steps": 1}, ["run", "--nu-steps", "1"]),
    ("report", {"max_output": "1kB"}, ["run", "--max-output", "1kB"]),
])
def test_a_bad_option_is_refused_with_the_command_line_message(equibal, tmp_path, method, kwargs, command):
    expected = cli_error(*command, "--out", "out", cwd=tmp_path)
    sol = equibal.solve(equibal.paper())
    with pytest.raises(equibal.InputError) as e:
        getattr(sol, method)(tmp_path / "out", **kwargs)
    assert str(e.value) == expected
    assert not (tmp_path / "out").exists()  # nothing written


def test_an_unwritable_folder_is_refused_with_the_command_line_message(equibal, tmp_path):
    (tmp_path / "file").write_text("in the way")
    expected = cli_error("solve", "--out", "file", cwd=tmp_path)
    sol = equibal.solve(equibal.paper())
    with pytest.raises(equibal.OutputError) as e:
        sol.write(tmp_path / "file")
    assert str(e.value).replace(str(tmp_path / "file"), "file") == expected


def test_wrong_types_are_python_errors(equibal):
    with pytest.raises(TypeError):
        equibal.solve_many([equibal.paper(), "paper.toml"])
    with pytest.raises(TypeError):
        equibal.solve(equibal.paper()).plot("out", colour="red")
    with pytest.raises(ValueError):
        equibal.solve_many([equibal.paper()], threads=-1)
    with pytest.raises(equibal.InputError) as e:
        equibal.sweep(equibal.paper(), nu_steps=1)
    assert str(e.value).startswith("--nu-steps: ")
