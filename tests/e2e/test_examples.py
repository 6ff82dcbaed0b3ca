"""The examples run against a real qstrrd and print what the README shows."""

import re
import subprocess
import sys

from conftest import REPO_ROOT


def test_the_garage(qstrrd):
    script = REPO_ROOT / "examples" / "garage" / "garage.py"
    r = subprocess.run([sys.executable, str(script), "--server", qstrrd.address, "--prefix", "g"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    out = r.stdout
    # The car's front (2.25 m ahead of its centre) reaches the garage at x = 0 after
    # (6 - 2.25) m at 10 km/h: 1.35 s.
    enter = re.search(r"^\s+([\d.]+) s  onEnter\s+car -> garage$", out, re.M)
    assert enter and abs(float(enter.group(1)) - 3.75 / (10 / 3.6)) < 0.01, out
    assert re.search(r"onEnter\s+car -> P3", out), out
    for camera in ("cam-1-view", "cam-2-view", "cam-3-view", "cam-4-view", "cam-5-view"):
        assert re.search(rf"^{camera} \|[\u2588\u00b7]{{60}}\|", out, re.M), out
    blind = re.findall(r"^\s+([\d.]+) s \.\.\s+([\d.]+) s$", out, re.M)
    assert len(blind) == 2 and float(blind[0][0]) == 0.0, out  # before the first camera, a gap
