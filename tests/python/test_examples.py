"""The Python examples (examples/python) run and print what they promise."""

import subprocess
import sys

import pytest

from conftest import SOURCE

EXAMPLES = SOURCE / "examples" / "python"


def run(name, *args):
    out = subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_mdp_from_arrays():
    assert "Pmax = 0.5 in [" in run("mdp_from_arrays.py")


def test_algorithm1_loop():
    out = run("algorithm1_loop.py", "--episodes", "20", "--uncertainty", "0.5")
    assert "of 20 episodes arrived" in out and "step  1:" in out


def test_replace_prism_call():
    out = run("replace_prism_call.py")  # asserts PRISM's exact value itself
    assert "york_fixed_000_dist_s8_f24.prism" in out and "on the heated map: P = " in out


def test_campaign_plot(tmp_path):
    png = tmp_path / "success.png"
    out = run("campaign_plot.py", "--episodes", "100", "--out", str(png))
    assert "100 episodes a level" in out
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        pytest.skip("matplotlib is not installed: the example prints the table only")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
