"""The commands of `qstrr` that compute geometry in the client, without a server: `relate A B`,
`relate --batch FILE` and `shape check FILE`, on small OFF, PLY (ascii and binary) and OBJ files
written into tmp_path.

They are run with --server pointing at a port where nothing listens: a command that tried to
reach a server would fail with UNAVAILABLE.
"""

import json
import os
import struct
import subprocess

import pytest

from conftest import free_port

RELATIONS = {"DC", "EC", "PO", "EQ", "TPP", "TPPi", "NTPP", "NTPPi"}


# --- meshes ------------------------------------------------------------------------------------

# The corners of a box as (x, y, z) bits, and its six faces as quads, counter-clockwise seen from
# outside; corner i is at (x if i & 1, y if i & 2, z if i & 4).
QUADS = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]


def box(lo, hi, other_diagonal=False):
    """The closed, outward box [lo, hi] as (vertices, triangles). `other_diagonal` splits each
    face along its other diagonal: the same solid, triangulated differently."""
    vertices = [tuple(hi[k] if i >> k & 1 else lo[k] for k in range(3)) for i in range(8)]
    triangles = []
    for a, b, c, d in QUADS:
        if other_diagonal:
            triangles += [(a, b, d), (b, c, d)]
        else:
            triangles += [(a, b, c), (a, c, d)]
    return vertices, triangles


def inside_out(mesh):
    vertices, triangles = mesh
    return vertices, [(a, c, b) for a, b, c in triangles]


def write_off(path, mesh):
    vertices, triangles = mesh
    lines = ["OFF", f"{len(vertices)} {len(triangles)} 0"]
    lines += [" ".join(repr(float(c)) for c in v) for v in vertices]
    lines += [f"3 {a} {b} {c}" for a, b, c in triangles]
    path.write_text("\n".join(lines) + "\n")
    return path


def write_obj(path, mesh):
    vertices, triangles = mesh
    lines = ["# written by test_cli_geometry.py", "o box"]
    lines += ["v " + " ".join(repr(float(c)) for c in v) for v in vertices]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in triangles]
    path.write_text("\n".join(lines) + "\n")
    return path


def write_ply(path, mesh, binary=False):
    vertices, triangles = mesh
    header = ["ply", "format " + ("binary_little_endian" if binary else "ascii") + " 1.0",
              f"element vertex {len(vertices)}", "property double x", "property double y",
              "property double z", f"element face {len(triangles)}",
              "property list uchar uint vertex_indices", "end_header"]
    data = ("\n".join(header) + "\n").encode()
    if binary:
        data += b"".join(struct.pack("<3d", *v) for v in vertices)
        data += b"".join(struct.pack("<B3I", 3, *t) for t in triangles)
    else:
        data += "".join(" ".join(repr(float(c)) for c in v) + "\n" for v in vertices).encode()
        data += "".join(f"3 {a} {b} {c}\n" for a, b, c in triangles).encode()
    path.write_bytes(data)
    return path


WRITERS = {
    "off": write_off,
    "obj": write_obj,
    "ply": write_ply,
    "binary.ply": lambda path, mesh: write_ply(path, mesh, binary=True),
}


def write(tmp_path, name, mesh, fmt="off"):
    return WRITERS[fmt](tmp_path / f"{name}.{fmt}", mesh)


# --- running qstrr -----------------------------------------------------------------------------


class LocalCli:
    """Runs build/bin/qstrr pointed at a port where nothing listens, from directory `cwd`."""

    def __init__(self, binary, cwd):
        self.binary = str(binary)
        self.cwd = cwd
        self.address = f"127.0.0.1:{free_port()}"

    def run(self, *args, rc=0, stdin=None):
        """Runs qstrr ARGS; fails unless it exits `rc` (None: any code)."""
        command = [self.binary, "--server", self.address] + [str(a) for a in args]
        env = dict(os.environ)
        env.pop("QSTRR_SERVER", None)
        p = subprocess.run(command, input=stdin, capture_output=True, text=True, timeout=120,
                           cwd=self.cwd, env=env)
        assert rc is None or p.returncode == rc, (f"{command} exited {p.returncode}, expected {rc}\n"
                                    f"stdout: {p.stdout}\nstderr: {p.stderr}")
        return p

    def out(self, *args, **kw):
        return self.run(*args, **kw).stdout


@pytest.fixture
def cli(qstrr_bin, tmp_path):
    return LocalCli(qstrr_bin, tmp_path)


def key_values(text):
    """The key-value block of `shape check`: {key: value}; keys may contain one blank."""
    rows = {}
    for line in text.splitlines():
        key, value = line.split("  ", 1)
        rows[key.strip()] = value.strip()
    return rows


def numbers(text):
    return [float(x) for x in text.split()[0].split(",")]


# --- relate ------------------------------------------------------------------------------------

UNIT = ((0, 0, 0), (1, 1, 1))

# (name, box B, relation of the unit box A to B, format of B's file)
PAIRS = [
    ("face", ((1, 0, 0), (2, 1, 1)), "EC", "ply"),
    ("edge", ((1, 1, 0), (2, 2, 1)), "EC", "obj"),
    ("vertex", ((1, 1, 1), (2, 2, 2)), "EC", "binary.ply"),
    ("apart", ((1.5, 0, 0), (2.5, 1, 1)), "DC", "off"),
    ("apart-diagonal", ((1.001, 1.001, 1.001), (2, 2, 2)), "DC", "obj"),
    ("overlap", ((0.5, 0.5, 0.5), (1.5, 1.5, 1.5)), "PO", "ply"),
    ("corner-inside", ((0, 0, 0), (0.5, 0.5, 0.5)), "TPPi", "off"),
    ("face-inside", ((0.25, 0.25, 0), (0.75, 0.75, 0.5)), "TPPi", "binary.ply"),
    ("strictly-inside", ((0.25, 0.25, 0.25), (0.75, 0.75, 0.75)), "NTPPi", "obj"),
    ("tangential-around", ((-1, -1, 0), (2, 2, 2)), "TPP", "off"),
    ("strictly-around", ((-1, -1, -1), (2, 2, 2)), "NTPP", "ply"),
]

CONVERSE = {"DC": "DC", "EC": "EC", "PO": "PO", "EQ": "EQ", "TPP": "TPPi", "TPPi": "TPP",
            "NTPP": "NTPPi", "NTPPi": "NTPP"}


@pytest.mark.parametrize("name,b,relation,fmt", PAIRS, ids=[p[0] for p in PAIRS])
def test_relate_boxes(cli, tmp_path, name, b, relation, fmt):
    a = write(tmp_path, "a", box(*UNIT))
    b = write(tmp_path, name, box(*b), fmt)
    assert cli.out("relate", a, b) == relation + "\n"
    p = cli.run("relate", b, a)
    assert p.stdout == CONVERSE[relation] + "\n" and p.stderr == ""


@pytest.mark.parametrize("fmt", sorted(WRITERS))
def test_relate_equal_with_another_triangulation(cli, tmp_path, fmt):
    a = write(tmp_path, "a", box(*UNIT))
    b = write(tmp_path, "b", box(*UNIT, other_diagonal=True), fmt)
    assert cli.out("relate", a, b) == "EQ\n"
    assert cli.out("relate", a, a) == "EQ\n"


def test_relate_reorients_an_inside_out_mesh(cli, tmp_path):
    a = write(tmp_path, "a", box(*UNIT))
    b = write(tmp_path, "b", inside_out(box((0.25, 0.25, 0.25), (0.75, 0.75, 0.75))))
    assert cli.out("relate", b, a) == "NTPP\n"


def test_relate_paths_are_relative_to_the_current_directory(cli, tmp_path):
    (tmp_path / "meshes").mkdir()
    write_off(tmp_path / "meshes" / "a.off", box(*UNIT))
    write_obj(tmp_path / "meshes" / "b.obj", box((1, 0, 0), (2, 1, 1)))
    assert cli.out("relate", "meshes/a.off", "meshes/b.obj") == "EC\n"


def test_relate_with_a_tolerance(cli, tmp_path):
    a = write(tmp_path, "a", box(*UNIT))
    b = write(tmp_path, "b", box((1.005, 0, 0), (2, 1, 1)))
    assert cli.out("relate", a, b) == "DC\n"
    # Within 0.01 the gap of 0.005 is contact; within 0.001 it is not.
    assert cli.out("relate", a, b, "--tolerance", "0.01") == "EC\n"
    assert cli.out("relate", a, b, "--tolerance", "0.001") == "DC\n"
    assert cli.out("relate", a, b, "--tolerance=0") == "DC\n"


def test_relate_errors(cli, tmp_path):
    a = write(tmp_path, "a", box(*UNIT))
    vertices, triangles = box((1, 0, 0), (2, 1, 1))
    open_box = write(tmp_path, "open", (vertices, triangles[:-1]))

    p = cli.run("relate", a, open_box, rc=1)
    assert p.stdout == ""
    assert p.stderr.startswith(f"qstrr: {open_box}: not closed: edge ("), p.stderr

    missing = tmp_path / "missing.off"
    p = cli.run("relate", missing, a, rc=1)
    assert p.stdout == "" and p.stderr.startswith("qstrr: ") and str(missing) in p.stderr

    stl = tmp_path / "a.stl"
    stl.write_text("solid a\nendsolid a\n")
    p = cli.run("relate", a, stl, rc=1)
    assert str(stl) in p.stderr and ".obj" in p.stderr.lower()

    broken = tmp_path / "broken.off"
    broken.write_text("OFF\n8 1 0\n0 0 0\n")
    p = cli.run("relate", broken, a, rc=1)
    assert p.stderr.startswith(f"qstrr: {broken}:"), p.stderr


@pytest.mark.parametrize("args,message", [
    (["relate"], "missing A B"),
    (["relate", "a.off"], "missing B"),
    (["relate", "a.off", "b.off", "c.off"], 'unexpected argument "c.off"'),
    (["relate", "a.off", "b.off", "--tolerance", "-1"], "--tolerance"),
    (["relate", "a.off", "b.off", "--tolerance", "x"], "--tolerance"),
    (["relate", "a.off", "--batch", "pairs.txt"], "either A B or --batch FILE"),
    (["relate", "--batch", "no-such-pairs.txt"], "--batch: cannot open no-such-pairs.txt"),
    (["shape", "check"], "missing FILE"),
    (["shape", "check", "a.off", "--density", "0"], "--density"),
    (["shape", "check", "a.off", "--density", "-5"], "--density"),
    (["shape", "check", "a.off", "--volume"], "unknown flag --volume"),
])
def test_usage_errors_exit_2(cli, args, message):
    p = cli.run(*args, rc=2)
    assert p.stdout == ""
    assert p.stderr.startswith("qstrr: ") and message in p.stderr, p.stderr


def test_help(cli):
    overview = cli.out("help")
    assert "  relate " in overview and "  shape check " in overview
    relate = cli.out("relate", "--help")
    assert relate.startswith("usage: qstrr relate A B")
    words = " ".join(relate.split())  # the help is wrapped
    for text in ["--tolerance EPS", "--batch FILE", "DC EC PO EQ TPP TPPi NTPP NTPPi", '"error"',
                 '"FILE:LINE: message"']:
        assert text in words, text
    assert cli.out("help", "relate") == relate
    check = cli.out("shape", "check", "--help")
    assert check.startswith("usage: qstrr shape check FILE")
    assert "--density KG_M3" in check and "1000" in check
    assert cli.out("help", "shape", "check") == check
    assert "qstrr shape check FILE" in cli.out("shape", "--help")


# --- relate --batch ----------------------------------------------------------------------------


def test_batch_keeps_stdout_aligned_with_the_pairs(cli, tmp_path):
    write_off(tmp_path / "a.off", box(*UNIT))
    write_ply(tmp_path / "face.ply", box((1, 0, 0), (2, 1, 1)))
    write_obj(tmp_path / "inner.obj", box((0.25, 0.25, 0.25), (0.75, 0.75, 0.75)))
    write_off(tmp_path / "far.off", box((5, 5, 5), (6, 6, 6)))
    vertices, triangles = box((0, 0, 0), (1, 1, 1))
    write_off(tmp_path / "open.off", (vertices, triangles[1:]))
    pairs = tmp_path / "pairs.txt"
    pairs.write_text("\n".join([
        "# A B",                      # 1: skipped
        "a.off face.ply",             # 2
        "",                           # 3: skipped
        "a.off   inner.obj",          # 4
        "a.off open.off",             # 5: invalid mesh
        "a.off missing.off",          # 6: no such file
        "   # indented comment",      # 7: skipped
        "a.off",                      # 8: one path
        "\tinner.obj\ta.off  ",       # 9
        "open.off far.off",           # 10: the invalid mesh again, from the cache
        "far.off a.off",              # 11
    ]) + "\n")
    p = cli.run("relate", "--batch", "pairs.txt", rc=1)
    assert p.stdout.splitlines() == ["EC", "NTPPi", "error", "error", "error", "NTPP", "error",
                                     "DC"]
    errors = p.stderr.splitlines()
    assert len(errors) == 4, p.stderr
    assert errors[0].startswith("pairs.txt:5: open.off: not closed: edge ("), errors[0]
    assert errors[1].startswith("pairs.txt:6: missing.off"), errors[1]
    assert errors[2] == "pairs.txt:8: expected two paths separated by blanks, found 1", errors[2]
    assert errors[3] == errors[0].replace("pairs.txt:5:", "pairs.txt:10:")

    # All good: exit 0; from stdin too; an empty batch prints nothing.
    good = tmp_path / "good.txt"
    good.write_text("a.off face.ply\nface.ply a.off\r\na.off a.off\n")
    assert cli.out("relate", "--batch", good) == "EC\nEC\nEQ\n"
    p = cli.run("relate", "--batch", "-", stdin=good.read_text())
    assert p.stdout == "EC\nEC\nEQ\n" and p.stderr == ""
    p = cli.run("relate", "--batch", "-", stdin="a.off nope.off\n", rc=1)
    assert p.stdout == "error\n" and p.stderr.startswith("<stdin>:1: nope.off")
    assert cli.out("relate", "--batch", "-", stdin="# nothing\n\n") == ""


def test_batch_reads_each_mesh_once(cli, tmp_path):
    # 200 pairs over 3 files: the time is that of 3 reads and validations, not 400.
    write_off(tmp_path / "a.off", box(*UNIT))
    write_off(tmp_path / "b.off", box((1, 0, 0), (2, 1, 1)))
    write_off(tmp_path / "c.off", box((3, 0, 0), (4, 1, 1)))
    lines = ["a.off b.off", "b.off c.off"] * 100
    (tmp_path / "many.txt").write_text("\n".join(lines) + "\n")
    out = cli.out("relate", "--batch", "many.txt").splitlines()
    assert out == ["EC", "DC"] * 100


# --- shape check -------------------------------------------------------------------------------


def test_shape_check_valid_box(cli, tmp_path):
    path = write(tmp_path, "box", box((0, 0, 0), (1, 2, 3)), "ply")
    out = cli.out("shape", "check", path)
    kv = key_values(out)
    assert kv["file"] == str(path)
    assert kv["valid"] == "yes"
    assert kv["reoriented"] == "no"
    assert (kv["vertices"], kv["triangles"], kv["components"]) == ("8", "12", "1")
    assert kv["bounds"] == "0,0,0..1,2,3"
    assert kv["volume"].endswith(" m^3") and numbers(kv["volume"]) == pytest.approx([6])
    assert kv["density"] == "1000 kg/m^3 (default)"
    assert kv["mass"].endswith(" kg") and numbers(kv["mass"]) == pytest.approx([6000])
    assert numbers(kv["center of mass"]) == pytest.approx([0.5, 1, 1.5])
    # A box of mass m and sides a, b, c: I_xx = m (b^2 + c^2) / 12, ...; no products of inertia.
    m = 6000
    expected = [m * 13 / 12, 0, 0, 0, m * 10 / 12, 0, 0, 0, m * 5 / 12]
    assert numbers(kv["inertia"]) == pytest.approx(expected, abs=1e-9)
    assert "kg m^2" in kv["inertia"] and "-0" not in kv["inertia"]


def test_shape_check_json_and_density(cli, tmp_path):
    path = write(tmp_path, "box", box((1, 1, 1), (2, 3, 4)), "obj")
    got = json.loads(cli.out("shape", "check", path, "--density", "500", "--json"))
    assert got["file"] == str(path)
    assert got["valid"] is True and got["reoriented"] is False
    assert (got["vertices"], got["triangles"], got["components"]) == (8, 12, 1)
    assert got["bounds"] == {"min": [1, 1, 1], "max": [2, 3, 4]}
    assert got["volume"] == pytest.approx(6)
    assert got["density"] == 500
    assert got["mass"] == pytest.approx(3000)
    assert got["centerOfMass"] == pytest.approx([1.5, 2, 2.5])
    m = 3000
    assert got["inertia"] == pytest.approx([m * 13 / 12, 0, 0, 0, m * 10 / 12, 0, 0, 0,
                                            m * 5 / 12], abs=1e-9)
    # The global flag before the area works too, and the human form states the density given.
    assert json.loads(cli.out("--json", "shape", "check", path))["density"] == 1000
    assert key_values(cli.out("shape", "check", path, "--density=2.5"))["density"] == \
        "2.5 kg/m^3"


def test_shape_check_two_components(cli, tmp_path):
    v1, t1 = box((0, 0, 0), (1, 1, 1))
    v2, t2 = box((3, 0, 0), (4, 1, 1))
    mesh = (v1 + v2, t1 + [(a + 8, b + 8, c + 8) for a, b, c in t2])
    got = json.loads(cli.out("--json", "shape", "check", write(tmp_path, "two", mesh)))
    assert got["components"] == 2 and got["volume"] == pytest.approx(2)
    assert got["centerOfMass"] == pytest.approx([2, 0.5, 0.5])


def test_shape_check_inside_out_box_is_reoriented(cli, tmp_path):
    path = write(tmp_path, "flipped", inside_out(box((0, 0, 0), (1, 2, 3))), "binary.ply")
    kv = key_values(cli.out("shape", "check", path))
    assert kv["valid"] == "yes"
    assert kv["reoriented"].startswith("yes")
    assert numbers(kv["volume"]) == pytest.approx([6])  # the volume it bounds, not -6
    assert numbers(kv["mass"]) == pytest.approx([6000])
    assert json.loads(cli.out("shape", "check", path, "--json"))["reoriented"] is True


def test_shape_check_open_mesh(cli, tmp_path):
    vertices, triangles = box((0, 0, 0), (1, 1, 1))
    path = write(tmp_path, "open", (vertices, triangles[:-1]))
    p = cli.run("shape", "check", path, rc=1)
    kv = key_values(p.stdout)
    assert kv["valid"] == "no"
    assert kv["check"] == "not closed"
    assert kv["where"].startswith("edge (") and "border" in kv["where"]
    assert (kv["vertices"], kv["triangles"]) == ("8", "11")
    assert "volume" not in kv and "mass" not in kv
    assert p.stderr.startswith(f"qstrr: {path}: not closed: edge ("), p.stderr

    p = cli.run("shape", "check", path, "--json", rc=1)
    got = json.loads(p.stdout)
    assert got["valid"] is False and got["check"] == "not closed"
    assert got["where"].startswith("edge (") and "volume" not in got


def test_shape_check_other_invalid_meshes(cli, tmp_path):
    vertices, triangles = box((0, 0, 0), (1, 1, 1))
    flipped_one = triangles[:-1] + [tuple(reversed(triangles[-1]))]
    p = cli.run("shape", "check", write(tmp_path, "mixed", (vertices, flipped_one)), rc=1)
    assert key_values(p.stdout)["check"] == "not consistently oriented"
    unused = (vertices + [(9, 9, 9)], triangles)
    p = cli.run("shape", "check", write(tmp_path, "unused", unused, "obj"), rc=1)
    assert key_values(p.stdout)["check"] == "unused vertex"
    assert key_values(p.stdout)["where"] == "vertex 8 is in no face"


def test_shape_check_unreadable_files(cli, tmp_path):
    missing = tmp_path / "missing.ply"
    p = cli.run("shape", "check", missing, rc=1)
    assert p.stdout == "" and p.stderr.startswith("qstrr: ") and str(missing) in p.stderr

    stl = tmp_path / "box.stl"
    stl.write_text("solid box\nendsolid box\n")
    p = cli.run("shape", "check", stl, rc=1)
    assert p.stdout == "" and str(stl) in p.stderr
    assert all(ext in p.stderr.lower() for ext in (".off", ".ply", ".obj")), p.stderr

    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")
    p = cli.run("shape", "check", bad, rc=1)
    assert p.stdout == "" and p.stderr.startswith(f"qstrr: {bad}:4:"), p.stderr
