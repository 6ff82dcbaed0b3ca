"""The examples run against a real qstrrd and print what the README shows."""

import re
import subprocess
import sys

import pytest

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
    for camera in ("cam-1-view", "cam-2-view", "cam-3-view", "cam-4-view", "cam-5-view",
                   "cam-6-view"):
        assert re.search(rf"^{camera} \|[\u2588\u00b7]{{60}}\|", out, re.M), out
    blind = re.findall(r"^\s+([\d.]+) s \.\.\s+([\d.]+) s$", out, re.M)
    # Blind only in the garage: from when it drives in (not on the ramp before) to the first
    # camera, and between two cameras.
    assert len(blind) == 2 and float(blind[0][0]) == float(enter.group(1)), out
    # The floor: each DORI level sees less; the pillar in cam-6's view hides some of it.
    floor = {m.group(1): (float(m.group(2)), float(m.group(3)))
             for m in re.finditer(r"^  (whole frusta|recognition|identification)\s+([\d.]+)\s+"
                                  r"[\d.]+%\s+([\d.]+)", out, re.M)}
    assert len(floor) == 3, out
    assert floor["whole frusta"][0] > floor["recognition"][0] > floor["identification"][0] > 0
    for seen, blind_area in floor.values():
        assert seen + blind_area == pytest.approx(1008 - 6 * 0.36, abs=0.02), out
    assert re.search(r"^  hidden by the pillars: cam-6-view [1-9][\d.]* m2$", out, re.M), out


def test_the_garage_scenario(qstrrd, qstrr_bin, tmp_path):
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    scenario = REPO_ROOT / "examples" / "garage" / "garage.scenario"
    out = cli.out("scenario", "run", str(scenario), "--prefix", "s1", "--svg",
                  str(tmp_path / "garage.svg"))
    assert out.startswith("19 entities, 31 pose samples over 14.8 s")
    enter = re.search(r"^([\d.]+) s\s+onEnter\s+car\s+garage\s*$", out, re.M)
    assert enter and abs(float(enter.group(1)) - 3.75 / (10 / 3.6)) < 0.01, out
    assert re.search(r"onEnter\s+car\s+P3", out), out
    charts = out.split("\ncoverage of ")
    assert len(charts) == 3, out  # the events, then the two coverage statements
    assert re.findall(r"^blind\s+([\d.]+) s \.\.", charts[1], re.M) == ["1.351", "5.932"], out
    # At identification (250 px/m: 3.66 m along each camera's axis) the cameras see less, and
    # the two farthest from the car's path not at all.
    assert charts[2].startswith("s1-car at identification in s1-garage from"), charts[2]
    assert re.findall(r"^blind\s+([\d.]+) s \.\.", charts[2], re.M) == [
        "1.351", "4.656", "9.129", "13.039"], out
    assert re.search(r"^s1-cam-5-view \|\u00b7{60}\|\s+0.000 s", charts[2], re.M), out
    for n in (1, 2, 3, 4):  # a chart a coverage statement, then a plan a floor statement
        assert (tmp_path / f"garage.{n}.svg").read_text().startswith("<svg")
    assert 'class="obstacle" data-entity="s1-pillar-4"' in (tmp_path / "garage.3.svg").read_text()
    # The floor statements: the garage at 1 m, then at recognition (less seen).
    floors = out.split("\nfloor coverage of ")
    assert len(floors) == 3, out
    assert floors[1].startswith("s1-garage at 1 m above its floor (z = 1.000)\n"), floors[1]
    assert floors[2].startswith("s1-garage at 1 m above its floor (z = 1.000), at recognition\n")
    # The same scenario again under another prefix: the same events.
    doc = cli.json("scenario", "run", str(scenario), "--prefix", "s2")
    assert [e["type"] for e in doc["events"]["events"]][:2] == ["onEnter", "onEnter"]
    assert doc["coverage"][0]["subject"] == "s2-car"
    assert [f["region"] for f in doc["floors"]] == ["s2-garage", "s2-garage"]
    whole, recognised = (f["floorCoverage"] for f in doc["floors"])
    assert whole["seenArea"] > recognised["seenArea"] > 0
    assert len(whole["cameras"]) == 6
    # The first run's pillars stand in the same (default) building, where this run's do.
    assert {o["entityId"] for o in whole["obstacles"]} >= {f"s2-pillar-{i}" for i in range(1, 7)}


def test_the_patrol_scenario(qstrrd, qstrr_bin):
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    scenario = REPO_ROOT / "examples" / "garage" / "patrol.scenario"
    doc = cli.json("scenario", "run", str(scenario), "--prefix", "p")
    events = [(e["type"], e["subjectId"], e["objectId"], e["validTime"])
              for e in doc["events"]["events"]]
    assert [e[:3] for e in events] == [("onEnter", "p-car", "p-view"),
                                       ("onLeave", "p-car", "p-view")]

    def seconds(stamp):  # "2026-12-12T04:00:04.250999Z" -> 4.250999
        return float(stamp[17:-1])

    # The view moves with the robot: hand-computed 4.25 s and 5.75 s (to within 1 ms, after).
    assert 0 <= seconds(events[0][3]) - 4.25 <= 0.001 and 0 <= seconds(events[1][3]) - 5.75 <= 0.001
    out = cli.out("event", "relation", "p-door", "p-bin", "--at", "2026-12-12T04:00:01Z")
    since = re.search(r"since 2026-12-12T04:00:0([\d.]+)Z", out)
    assert out.startswith("p-door PO p-bin") and since, out
    import math
    assert 0 <= float(since.group(1)) - math.atan2(0.5, 0.8) / (math.pi / 2) * 2 <= 0.001, out


@pytest.mark.parametrize("text, words", [
    ("entity Car car box 0,0,0,1,1,1\n", "file.scenario:1: the scenario must begin with 'start TIME'"),
    ("start 2026-12-12T02:00:00Z\nentity Car car sphere 1\n", "file.scenario:2: unknown shape 'sphere'"),
    ("start 2026-12-12T02:00:00Z\npath car speed=1 0,0 1,1\n", "file.scenario:2: unknown entity 'car'"),
    ("start 2026-12-12T02:00:00Z\nentity Car car box 0,0,0,1,1\n", "has 5 numbers, expected 6"),
    ("start 2026-12-12T02:00:00Z\nentity Car car box 0,0,0,1,1,1\npose car 5 0,0,0\n"
     "pose car 4 1,0,0\n", "file.scenario:4: entity 'car' at 4 s is not after"),
    ("start 2026-12-12T02:00:00Z\nteleport car\n", "unknown statement 'teleport'"),
    ("start 2026-12-12T02:00:00Z\nentity Car car box 0,0,0,1,1,1\ncoverage car in\n",
     "file.scenario:3: expected 'coverage SUBJECT [RANGE_SPACE ...] [in AREA] [at LEVEL]'"),
    ("start 2026-12-12T02:00:00Z\nentity Car car box 0,0,0,1,1,1\ncoverage car in hangar\n",
     "file.scenario:3: unknown entity 'hangar'"),
    ("start 2026-12-12T02:00:00Z\nentity Car car box 0,0,0,1,1,1\ncoverage car at identify\n",
     "file.scenario:3: 'identify' is not a DORI level"),
    ("start 2026-12-12T02:00:00Z\nentity Car car box 0,0,0,1,1,1\nfloor hangar\n",
     "file.scenario:3: unknown entity 'hangar'"),
    ("start 2026-12-12T02:00:00Z\nentity Room r box 0,0,0,1,1,1\nfloor r height -1\n",
     "file.scenario:3: height: '-1' is not a positive number of metres"),
    ("start 2026-12-12T02:00:00Z\nentity Room r box 0,0,0,1,1,1\nfloor r at sharp\n",
     "file.scenario:3: 'sharp' is not a DORI level"),
    ("start 2026-12-12T02:00:00Z\nentity Room r box 0,0,0,1,1,1\nfloor r height\n",
     "file.scenario:3: expected 'floor AREA [height H] [at LEVEL]'"),
    ("start 2026-12-12T02:00:00Z\nentity CameraRangeSpace c camera 0,0,3 hpx=1.5\n",
     "file.scenario:2: option 'hpx' needs a whole number of pixels"),
    ("start 2026-12-12T02:00:00Z\nentity Car car box 0,0,0,1,1,1\nentity Robot r box 0,0,0,1,1,1\n"
     "attach car r\npose car 1 0,0,0\n", "file.scenario:5: 'car' is attached"),
    ("start 2026-12-12T02:00:00Z\nentity Door d box 0,0,0,1,1,1\nentity Wall w box 0,0,0,1,1,1\n"
     "attach d w hinge 0,0,1\n", "file.scenario:4: expected 'attach CHILD PARENT'"),
    ("start 2026-12-12T02:00:00Z\nentity Door d box 0,0,0,1,1,1\nentity Wall w box 0,0,0,1,1,1\n"
     "attach d w\njoint d 0 10\n", "file.scenario:5: 'd' is not attached by a hinge"),
    # A leg of 1e9 m used to expand to billions of samples, until bad_alloc.
    ("start 2026-12-12T02:00:00Z\nentity Car car box 0,0,0,1,1,1\n"
     "path car speed=1 0,0 1000000000,0\n",
     "file.scenario:3: the path expands to more than 100000 pose samples"),
])
def test_bad_scenarios_name_the_line(qstrrd, qstrr_bin, tmp_path, text, words):
    from test_cli import Cli

    path = tmp_path / "file.scenario"
    path.write_text(text)
    err = Cli(qstrr_bin, qstrrd.address).error("scenario", "run", str(path))
    assert words in err, err


@pytest.mark.parametrize("third_line, words", [
    # Checked against the server (reads only) before anything is written.
    ("entity Spaceship ship box 0,0,0,1,1,1", "file.scenario:4: entity 'ship': unknown concept"),
    ("entity Car taken box 0,0,0,1,1,1", "file.scenario:4: entity 'taken' exists on the server"),
    # Refused by the server while loading: named by its line too.
    ("entity CameraRangeSpace cam camera 0,0,0 near=5 far=1",
     "file.scenario:4: entity 'cam': "),
])
def test_a_scenario_refused_by_the_server_names_the_line(qstrrd, qstrr_bin, tmp_path, third_line,
                                                         words):
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    cli.out("entity", "create", "--concept", "Car", "--id", "taken")
    path = tmp_path / "file.scenario"
    path.write_text("start 2026-12-12T02:00:00Z\nentity Car car box 0,0,0,1,1,1\n"
                    "entity Garage garage box 0,0,0,10,10,3\n" + third_line + "\n"
                    "pose car 1 0,0,0\n")
    err = cli.error("scenario", "run", str(path))
    assert words in err, err
    if "exists on the server" in words or "unknown concept" in words:
        # Lines 2 and 3 were not created: the whole file was checked first.
        assert "NOT_FOUND" in cli.error("entity", "get", "car")
        assert "NOT_FOUND" in cli.error("entity", "get", "garage")
