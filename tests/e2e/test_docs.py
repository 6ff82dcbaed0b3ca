"""The docs hold: every command in README.md and the docs/ pages below is run as written, in the
order of the pages, against one real qstrrd, the way a new user would follow them (issue 13).

A command is a line of an indented block that starts with `build/bin/qstrr`, `qstrr`,
`PYTHONPATH=` or, in a block of a terminal session, `$ ` (its output follows it). Commands run in
bash in a folder that holds the files the docs name (made here: meshes, point clouds, a
constraint file) and links to build/ and examples/, with $QSTRR_SERVER naming the server and
build/bin on PATH. A command must exit 0, unless the output the docs show for it is an error
(`qstrr: ...` or `FILE:LINE: ...`). Where the docs show output, each line of it must be in what the command printed,
with times, generated ids and runs of blanks made alike,
(`...` stands for what the docs left out), unless the command is in ILLUSTRATIVE (its output shows data the docs do not create).

Not run: the synopses (a line with `[...]` or placeholders such as FILE), and SKIPPED.
Placeholders MAP_ID and SCAN_MAP_ID stand for the maps the docs uploaded before, in order.
"""

import os
import re
import subprocess
from pathlib import Path

import pytest

from conftest import BUILD_DIR, REPO_ROOT

PAGES = ["README.md", "docs/cli.md", "docs/events.md", "docs/reasoning.md", "docs/bim.md"]

SKIPPED = {
    "scripts/run": "starts a qstrrd of its own on the default port",
    "scripts/test": "the test suite itself",
    "cmake --build build --target qstrr": "the build under test is built already",
    "qstrrd --listen 127.0.0.1:50051 --db var/qstrr.db &": "the test runs its own qstrrd",
}

# Commands whose shown output is an illustration: run, exit status checked, output not compared.
ILLUSTRATIVE = {
    # Record times, sequence numbers and timings of a session the docs do not replay exactly.
    "qstrr event list --entity garage",
    "qstrr coverage car --from 2026-12-12T02:00:00Z --to 2026-12-12T02:00:04Z --svg cov.svg",
    # The messages name an edge of the docs' own broken mesh, not of the one made here.
    "qstrr relate chair.off open.obj; echo $?",
    "qstrr shape check open.off",
    "qstrr shape check open.off --json",
    "qstrr relate --batch pairs.txt",
}

# Commands that exit non-zero here although the docs show no error for them.
FAILING = {
    # The pairs.txt of docs/cli.md (made here) lists a broken mesh: that line fails, exit 1.
    "build/bin/qstrr relate --batch pairs.txt                # one \"PATH_A PATH_B\" a line",
    # The same: its first command fails (exit 1 at the end), and bash -o pipefail says so.
    # An invalid mesh exits 1 (as the text says); the JSON example shows stdout only.
    "qstrr shape check open.off --json",
    "qstrr relate --batch pairs.txt 2>/dev/null | paste <(grep -Ev '^[[:space:]]*(#|$)' pairs.txt) -",
}

ERROR = re.compile(r"qstrr: |\S+:\d+: ")  # how the docs show an error on stderr

PLACEHOLDER = re.compile(r"\b(?:[A-Z]+_)?MAP_ID\b")
SYNOPSIS = re.compile(r"\[[-A-Za-z]|\b(FILE|SUBJECT|OBJECT|ENTITY|RELATION|AREA|VERB|ADDR|"
                      r"SECONDS|NAME|HOST:PORT)\b")


def commands(page):
    """(command, expected output lines or None) of a page, in order."""
    out = []
    lines = (REPO_ROOT / page).read_text().splitlines()
    i = 0
    while i < len(lines):
        if not lines[i].startswith("    "):
            i += 1
            continue
        block = []
        while i < len(lines) and (lines[i].startswith("    ") or not lines[i].strip()):
            block.append(lines[i][4:])
            i += 1
        while block and not block[-1].strip():
            block.pop()
        session = any(b.startswith("$ ") for b in block)
        j = 0
        while j < len(block):
            line = block[j]
            command = line[2:] if session and line.startswith("$ ") else (None if session else line)
            j += 1
            if command is None:
                continue
            while command.endswith("\\") and j < len(block):
                command = command[:-1] + " " + block[j].strip()
                j += 1
            if not session and not re.match(r"(build/bin/qstrr|qstrrd? |PYTHONPATH=|scripts/|cmake )",
                                            command):
                continue
            expected = None
            if session:
                expected = []
                while j < len(block) and not block[j].startswith("$ "):
                    expected.append(block[j])
                    j += 1
            out.append((command, expected))
    return out


def strip_comment(command):
    # A '#' after blanks starts a comment (not inside quotes: the docs' commands have none).
    m = re.search(r"\s+#\s", command)
    return command[:m.start()] if m and command[:m.start()].count('"') % 2 == 0 else command


TIME = re.compile(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d+)?Z")
GENERATED = re.compile(r"\b([A-Za-z]+)-[0-9a-f]{12}\b")


def normalise(line):
    line = TIME.sub("<T>", line)
    line = GENERATED.sub(lambda m: m.group(1) + "-<ID>", line)
    return " ".join(line.split())


def check_output(command, expected, printed):
    got = [normalise(l) for l in printed.splitlines()]
    for e in expected:
        if not e.strip() or e.strip() == "...":
            continue
        want = normalise(e)
        # "..." stands for whatever the docs left out.
        pattern = re.compile(".*".join(re.escape(part) for part in want.split("...")))
        assert any(pattern.fullmatch(g) for g in got), (
            f"`{command}` did not print\n  {e}\nbut:\n{printed}")


def box_mesh(lo, hi, drop_face=False):
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    v = [(x, y, z) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    t = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
         (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    return v, t[:-2] if drop_face else t


def write_mesh(path, lo, hi, drop_face=False):
    v, t = box_mesh(lo, hi, drop_face)
    ext = path.suffix
    if ext == ".off":
        text = f"OFF\n{len(v)} {len(t)} 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in v) + \
               "".join(f"3 {a} {b} {c}\n" for a, b, c in t)
    elif ext == ".obj":
        text = "".join(f"v {x} {y} {z}\n" for x, y, z in v) + \
               "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in t)
    else:
        text = (f"ply\nformat ascii 1.0\nelement vertex {len(v)}\nproperty double x\n"
                f"property double y\nproperty double z\nelement face {len(t)}\n"
                "property list uchar int vertex_indices\nend_header\n" +
                "".join(f"{x} {y} {z}\n" for x, y, z in v) +
                "".join(f"3 {a} {b} {c}\n" for a, b, c in t))
    path.write_text(text)


def write_cloud(path, points):
    path.write_text(f"ply\nformat ascii 1.0\nelement vertex {len(points)}\nproperty float x\n"
                    "property float y\nproperty float z\nend_header\n" +
                    "".join(f"{x:.3f} {y:.3f} {z:.3f}\n" for x, y, z in points))


SHOWN_FILE = re.compile(r"`([\w.-]+\.\w+)`:$")


def shown_files(page):
    """The files a page shows whole: a paragraph ending in "`NAME.EXT`:" and the indented block
    after it, as {name: text}, so that the commands run on what the docs show."""
    files = {}
    lines = (REPO_ROOT / page).read_text().splitlines()
    for i, line in enumerate(lines):
        m = SHOWN_FILE.search(line)
        if not m:
            continue
        j = i + 1
        while j < len(lines) and not lines[j].strip():
            j += 1
        block = []
        while j < len(lines) and (lines[j].startswith("    ") or not lines[j].strip()):
            block.append(lines[j][4:])
            j += 1
        while block and not block[-1].strip():
            block.pop()
        files[m.group(1)] = "".join(b + "\n" for b in block)
    return files


def make_files(d):
    for page in PAGES:
        for name, text in shown_files(page).items():
            (d / name).write_text(text)
    write_mesh(d / "hall.off", (0, 0, 0), (20, 12, 4))
    write_mesh(d / "bag.ply", (5, 5, 0), (5.4, 5.3, 0.5))
    write_mesh(d / "a.obj", (0, 0, 0), (1, 1, 1))
    write_mesh(d / "b.obj", (0.9995, 0, 0), (2, 1, 1))
    write_mesh(d / "chair.off", (0, 0, 0), (0.5, 0.5, 1))
    write_mesh(d / "room.ply", (0, 0, 0), (4, 3, 2.5))
    write_mesh(d / "room-1.ply", (0, 0, 0), (4, 3, 2.5))
    write_mesh(d / "room-2.ply", (4.5, 0, 0), (7, 3, 2.5))
    write_mesh(d / "crate.ply", (0, 0, 0), (1, 2, 3))
    write_mesh(d / "open.obj", (0, 0, 0), (1, 1, 1), drop_face=True)
    write_mesh(d / "open.off", (0, 0, 0), (1, 1, 1), drop_face=True)
    write_mesh(d / "broken.off", (0, 0, 0), (1, 1, 1), drop_face=True)
    (d / "pairs.txt").write_text("# chair against the rooms\nchair.off room-1.ply\n"
                                 "chair.off room-2.ply\nchair.off broken.off\n")
    (d / "requirements.txt").write_text(
        "# '#' starts a comment; one constraint a line: A B REL [REL ...]\n"
        "server_room basement NTPP TPP\nbasement escape_route DC\ncamera.range corridor PO\n")
    floor = [(x * 0.1, y * 0.1, 0.0) for x in range(60) for y in range(40)]
    wall = [(0.0, y * 0.1, z * 0.1) for y in range(40) for z in range(1, 25)]
    write_cloud(d / "reference.ply", floor + wall)
    crate = [(2 + x * 0.04, 1.5 + y * 0.04, 0.04 + z * 0.04)
             for x in range(8) for y in range(8) for z in range(8)]
    write_cloud(d / "scan.ply", floor + wall + crate)
    (d / "build").symlink_to(BUILD_DIR)
    (d / "examples").symlink_to(REPO_ROOT / "examples")
    (d / "clients").symlink_to(REPO_ROOT / "clients")


def test_the_docs_run_as_written(qstrrd, tmp_path):
    make_files(tmp_path)
    env = dict(os.environ, QSTRR_SERVER=qstrrd.address,
               PATH=f"{BUILD_DIR / 'bin'}{os.pathsep}{os.environ.get('PATH', '')}")
    maps = []      # the map ids the uploads printed, in order
    bound = {}     # placeholder -> map id
    ran = 0
    for page in PAGES:
        for command, expected in commands(page):
            if command in SKIPPED:
                continue
            if SYNOPSIS.search(PLACEHOLDER.sub("", command)):
                continue
            runnable = strip_comment(command)
            for name in PLACEHOLDER.findall(runnable):
                if name not in bound:
                    assert len(maps) > len(bound), f"{page}: {command}: no map uploaded for {name}"
                    bound[name] = maps[len(bound)]
                runnable = runnable.replace(name, bound[name])
            p = subprocess.run(["bash", "-o", "pipefail", "-c", runnable], cwd=tmp_path, env=env,
                               capture_output=True, text=True, timeout=300)
            ran += 1
            fails = expected is not None and any(ERROR.match(l) for l in expected) \
                and "echo $?" not in command or command in FAILING
            where = f"{page}: `{command}` exited {p.returncode}\n{p.stdout}\n{p.stderr}"
            assert (p.returncode != 0) == fails, where
            if "garage.py" in runnable:
                # The README shows its 11 events; after the scenarios above it printed 24
                # (their garages' events too).
                events = re.findall(r"^\s+[\d.]+ s  on\w+", p.stdout, re.M)
                assert len(events) == 11, p.stdout
            if "map upload" in runnable:
                maps += re.findall(r"\bmap (map-[0-9a-f]{12})", p.stdout)
            if expected and command not in ILLUSTRATIVE:
                check_output(f"{page}: {command}", expected, p.stdout + p.stderr)
    assert ran > 60, ran


def test_the_docs_name_qstrrds_flags_as_spelled(qstrrd_bin):
    p = subprocess.run([str(qstrrd_bin), "--help"], capture_output=True, text=True, timeout=30)
    listed = set(re.findall(r"--(\w+)", p.stdout + p.stderr))
    for flag in ("listen", "db", "ontology", "max_map_points", "max_shape_points",
                 "max_shape_triangles", "shutdown_grace_ms"):
        assert flag in listed, p.stdout + p.stderr
    docs = "\n".join(p.read_text() for p in [REPO_ROOT / "README.md",
                                                 *sorted((REPO_ROOT / "docs").glob("*.md"))])
    for named in re.findall(r"qstrrd[^`\n]*?--([\w-]+)", docs):
        assert named.replace("-", "_") == named or named in ("help",), (
            f"the docs name qstrrd --{named}; abseil spells it --{named.replace('-', '_')}")
