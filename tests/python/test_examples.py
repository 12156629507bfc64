"""The Python examples (examples/python/) run, short, and say what they promise."""
import re
import subprocess
import sys

from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"


def run(script, *args):
    r = subprocess.run([sys.executable, str(EXAMPLES / script), *args], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_fly_and_plot_writes_a_picture(tmp_path):
    out = tmp_path / "flight.png"
    text = run("fly_and_plot.py", "--duration", "5", "--out", str(out))
    assert "mean load error" in text
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000


def test_own_loop_estimates_the_gust_it_is_given():
    text = run("own_loop.py", "--duration", "20")
    # the gust is 0.02 N on 0.05 kg: 0.4 m/s^2 along x, what the UDE's estimate tends to
    estimate = float(re.search(r"along x at the end: (-?[\d.]+)", text).group(1))
    assert 0.3 < estimate < 0.5, text


def test_policies_prints_both_mean_returns():
    text = run("policies.py", "--num-envs", "4", "--duration", "2")
    returns = [float(x) for x in re.findall(r"mean return\s+(-?[\d.]+)", text)]
    assert len(returns) == 2 and all(r < 0 for r in returns), text
