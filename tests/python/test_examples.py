"""examples/python/, each run as a user runs it (a fresh interpreter), in under a minute."""
import os
import re
import subprocess
import sys

import pytest

import plcbc

SOURCE = os.environ.get("PLCBC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def run(script, *args):
    done = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python", script),
                           *map(str, args)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_regions_plot(tmp_path):
    png = tmp_path / "regions.png"
    out = run("regions.py", png)
    # 21 regions: the oracle's count for this problem (docs/mpqp.md).
    assert "21 regions, certified: True" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# Only a plcbc built with libtorch trains (plcbc.Clone is None without it).
if plcbc.Clone is not None:
    def test_own_environment_fine_tuning(tmp_path):
        out = run("own_env.py", tmp_path)
        evals = {algo: [float(v) for v in re.findall(r"\d+:(-?[\d.]+)", line)]
                 for algo, line in (l.split(" ", 1) for l in out.splitlines()
                                    if l.startswith(("plcbc ", "ddpg ")))}
        assert len(evals["plcbc"]) == len(evals["ddpg"]) == 8
        # PLCBC starts at the MPC; DDPG starts from a random network, far worse.
        assert evals["plcbc"][0] > evals["ddpg"][0]
        for algo in ("plcbc", "ddpg"):
            assert (tmp_path / algo / "progress.csv").exists()
        assert (tmp_path / "progress.png").read_bytes()[:4] == b"\x89PNG"

