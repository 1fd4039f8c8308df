"""The files the module writes are the command line's: the same names and the same bytes (less the
optimiser's wall time), written by the same stages in one transaction."""
import json
import os
import re
import struct
import subprocess

import pytest

from conftest import SOURCE_DIR, run_cli

FOUR_BAR = SOURCE_DIR / "examples" / "four_bar.toml"


def files_of(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())


def normalised(name, data):
    """The bytes with the optimiser's wall time (the one thing two runs of a problem differ in) blanked."""
    if name == "results.json":
        doc = json.loads(data)
        doc["optimizer"]["seconds"] = 0.0
        return json.dumps(doc, sort_keys=True).encode()
    if name == "report.pdf":  # its text (pdftotext), the rest of its bytes depends on the text's glyphs
        data = subprocess.run(["pdftotext", "-layout", "-", "-"], input=data, capture_output=True, check=True).stdout
    if name in ("report.html", "report.pdf"):  # "0.415 ms" with a thin space in the optimiser's record
        return re.sub(rb"\d+(\.\d+)?(\xe2\x80\x89| )m?s\b", b"<time>", data)
    return data


def assert_same_files(cli_folder, py_folder):
    assert files_of(py_folder) == files_of(cli_folder)
    for name in files_of(cli_folder):
        a, b = (cli_folder / name).read_bytes(), (py_folder / name).read_bytes()
        assert normalised(name, a) == normalised(name, b), name


def test_write_is_equibal_solve(equibal, tmp_path):
    run_cli("solve", FOUR_BAR, "--out", tmp_path / "cli")
    written = equibal.solve(equibal.load(FOUR_BAR)).write(tmp_path / "py")
    assert sorted(written) == ["curves.csv", "results.json"]
    assert_same_files(tmp_path / "cli", tmp_path / "py")


def test_plot_is_equibal_plot_with_its_options(equibal, tmp_path):
    run_cli("plot", FOUR_BAR, "--size", "ieee", "--dpi", "100", "--format", "svg,png", "--pose", "30",
            "--out", tmp_path / "cli")
    sol = equibal.solve(equibal.load(FOUR_BAR))
    written = sol.plot(tmp_path / "py", size="ieee", dpi=100, format="svg,png", pose=30)
    assert sorted(written) == files_of(tmp_path / "cli")
    assert_same_files(tmp_path / "cli", tmp_path / "py")
    figures = sol.figures(size="ieee", pose=30)
    assert {f"{name}.svg" for name in figures} == {n for n in written if n.endswith(".svg")}
    fig3 = figures["fig3"]
    assert fig3.svg() == (tmp_path / "cli" / "fig3.svg").read_text()
    assert fig3.png(100) == (tmp_path / "cli" / "fig3.png").read_bytes()


def test_figures_show_themselves(equibal):
    fig3 = equibal.solve(equibal.paper()).figures()["fig3"]
    png = fig3._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", png[16:24])
    assert width == round(fig3.width_pt / 72 * 110) and height == round(fig3.height_pt / 72 * 110)
    first, second = fig3._repr_svg_(), fig3._repr_svg_()
    assert first.startswith("<svg") and second.startswith("<svg")
    ids = lambda svg: set(re.findall(r'id="([^"]+)"', svg))
    assert ids(first) and not ids(first) & ids(second)  # two figures in one notebook share no id
    assert fig3.pdf()[:5] == b"%PDF-"


def test_report_is_equibal_run(equibal, tmp_path):
    run_cli("run", FOUR_BAR, "--no-animation", "--nu-steps", "5", "-q", "--out", tmp_path / "cli")
    sol = equibal.solve(equibal.load(FOUR_BAR))
    written = sol.report(tmp_path / "py", animation=False, nu_steps=5)
    assert sorted(written) == files_of(tmp_path / "cli")
    assert_same_files(tmp_path / "cli", tmp_path / "py")


def test_the_paper_is_reported_as_the_command_line_reports_it(equibal, tmp_path):
    """paper() is the command line's run without a file, word for word; a copy with values set says which."""
    run_cli("run", "--no-animation", "--nu-steps", "3", "-q", "--out", tmp_path / "cli")
    equibal.solve(equibal.paper()).report(tmp_path / "py", animation=False, nu_steps=3)
    assert_same_files(tmp_path / "cli", tmp_path / "py")
    assert "from the paper&#39;s case (embedded)." in (tmp_path / "py" / "report.html").read_text()

    changed = equibal.paper().with_values({"balancing.nu": 0.3, "mechanism.coupler_length": 0.45,
                                           "design.upper[0]": 0.2})
    equibal.solve(changed).report(tmp_path / "changed", animation=False, nu_steps=3)
    assert ("from paper.toml (embedded) with balancing.nu, mechanism.coupler_length and design.upper[0] set "
            "from Python.") in (tmp_path / "changed" / "report.html").read_text()


def gl_or_skip(error):
    if os.environ.get("CI") == "true":
        raise error
    print(f"EQUIBAL-SKIPPED: no OpenGL backend starts here ({error})")
    pytest.skip(str(error))


def test_animate_is_equibal_animate(equibal, tmp_path):
    options = ["--frames", "6", "--resolution", "256x144", "--fps", "6", "--gif-width", "128"]
    done = run_cli("animate", FOUR_BAR, *options, "-q", "--out", tmp_path / "cli", check=False)
    if done.returncode != 0:
        gl_or_skip(RuntimeError(done.stderr))
    sol = equibal.solve(equibal.load(FOUR_BAR))
    made = sol.animate(tmp_path / "py", frames=6, resolution="256x144", fps=6, gif_width=128, quiet=True)
    assert made["frames"] == 6 and made["backend"]
    assert files_of(tmp_path / "py") == files_of(tmp_path / "cli")
    for name in files_of(tmp_path / "cli"):  # the frames, the MP4 and the GIF, byte for byte
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_a_solution_shows_the_report_summary_with_fig3(equibal, tmp_path):
    run_cli("run", "--no-animation", "--nu-steps", "3", "-q", "--out", tmp_path / "cli")
    report = (tmp_path / "cli" / "report.html").read_text()
    html = equibal.solve(equibal.paper())._repr_html_()
    # the report's shaking table, cell for cell, and its highlights, line for line
    table = re.search(r'<div class="table-wrap" id="table-3">.*?</div>', report, re.S)
    assert table and table.group(0) in html
    highlights = re.search(r'<ul class="highlights">.*?</ul>', report, re.S).group(0)
    assert highlights in html
    assert html.count("<svg") == 1 and 'id="fig3"' in html


def test_sweep_is_equibal_sweep(equibal, tmp_path):
    run_cli("sweep", FOUR_BAR, "--nu-steps", "6", "--out", tmp_path / "cli")
    front = equibal.sweep(equibal.load(FOUR_BAR), nu_steps=6)
    assert front.to_csv() == (tmp_path / "cli" / "pareto.csv").read_text()
    assert front.figure().svg() == (tmp_path / "cli" / "pareto.svg").read_text()
    # the columns are pareto.csv's, by name
    rows = [line.split(",") for line in front.to_csv().splitlines()]
    header = rows[0]
    for i, nu in enumerate(front.nu):
        assert float(rows[i + 1][header.index("nu")]) == nu
        assert float(rows[i + 1][header.index("objective")]) == front.objective[i]
        assert [float(rows[i + 1][header.index(v)]) for v in front.design_variables] == list(front.z[i])
    # and its files, written by the command line's stage, are equibal sweep's, byte for byte
    written = front.write(tmp_path / "py")
    assert sorted(written) == files_of(tmp_path / "cli")
    for name in files_of(tmp_path / "cli"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
