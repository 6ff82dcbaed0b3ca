"""qstrr export gltf|obj: a building's entities at a valid time with their shapes, as glTF 2.0
binary (checked with the Khronos glTF validator) and as Wavefront OBJ with its MTL file
(issue 14, part 5)."""

import datetime
import json
import os
import shutil
import struct
import subprocess
from pathlib import Path

import pytest

import qstrr
from conftest import REPO_ROOT
from test_cli import Cli

HOUSE = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc"
NODE_DIR = REPO_ROOT / "tests" / "node"
VALIDATE = NODE_DIR / "validate_gltf.js"

# Findings of the validator that an export may have and that are not errors of ours. None so
# far: any warning fails the test until it is understood and listed here with the reason.
ACCEPTED_WARNINGS = {}

T0 = datetime.datetime(2026, 7, 1, 8, 0, 0, tzinfo=datetime.timezone.utc)


def iso(t):
    return t.strftime("%Y-%m-%dT%H:%M:%SZ")


@pytest.fixture
def cli(qstrrd, qstrr_bin):
    return Cli(qstrr_bin, qstrrd.address)


@pytest.fixture
def out_dir(tmp_path):
    """A folder of its own for the exports (tmp_path holds qstrrd's files too)."""
    d = tmp_path / "out"
    d.mkdir()
    return d


def validator():
    """node and the gltf-validator package of tests/node, which scripts/install-deps installs."""
    node = shutil.which("node")
    if node is None or not (NODE_DIR / "node_modules" / "gltf-validator").is_dir():
        pytest.fail("the Khronos glTF validator is not installed: run scripts/install-deps "
                    f"(it installs node and npm, then `npm ci` in {NODE_DIR})", pytrace=False)
    return node


def validate(path):
    p = subprocess.run([validator(), str(VALIDATE), str(path)], capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def read_glb(path):
    """(the JSON document, the BIN chunk) of a GLB file, checking its header and chunks."""
    data = Path(path).read_bytes()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert (magic, version, length) == (b"glTF", 2, len(data))
    json_length, json_type = struct.unpack_from("<I4s", data, 12)
    assert json_type == b"JSON" and json_length % 4 == 0
    doc = json.loads(data[20:20 + json_length].decode("utf-8"))
    bin_offset = 20 + json_length
    bin_length, bin_type = struct.unpack_from("<I4s", data, bin_offset)
    assert bin_type == b"BIN\x00" and bin_offset + 8 + bin_length == len(data)
    return doc, data[bin_offset + 8:]


def read_obj(path):
    """{object name: (concept comment, material, vertices, faces)} of an OBJ file, and its
    mtllib; faces are checked to name vertices of the file (1-based)."""
    objects, mtllib, vertices, current = {}, None, [], None
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        word, _, rest = line.partition(" ")
        if word == "mtllib":
            mtllib = rest
        elif word == "o":
            current = objects[rest] = {"comment": None, "material": None, "v": [], "f": []}
        elif word == "#" and current is not None and current["comment"] is None:
            current["comment"] = rest
        elif word == "usemtl":
            current["material"] = rest
        elif word == "v":
            vertices.append(tuple(float(x) for x in rest.split()))
            current["v"].append(vertices[-1])
        elif word == "f":
            face = [int(i) for i in rest.split()]
            assert len(face) == 3 and all(1 <= i <= len(vertices) for i in face), line
            current["f"].append(face)
    return objects, mtllib


def extent(points):
    return [(min(p[k] for p in points), max(p[k] for p in points)) for k in range(3)]


def test_the_house_exports_as_valid_glb_and_obj(cli, kb, out_dir):
    cli.out("import", "ifc", HOUSE, "--building", "fzk-haus")
    entities = list(kb.list_entities(building="fzk-haus"))
    shaped = {e.id: e for e in entities if e.shape is not None}
    without = len(entities) - len(shaped)
    assert without >= 1  # the Building itself: the import gives it no shape

    glb = out_dir / "fzk-haus.glb"
    out = cli.out("export", "gltf", "--building", "fzk-haus", "--out", str(glb))
    assert out.startswith(f"wrote {glb}: {len(shaped)} entities ({without} without a shape "
                          "left out), "), out
    report = validate(glb)
    issues = report["issues"]
    assert issues["numErrors"] == 0, json.dumps(issues["messages"], indent=1)
    warnings = [m for m in issues["messages"] if m["severity"] == 1]
    assert all(m["code"] in ACCEPTED_WARNINGS for m in warnings), json.dumps(warnings, indent=1)
    assert report["info"]["generator"] == "qstrr"

    doc, binary = read_glb(glb)
    assert doc["asset"]["version"] == "2.0"
    assert len(doc["nodes"]) == len(shaped) == report["info"]["drawCallCount"]
    assert sorted(doc["scenes"][doc["scene"]]["nodes"]) == list(range(len(shaped)))
    assert doc["buffers"] == [{"byteLength": len(binary)}]
    by_id = {n["name"]: n for n in doc["nodes"]}
    assert set(by_id) == set(shaped)
    kitchen = next(e for e in shaped.values() if e.concept == "Room" and e.label == "Küche")
    assert by_id[kitchen.id]["extras"] == {"id": kitchen.id, "concept": "Room",
                                          "label": "Küche", "building": "fzk-haus"}
    concepts = {e.concept for e in shaped.values()}
    assert sorted(m["name"] for m in doc["materials"]) == sorted(concepts)
    for node in doc["nodes"]:
        primitive = doc["meshes"][node["mesh"]]["primitives"][0]
        assert doc["materials"][primitive["material"]]["name"] == node["extras"]["concept"]
    rooms = [m for m in doc["materials"] if m["name"] == "Room"]
    assert rooms[0]["alphaMode"] == "BLEND"

    obj = out_dir / "fzk-haus.obj"
    out = cli.out("export", "obj", "--building", "fzk-haus", "--out", str(obj))
    assert out.startswith(f"wrote {obj} and {out_dir / 'fzk-haus.mtl'}: {len(shaped)} "
                          f"entities ({without} without a shape left out), "), out
    objects, mtllib = read_obj(obj)
    assert mtllib == "fzk-haus.mtl"
    assert set(objects) == set(shaped)
    assert objects[kitchen.id]["comment"] == "concept Room, label 'Küche'"
    assert all(o["material"] == shaped[name].concept for name, o in objects.items())
    mtl = (out_dir / "fzk-haus.mtl").read_text().splitlines()
    assert sorted(l.split()[1] for l in mtl if l.startswith("newmtl ")) == sorted(concepts)
    assert sum(l.startswith("Kd ") for l in mtl) == len(concepts)

    # The same shapes: glTF's Y-up (x, z, -y) of the OBJ's Z-up, to float32 precision.
    (x0, x1), (y0, y1), (z0, z1) = extent([v for o in objects.values() for v in o["v"]])
    lo = [min(a["min"][k] for a in doc["accessors"] if "min" in a) for k in range(3)]
    hi = [max(a["max"][k] for a in doc["accessors"] if "max" in a) for k in range(3)]
    assert lo == pytest.approx([x0, z0, -y1], abs=1e-5)
    assert hi == pytest.approx([x1, z1, -y0], abs=1e-5)
    assert z1 - z0 > 5  # the house is upright: some metres high along OBJ's z, glTF's y

    summary = cli.json("export", "obj", "--building", "fzk-haus", "--out", str(obj))
    assert summary == {"file": str(obj), "materials": str(out_dir / "fzk-haus.mtl"),
                       "format": "obj", "building": "fzk-haus", "entities": len(shaped),
                       "withoutShape": without, "withoutPose": 0,
                       "vertices": sum(len(o["v"]) for o in objects.values()),
                       "triangles": sum(len(o["f"]) for o in objects.values())}
    assert sorted(os.listdir(out_dir)) == ["fzk-haus.glb", "fzk-haus.mtl", "fzk-haus.obj"]


def test_at_shows_the_design_before_a_revision(cli, kb, out_dir):
    kb.create_entity("Building", id="shed", valid_time=T0)
    kb.create_entity("Room", id="shed:store", label="store", building="shed",
                     shape=qstrr.box((0, 0, 0), (4, 3, 2.5)), valid_time=T0)
    revised = T0 + datetime.timedelta(days=30)
    kb.update_entity("shed:store", shape=qstrr.box((0, 0, 0), (6, 3, 2.5)), valid_time=revised)

    def extents(at):
        args = ["--at", iso(at)] if at else []
        glb, obj = out_dir / "shed.glb", out_dir / "shed.obj"
        cli.out("export", "gltf", "--building", "shed", "--out", str(glb), *args)
        cli.out("export", "obj", "--building", "shed", "--out", str(obj), *args)
        doc, _ = read_glb(glb)
        assert validate(glb)["issues"]["numErrors"] == 0
        objects, _ = read_obj(obj)
        return doc["accessors"][0]["max"], extent(objects["shed:store"]["v"])

    before, before_obj = extents(T0 + datetime.timedelta(days=1))
    after, after_obj = extents(revised + datetime.timedelta(days=1))
    latest, _ = extents(None)
    assert before == [4, 2.5, 0] and after == latest == [6, 2.5, 0]  # Y-up: (x, z, -y)
    assert before_obj == [(0, 4), (0, 3), (0, 2.5)]
    assert after_obj == [(0, 6), (0, 3), (0, 2.5)]


def test_a_robot_is_placed_by_its_pose_at_the_time(cli, kb, out_dir):
    kb.create_entity("Building", id="shed", valid_time=T0)
    kb.create_entity("Room", id="shed:store", building="shed",
                     shape=qstrr.box((0, 0, 0), (4, 3, 2.5)), valid_time=T0)
    kb.create_entity("Robot", id="shed:robot", building="shed",
                     shape=qstrr.box((-0.5, -0.5, 0), (0.5, 0.5, 1)), valid_time=T0)
    hour = datetime.timedelta(hours=1)
    kb.append_poses([qstrr.PoseSample("shed:robot", T0 + hour, (1, 1, 0)),
                     qstrr.PoseSample("shed:robot", T0 + 3 * hour, (3, 1, 0))])
    glb, obj = out_dir / "shed.glb", out_dir / "shed.obj"

    def export(at):
        printed = cli.out("export", "gltf", "--building", "shed", "--out", str(glb),
                          "--at", iso(at))
        cli.out("export", "obj", "--building", "shed", "--out", str(obj), "--at", iso(at))
        doc, _ = read_glb(glb)
        objects, _ = read_obj(obj)
        return printed, {n["name"]: n for n in doc["nodes"]}, objects

    # Half way between its samples: interpolated, as the node's transform in Y-up.
    printed, nodes, objects = export(T0 + 2 * hour)
    assert validate(glb)["issues"]["numErrors"] == 0
    assert nodes["shed:robot"]["translation"] == [2, 0, -1]
    assert nodes["shed:robot"]["rotation"] == [0, 0, 0, 1]
    assert "translation" not in nodes["shed:store"]  # no samples: where its shape is
    assert extent(objects["shed:robot"]["v"]) == [(1.5, 2.5), (0.5, 1.5), (0, 1)]
    # Before its first sample the robot is nowhere: left out, and said so.
    printed, nodes, objects = export(T0 + hour / 2)
    assert "2 entities" not in printed and "1 without a pose then left out" in printed, printed
    assert set(nodes) == set(objects) == {"shed:store"}


def test_bad_input_is_named_and_writes_nothing(cli, kb, out_dir):
    out = out_dir / "out.glb"
    out.write_text("an older export")
    err = cli.error("export", "gltf", "--building", "no-such-building", "--out", str(out))
    assert "NOT_FOUND" in err and "no-such-building" in err, err
    assert out.read_text() == "an older export"  # a failed export leaves the file as it was
    assert os.listdir(out_dir) == ["out.glb"]  # and no temporary file

    kb.create_entity("Building", id="empty")
    kb.create_entity("Room", id="hall", shape=qstrr.box((0, 0, 0), (1, 1, 1)))
    kb.create_entity("Room", id="empty:plan", building="empty")  # no shape yet
    err = cli.error("export", "obj", "--building", "hall", "--out", str(out_dir / "hall.obj"))
    assert "--building: 'hall' is a Room, not a Building" in err, err
    err = cli.error("export", "gltf", "--building", "empty", "--out", str(out))
    assert "building empty has no entities with shapes (2 without a shape)" in err, err
    assert os.listdir(out_dir) == ["out.glb"]

    # An unwritable path is a usage error, found before anything is asked of the server.
    missing = out_dir / "no-such-folder" / "x.glb"
    err = cli.error("export", "gltf", "--building", "empty", "--out", str(missing), rc=2)
    assert f"--out: cannot write {missing}: No such file or directory" in err, err
    err = cli.error("export", "obj", "--building", "empty", "--out", str(out_dir), rc=2)
    assert f"cannot write {out_dir}: it is a folder" in err, err
    err = cli.error("export", "gltf", "--out", str(out), rc=2)
    assert "--building" in err, err


def test_site_places_the_building_where_it_stands(cli, kb, out_dir):
    """The shed stands 100 m east of the site's origin, turned a quarter: with --site its store
    is where it is on the site; without, in the shed's own frame."""
    quarter = (2 ** -0.5, 0, 0, 2 ** -0.5)  # 90 degrees about z: x -> y, y -> -x
    kb.create_entity("Building", id="shed", placement=((100, 0, 0), quarter), valid_time=T0)
    kb.create_entity("Room", id="shed:store", building="shed",
                     shape=qstrr.box((0, 0, 0), (4, 3, 2.5)), valid_time=T0)
    own, site = out_dir / "own.obj", out_dir / "site.obj"
    cli.out("export", "obj", "--building", "shed", "--out", str(own))
    cli.out("export", "obj", "--building", "shed", "--site", "--out", str(site))
    assert extent(read_obj(own)[0]["shed:store"]["v"]) == [(0, 4), (0, 3), (0, 2.5)]
    placed = extent(read_obj(site)[0]["shed:store"]["v"])
    assert placed == [pytest.approx((97, 100)), pytest.approx((0, 4)), pytest.approx((0, 2.5))]
    glb = out_dir / "site.glb"
    cli.out("export", "gltf", "--building", "shed", "--site", "--out", str(glb))
    assert validate(glb)["issues"]["numErrors"] == 0
