"""scaling_plot.py on the JSON of a scaling_benchmark run of a few fast cases (one of them refused for
memory), so that the table and plot code keeps working with the benchmark's output. Checks the tables'
structure and the notes, never a timing. CTest runs it (benchmarks.scaling_plot) with the benchmark
program in $SCALING_BENCHMARK."""
import os
import re
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "scaling_plot.py")
FAST_CASES = ("^(single|fuzzylite)/2x5$|^(batch|gd_epoch)/2x5/samples:1000$|"
              "^ls_conclusions/(2x5|6x10)/samples:1000$")
TIME = r"[0-9.]+ (ns|µs|ms|s)"


def run(args):
    return subprocess.run(args, capture_output=True, text=True)


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("scaling") / "results.json")
    done = run([os.environ["SCALING_BENCHMARK"], "--benchmark_filter=" + FAST_CASES, "--benchmark_min_time=0.01",
                "--max-memory=1G", "--benchmark_out=" + path, "--benchmark_out_format=json"])
    assert done.returncode == 0, done.stderr
    return path


def script(*args):
    return run([sys.executable, SCRIPT] + list(args))


def row(text, label):
    rows = [line for line in text.splitlines() if line.startswith("| " + label + " |")]
    return [cell.strip() for cell in rows[0].strip("|").split("|")] if rows else None


def test_tables_and_plot(results, tmp_path):
    table, png = str(tmp_path / "table.md"), str(tmp_path / "plot.png")
    done = script(results, "--table", table, "--plot", png)
    assert done.returncode == 0, done.stderr
    with open(table) as f:
        text = f.read()
    evaluation = text[:text.index("One gd epoch")]
    cells = row(evaluation, "2 × 5")
    assert cells is not None, text
    assert cells[1] == "25"
    assert re.fullmatch(TIME, cells[2]) and re.fullmatch(TIME, cells[3]), cells
    assert re.fullmatch(r"[0-9]+×", cells[4]), cells
    assert re.fullmatch(TIME, cells[5]), cells
    gd = text[text.index("One gd epoch"):text.index("One ls_conclusions")]
    assert "N = 10^3" in gd and re.fullmatch(TIME, row(gd, "2 × 5")[2])
    ls = text[text.index("One ls_conclusions"):]
    assert re.fullmatch(TIME + r", [0-9.]+ [kMG]?B \(est\. [0-9.]+ [kMG]?B\)", row(ls, "2 × 5")[2])
    assert row(ls, "6 × 10") == ["6 × 10", "1,000,000", "skipped [1]"]
    note = [line for line in text.splitlines() if line.startswith("- [1] ")]
    assert len(note) == 1 and "1000000 conclusions would take" in note[0] and "1 GB" in note[0], text
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_later_file_replaces_the_same_case(results):
    once, twice = script(results), script(results, results)
    assert once.returncode == 0 and twice.returncode == 0
    measured = [line for line in twice.stdout.splitlines() if line.startswith("Measured ")]
    assert len(measured) == 2  # one context line per file
    assert once.stdout.replace(measured[0] + "\n", "") == twice.stdout.replace(measured[0] + "\n", "")


def test_bad_input_writes_nothing(results, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("not json")
    table = tmp_path / "table.md"
    done = script(str(bad), "--table", str(table))
    assert done.returncode == 2
    assert done.stderr.startswith("scaling_plot.py: error: " + str(bad) + ": not JSON")
    assert not table.exists()
    with open(results) as f:
        before = f.read()
    done = script(results, "--table", results)
    assert done.returncode == 2 and "an output never replaces it" in done.stderr
    with open(results) as f:
        assert f.read() == before


def test_benchmark_flags():
    program = os.environ["SCALING_BENCHMARK"]
    full = run([program, "--benchmark_list_tests"]).stdout.split()
    quick = run([program, "--quick", "--benchmark_list_tests"]).stdout.split()
    assert 0 < len(quick) < len(full)
    assert "gd_epoch/8x5/samples:20000" in full and "gd_epoch/8x5/samples:20000" not in quick
    assert "batch/6x10/samples:10000" in full and "batch/6x10/samples:10000" not in quick
    done = run([program, "--max-memory=lots", "--benchmark_list_tests"])
    assert done.returncode == 2 and "--max-memory" in done.stderr
