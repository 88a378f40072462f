# `syncseg bench python` runs its python3 child on the build's package and reports the
# medians of both routes and their ratio.
import re


def test_bench_python_reports_medians_and_the_ratio(cli):
    out = cli("bench", "python", "--repeats", 3, "--batch", 200).stdout
    window = re.search(r"Python ([0-9.e+-]+) ms, ps::find_windows ([0-9.e+-]+) ms; ratio ([0-9.e+-]+)", out)
    assert window, out
    python_ms, cpp_ms, ratio = map(float, window.groups())
    assert python_ms > 0 and cpp_ms > 0
    # The times are printed to 4 significant digits, the ratio to 3 decimals: they agree to that.
    assert abs(ratio - python_ms / cpp_ms) <= 2e-3 * ratio + 1e-3
    assert re.search(r"closed_forms\(0.5, 0.5\).*Python [0-9.e+-]+ µs, ps::closed_form_window [0-9.e+-]+ µs", out)


def test_bench_python_refuses_a_folder_without_the_package(cli, tmp_path):
    done = cli("bench", "python", "--module", tmp_path, check=False)
    assert done.returncode == 2
    assert "--module" in done.stderr and "no syncseg package" in done.stderr
