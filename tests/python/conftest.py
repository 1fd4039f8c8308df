"""Shared fixtures of the Python module's tests (registered in CTest: `ctest --test-dir build -L python`).

CTest gives the module's folder on PYTHONPATH, the command line as EQUIBAL_EXECUTABLE and the project's
root as EQUIBAL_SOURCE_DIR, so that every test compares the module with the command line's own output.
"""
import json
import os
import pathlib
import re
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("EQUIBAL_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXECUTABLE = os.environ.get("EQUIBAL_EXECUTABLE", str(SOURCE_DIR / "build" / "equibal"))
EXAMPLES = sorted((SOURCE_DIR / "examples").glob("*.toml"))


def run_cli(*args, cwd=None, check=True):
    """Runs the command line; returns the finished process (stdout and stderr as text)."""
    done = subprocess.run([EXECUTABLE, *map(str, args)], cwd=cwd, capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"equibal {' '.join(map(str, args))} failed: {done.stderr}")
    return done


def cli_error(*args, cwd=None):
    """The command line's one-line message for a refused command (exit 2), without "equibal: error: "."""
    done = run_cli(*args, cwd=cwd, check=False)
    assert done.returncode == 2, (done.returncode, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("equibal: error: "), done.stderr
    return lines[0][len("equibal: error: "):]


def cli_results(tmp_path, *args):
    """results.json of `equibal solve <args>`, parsed."""
    out = tmp_path / "cli-solve"
    run_cli("solve", *args, "--out", out)
    return json.loads((out / "results.json").read_text())


def edit_toml(text, table, key, literal):
    """`text` with `key = literal` in [table] ("" for the top level): the line replaced where the table has
    the key, else added under the table's header (a new table at the end, a top-level key first). A hand
    edit, independent of with_values."""
    lines = text.splitlines()
    header = re.compile(r"^\s*\[([^\]]+)\]")
    current, header_at = "", -1 if table == "" else None
    for i, line in enumerate(lines):
        m = header.match(line)
        if m:
            current = m.group(1).strip()
            if current == table:
                header_at = i
            continue
        if current == table and re.match(rf"^\s*{re.escape(key)}\s*=", line):
            lines[i] = f"{key} = {literal}"
            return "\n".join(lines) + "\n"
    if header_at is None:
        lines += [f"[{table}]", f"{key} = {literal}"]
    else:
        lines.insert(header_at + 1, f"{key} = {literal}")
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="session")
def equibal():
    import equibal as module
    return module
