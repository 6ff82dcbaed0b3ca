"""The command-line client `qstrr` against a real qstrrd: every command in its human and its
--json form, the help, usage errors (exit 2, nothing sent), server errors (exit 1, the server's
code and message) and `pose stream` with CSV files.

Usage errors are run against an address where nothing listens: had the client made a call, it
would have failed with UNAVAILABLE and exit 1, so exit 2 shows that nothing was sent.
"""

import json
import os
import subprocess
from datetime import datetime, timezone

import grpc
import pytest

from conftest import QSTRR_BIN, free_port
from qstrr.v1 import entity_pb2, entity_pb2_grpc

T0 = "2026-12-12T08:00:00Z"
T0_UNIX = int(datetime(2026, 12, 12, 8, tzinfo=timezone.utc).timestamp())


def at(seconds):
    """T0 + seconds as @UNIX_SECONDS."""
    return f"@{T0_UNIX + seconds}"


class Cli:
    """Runs build/bin/qstrr against one server."""

    def __init__(self, binary, address):
        self.binary = str(binary)
        self.address = address

    def run(self, *args, rc=0, stdin=None, server=True, env=None):
        command = [self.binary] + (["--server", self.address] if server else []) + list(args)
        full_env = dict(os.environ)
        full_env.pop("QSTRR_SERVER", None)
        full_env.update(env or {})
        p = subprocess.run(command, input=stdin, capture_output=True, text=True, timeout=60,
                           env=full_env)
        assert p.returncode == rc, (f"{command} exited {p.returncode}, expected {rc}\n"
                                    f"stdout: {p.stdout}\nstderr: {p.stderr}")
        return p

    def out(self, *args, **kw):
        return self.run(*args, **kw).stdout

    def json(self, *args, **kw):
        out = self.run("--json", *args, **kw).stdout
        lines = out.splitlines()
        assert len(lines) == 1, f"expected one JSON document, got: {out}"
        return json.loads(lines[0])

    def error(self, *args, rc=1, **kw):
        """Runs a command that must fail; returns its stderr."""
        p = self.run(*args, rc=rc, **kw)
        return p.stderr


@pytest.fixture
def cli(qstrrd, qstrr_bin):
    return Cli(qstrr_bin, qstrrd.address)


@pytest.fixture
def offline(qstrr_bin):
    """A client pointed at a port where nothing listens."""
    return Cli(qstrr_bin, f"127.0.0.1:{free_port()}")


def table(text):
    """The rows of an aligned table, header first, as lists of cells."""
    return [line.split() for line in text.splitlines() if line.strip()]


# --- help, global flags, health ----------------------------------------------------------------

ALL_COMMANDS = [
    "health", "ontology get", "ontology export", "ontology concepts", "ontology concept",
    "ontology is-a", "ontology relations", "ontology relation", "ontology events",
    "ontology add-concept", "ontology add-relation", "ontology add-event", "entity create",
    "entity import",
    "entity update", "entity delete", "entity get", "entity list", "entity history",
    "pose append", "pose stream", "pose get", "pose list", "relation assert",
    "relation retract", "relation list",
]


def test_help_lists_every_command(offline):
    out = offline.out("help")
    assert "usage: qstrr [--server ADDR] [--json] [--timeout SECONDS] AREA VERB" in out
    for command in ALL_COMMANDS:
        assert f"  {command} " in out, command
    assert offline.out("--help") == out
    # Without a command: the overview on stderr, exit 2.
    p = offline.run(rc=2)
    assert "Commands:" in p.stderr and p.stdout == ""


@pytest.mark.parametrize("command", ALL_COMMANDS)
def test_every_command_has_help(offline, command):
    out = offline.out(*command.split(), "--help")
    assert out.startswith(f"usage: qstrr {command}")
    assert offline.out("help", *command.split()) == out


def test_area_help_and_flag_docs(offline):
    out = offline.out("entity", "--help")
    for verb in ["create", "update", "delete", "get", "list", "history"]:
        assert f"qstrr entity {verb}" in out
    create = offline.out("entity", "create", "--help")
    for flag in ["--concept C", "--box", "--oriented-box", "--hull", "--extrude", "--z MIN,MAX",
                 "--frustum", "--mesh FILE", "--shape-json FILE", "--mass KG",
                 "--center-of-mass", "--inertia", "--material", "--friction", "--restitution",
                 "--valid-time T"]:
        assert flag in create, flag
    assert "(required)" in create
    stream = offline.out("pose", "stream", "--help")
    assert "entity,time,frame,x,y,z,qw,qx,qy,qz" in stream
    assert offline.run("entity", rc=2).stderr.startswith("qstrr: entity: missing verb")


def test_health(cli, offline):
    assert cli.out("health") == "SERVING\n"
    assert cli.json("health") == {"status": "SERVING"}
    assert cli.out("health", "--wait", "--timeout", "10") == "SERVING\n"
    err = offline.error("health", "--timeout", "2")
    assert err.startswith("qstrr: UNAVAILABLE: ")
    assert offline.address in err


def test_server_from_env_and_global_flags_after_the_verb(cli):
    env = {"QSTRR_SERVER": cli.address}
    assert cli.out("health", server=False, env=env) == "SERVING\n"
    # Global flags before the area, after the verb, and --server overriding the environment.
    a = cli.run("ontology", "get", "--json", "--server", cli.address, server=False,
                env={"QSTRR_SERVER": "127.0.0.1:1"}).stdout
    b = cli.run("--json", "--timeout=5", "ontology", "get").stdout
    c = cli.run("ontology", "--json", "get").stdout
    assert json.loads(a)["version"] == json.loads(b)["version"] == json.loads(c)["version"] == "0"


# --- ontology ----------------------------------------------------------------------------------


def test_ontology_reads(cli):
    summary = dict(line.rsplit(None, 1) for line in cli.out("ontology", "get").splitlines())
    whole = cli.json("ontology", "get")
    assert summary["version"] == "0" and whole["version"] == "0"
    assert int(summary["concepts"]) == len(whole["concepts"]) > 20
    assert int(summary["relation types"]) == len(whole["relationTypes"])
    assert int(summary["event types"]) == len(whole["eventTypes"]) >= 4

    exported = cli.out("ontology", "export")
    assert "concept Chair" in exported
    assert cli.json("ontology", "export")["text"].rstrip("\n") == exported.rstrip("\n")

    rows = table(cli.out("ontology", "concepts", "--under", "Furniture"))
    assert rows[0] == ["NAME", "TYPE", "PARENTS"]
    names = {r[0] for r in rows[1:]}
    assert {"Furniture", "Chair", "Table"} <= names
    assert "Robot" not in names
    strict = cli.json("ontology", "concepts", "--under", "Furniture", "--strict")
    assert "Furniture" not in {c["name"] for c in strict["concepts"]}
    assert len(table(cli.out("ontology", "concepts"))) - 1 == int(summary["concepts"])

    chair = cli.out("ontology", "concept", "Chair")
    assert "real_physical_object" in chair and "Furniture" in chair
    chair_json = cli.json("ontology", "concept", "Chair")
    assert chair_json["name"] == "Chair"
    assert chair_json["qualitativeType"] == "REAL_PHYSICAL_OBJECT"
    assert "Furniture" in chair_json["parents"]

    assert cli.out("ontology", "is-a", "Chair", "Furniture") == "yes\n"
    assert cli.out("ontology", "is-a", "Furniture", "Chair") == "no\n"  # exit 0 for no, too
    assert cli.json("ontology", "is-a", "Furniture", "Chair") == {"isA": False}

    rels = {r[0]: r for r in table(cli.out("ontology", "relations", "--under", "P"))[1:]}
    assert {"P", "PP", "TPP", "NTPP", "EQ"} <= set(rels)
    assert "DC" not in rels
    assert rels["TPP"][1] == "topological"
    strict = cli.json("ontology", "relations", "--under", "PP", "--strict")
    assert {r["name"] for r in strict["relationTypes"]} >= {"TPP", "NTPP"}
    assert "PP" not in {r["name"] for r in strict["relationTypes"]}
    tpp = cli.out("ontology", "relation", "TPP")
    assert "PP" in tpp and "TPPi" in tpp
    assert cli.json("ontology", "relation", "TPP")["inverseOf"] == "TPPi"

    events = {r[0]: r for r in table(cli.out("ontology", "events"))[1:]}
    assert events["onEnter"][1] == "DC->EC->PO"
    assert events["onStopInside"][1] == "NTPP->TPP->PO"
    assert {e["name"] for e in cli.json("ontology", "events")["eventTypes"]} >= {
        "onEnter", "onLeave", "onStartInside", "onStopInside"}


def test_ontology_extensions(cli):
    out = cli.out("ontology", "add-concept", "Stool", "--is-a", "Furniture",
                  "--doc", "a seat without a back")
    assert out.startswith("added concept Stool (ontology version 1, recorded 20")
    stool = cli.json("ontology", "concept", "Stool")
    assert stool["parents"] == ["Furniture"]
    assert stool["qualitativeType"] == "REAL_PHYSICAL_OBJECT"  # inherited
    assert stool["doc"] == "a seat without a back"
    assert cli.out("ontology", "is-a", "Stool", "PhysicalObject") == "yes\n"

    cli.out("ontology", "add-concept", "CleaningZone", "--is-a", "Space",
            "--type", "operational_space")
    assert cli.json("ontology", "concept", "CleaningZone")["qualitativeType"] == \
        "OPERATIONAL_SPACE"

    resp = cli.json("ontology", "add-relation", "leans_on", "--family", "semantic",
                    "--axioms", "irreflexive,asymmetric", "--doc", "x leans on y")
    assert resp["version"] == "3" and resp["recordTime"].endswith("Z")
    rel = cli.json("ontology", "relation", "leans_on")
    assert rel["family"] == "SEMANTIC" and rel["irreflexive"] and rel["asymmetric"]
    assert not rel["transitive"]
    cli.out("ontology", "add-relation", "TTPP", "--is-a", "TPP", "--axioms", "irreflexive")
    assert "TTPP" in {r["name"] for r in
                      cli.json("ontology", "relations", "--under", "PP")["relationTypes"]}

    cli.out("ontology", "add-event", "onPassThrough", "--sequence", "DC,EC,PO,EC,DC",
            "--subject", "Robot", "--object", "Room", "--doc", "through a room")
    events = {e["name"]: e for e in cli.json("ontology", "events")["eventTypes"]}
    assert events["onPassThrough"]["sequence"] == ["DC", "EC", "PO", "EC", "DC"]
    assert events["onPassThrough"]["subjectConcept"] == "Robot"

    assert cli.json("ontology", "get")["version"] == "5"


def test_ontology_as_of_reads_the_past(cli):
    # As of the record time of the first change: version 1, Stool but no Footrest.
    before = cli.json("ontology", "add-concept", "Stool", "--is-a", "Furniture")["recordTime"]
    cli.out("ontology", "add-concept", "Footrest", "--is-a", "Furniture")
    assert cli.json("ontology", "get")["version"] == "2"
    summary = cli.out("ontology", "get", "--as-of", before)
    assert summary.splitlines()[0].split() == ["version", "1"]
    names = {c["name"] for c in cli.json("ontology", "concepts", "--as-of", before)["concepts"]}
    assert "Stool" in names and "Footrest" not in names
    assert cli.out("ontology", "is-a", "Stool", "Furniture", "--as-of", before) == "yes\n"
    assert "NOT_FOUND" in cli.error("ontology", "concept", "Footrest", "--as-of", before)
    assert "concept Footrest" not in cli.out("ontology", "export", "--as-of", before)
    assert "concept Footrest" in cli.out("ontology", "export")


# --- entities ----------------------------------------------------------------------------------

OFF_TETRAHEDRON = """OFF
# a unit tetrahedron
4 4 6
0 0 0
1 0 0
0 1 0
0 0 1
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
"""


def test_entity_create_with_every_shape(cli, tmp_path):
    box = cli.json("entity", "create", "--concept", "Chair", "--id", "chair-1",
                   "--label", "red chair", "--box", "0,0,0,0.5,0.5,1", "--valid-time", T0)
    assert box["id"] == "chair-1" and box["label"] == "red chair"
    assert box["shape"]["box"] == {"min": {"x": 0, "y": 0, "z": 0},
                                   "max": {"x": 0.5, "y": 0.5, "z": 1}}
    assert box["validFrom"] == T0 and box["record"]["version"] == "1"

    ob = cli.json("entity", "create", "--concept", "Cabinet", "--oriented-box",
                  "1,2,0.5,0.7071067811865476,0,0,0.7071067811865476,0.5,0.3,0.5")
    assert ob["id"]  # generated
    assert ob["shape"]["orientedBox"]["center"]["position"] == {"x": 1, "y": 2, "z": 0.5}
    assert ob["shape"]["orientedBox"]["halfExtents"] == {"x": 0.5, "y": 0.3, "z": 0.5}

    hull = cli.json("entity", "create", "--concept", "Box", "--hull",
                    "0,0,0,1,0,0,0,1,0,0,0,1")
    assert hull["shape"]["convexHull"]["points"] == [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]

    room = cli.json("entity", "create", "--concept", "Room", "--id", "room-1", "--extrude",
                    "0 0, 4 0, 4 3, 0 3, 0 0; 1 1, 2 1, 2 2 | 5 0, 6 0, 6 1", "--z", "0,2.5")
    polys = room["shape"]["extrudedPolygon"]["polygons"]
    assert polys[0]["outer"]["xy"] == [0, 0, 4, 0, 4, 3, 0, 3]  # the closing point dropped
    assert polys[0]["holes"] == [{"xy": [1, 1, 2, 1, 2, 2]}]
    assert polys[1]["outer"]["xy"] == [5, 0, 6, 0, 6, 1]
    assert room["shape"]["extrudedPolygon"]["zMax"] == 2.5

    cam = cli.json("entity", "create", "--concept", "CameraRangeSpace",
                   "--frustum", "0,0,2,1,0,0,0,1.2,0.9,0.1,10")
    f = cam["shape"]["frustum"]
    assert (f["horizontalFov"], f["verticalFov"], f["near"], f["far"]) == (1.2, 0.9, 0.1, 10)
    assert cam["qualitativeType"] == "RANGE_SPACE"

    off = tmp_path / "tet.off"
    off.write_text(OFF_TETRAHEDRON)
    mesh = cli.json("entity", "create", "--concept", "Box", "--id", "tet", "--mesh", str(off))
    assert mesh["shape"]["mesh"]["verticesF64"] == [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]
    assert mesh["shape"]["mesh"]["indices"] == [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
    assert "mesh 4 vertices 4 triangles" in cli.out("entity", "get", "tet")

    shape_json = tmp_path / "shape.json"
    shape_json.write_text(json.dumps({"box": {"min": {"x": -1}, "max": {"x": 1, "y": 1, "z": 1}}}))
    sj = cli.json("entity", "create", "--concept", "Box", "--shape-json", str(shape_json))
    assert sj["shape"]["box"]["min"] == {"x": -1, "y": 0, "z": 0}

    plain = cli.out("entity", "create", "--concept", "Robot", "--id", "robot-1")
    assert plain.splitlines()[0].split() == ["id", "robot-1"]
    assert "shape       -" in plain


def test_entity_attributes_update_delete_history(cli):
    created = cli.out("entity", "create", "--concept", "Chair", "--id", "chair-1",
                      "--box", "0,0,0,1,1,1", "--mass", "5", "--center-of-mass", "0.5,0.5,0.4",
                      "--inertia", "1,0,0,0,2,0,0,0,3", "--material", "oak",
                      "--friction", "0.6", "--restitution", "0.2", "--valid-time", T0)
    fields = dict(line.split(None, 1) for line in created.splitlines()
                  if not line.startswith("center of mass"))
    assert fields["mass"].strip() == "5" and fields["material"].strip() == "oak"
    assert "center of mass  0.5,0.5,0.4" in created

    # An attribute flag changes that attribute only; the shape and the rest stay.
    e = cli.json("entity", "update", "chair-1", "--mass", "6", "--valid-time", at(60))
    a = e["attributes"]
    assert a["mass"] == 6 and a["material"] == "oak" and a["friction"] == 0.6
    # The inertia of the same body at the new mass (issue 13: it kept the old mass's).
    assert a["restitution"] == 0.2
    assert a["inertia"] == pytest.approx([1.2, 0, 0, 0, 2.4, 0, 0, 0, 3.6])
    assert a["centerOfMass"] == {"x": 0.5, "y": 0.5, "z": 0.4}
    assert e["shape"]["box"]["max"] == {"x": 1, "y": 1, "z": 1}
    assert e["record"]["version"] == "2"

    e = cli.json("entity", "update", "chair-1", "--label", "blue", "--valid-time", at(120))
    assert e["label"] == "blue" and e["attributes"]["mass"] == 6 and "box" in e["shape"]
    e = cli.json("entity", "update", "chair-1", "--box", "0,0,0,2,2,2", "--concept", "Furniture",
                 "--valid-time", at(180))
    assert e["conceptName"] == "Furniture" and e["shape"]["box"]["max"]["x"] == 2
    assert e["label"] == "blue"

    # Reads at a valid time and as of a record time.
    assert cli.json("entity", "get", "chair-1", "--at", at(90))["attributes"]["mass"] == 6
    v1 = cli.json("entity", "get", "chair-1", "--at", at(30))
    assert v1["attributes"]["mass"] == 5 and v1["label"] == ""
    recorded_v2 = cli.json("entity", "history", "chair-1")["versions"][1]["entity"]["record"][
        "recordTime"]
    as_of = cli.json("entity", "get", "chair-1", "--as-of", recorded_v2)
    assert as_of["record"]["version"] == "2" and as_of["label"] == ""

    deleted = cli.out("entity", "delete", "chair-1", "--valid-time", at(240))
    assert deleted.startswith("deleted chair-1 (version 5, recorded 20")
    assert "NOT_FOUND" in cli.error("entity", "get", "chair-1")
    assert cli.json("entity", "get", "chair-1", "--at", at(200))["conceptName"] == "Furniture"

    rows = table(cli.out("entity", "history", "chair-1"))
    assert rows[0][:4] == ["VERSION", "RECORDED", "VALID_FROM", "STATE"]
    assert [r[0] for r in rows[1:]] == ["1", "2", "3", "4", "5"]
    assert [r[3] for r in rows[1:]] == ["live"] * 4 + ["deleted"]
    assert rows[1][2] == T0
    history = cli.json("entity", "history", "chair-1")
    assert [v["deleted"] for v in history["versions"]] == [False] * 4 + [True]
    assert len(cli.json("entity", "history", "chair-1", "--as-of", recorded_v2)["versions"]) == 2


def test_entity_list_filters_and_pages(cli):
    # More entities than a page (the server's default page is 100): the client follows tokens.
    with grpc.insecure_channel(cli.address) as channel:
        stub = entity_pb2_grpc.EntityServiceStub(channel)
        for i in range(230):
            stub.CreateEntity(entity_pb2.CreateEntityRequest(entity=entity_pb2.Entity(
                id=f"box-{i:03d}", concept_name="Box")), timeout=10)
    cli.out("entity", "create", "--concept", "Chair", "--id", "chair-1", "--box", "0,0,0,1,1,1")
    cli.out("entity", "create", "--concept", "Table", "--id", "table-1")

    everything = cli.json("entity", "list")
    ids = [e["id"] for e in everything["entities"]]
    assert len(ids) == 232 and len(set(ids)) == 232
    assert everything["nextPageToken"] == ""
    rows = table(cli.out("entity", "list"))
    assert rows[0] == ["ID", "CONCEPT", "TYPE", "LABEL", "VALID_FROM", "VERSION", "SHAPE"]
    assert len(rows) == 233

    furniture = cli.json("entity", "list", "--concept", "Furniture")
    assert sorted(e["id"] for e in furniture["entities"]) == ["chair-1", "table-1"]
    no_shapes = cli.json("entity", "list", "--concept", "Chair", "--without-shapes")
    assert no_shapes["entities"][0]["id"] == "chair-1"
    assert "shape" not in no_shapes["entities"][0] or not no_shapes["entities"][0]["shape"]
    assert "(left out)" in cli.out("entity", "list", "--concept", "Chair", "--without-shapes")

    limited = cli.json("entity", "list", "--limit", "150")
    assert len(limited["entities"]) == 150 and limited["nextPageToken"]
    rest = cli.json("entity", "list", "--page-token", limited["nextPageToken"])
    assert [e["id"] for e in limited["entities"] + rest["entities"]] == ids
    assert len(table(cli.out("entity", "list", "--limit", "7"))) == 8

    cli.out("entity", "delete", "table-1")
    assert [e["id"] for e in cli.json("entity", "list", "--concept", "Furniture")["entities"]] \
        == ["chair-1"]
    recorded = cli.json("entity", "history", "table-1")["versions"][0]["entity"]["record"][
        "recordTime"]
    then = cli.json("entity", "list", "--concept", "Furniture", "--as-of", recorded)
    assert sorted(e["id"] for e in then["entities"]) == ["chair-1", "table-1"]
    assert cli.json("entity", "list", "--concept", "Sofa") == {"entities": [],
                                                                "nextPageToken": ""}


# --- poses -------------------------------------------------------------------------------------


def test_pose_append_get_list(cli):
    cli.out("entity", "create", "--concept", "Robot", "--id", "robot-1", "--valid-time", T0)
    out = cli.out("pose", "append", "robot-1", "--time", T0, "--frame", "map",
                  "--position", "0,0,0")
    assert out.startswith("appended 1 sample to robot-1 (recorded 20")
    resp = cli.json("pose", "append", "robot-1", "--time", "2026-12-12T09:00:10+01:00",
                    "--frame", "map", "--position", "10,0,0",
                    "--orientation", "0.7071067811865476,0,0,0.7071067811865476")
    assert resp["accepted"] == "1"

    got = cli.json("pose", "get", "robot-1", "--time", "2026-12-12T08:00:05Z")
    assert got["interpolated"] is True
    assert got["sample"]["pose"]["position"]["x"] == pytest.approx(5)
    assert got["sample"]["validTime"] == "2026-12-12T08:00:05Z"
    rows = table(cli.out("pose", "get", "robot-1", "--time", at(5)))
    assert rows[0] == ["TIME", "FRAME", "POSITION", "ORIENTATION", "RECORDED", "INTERPOLATED"]
    assert rows[1][:3] == ["2026-12-12T08:00:05Z", "map", "5,0,0"] and rows[1][5] == "yes"
    exact = cli.json("pose", "get", "robot-1", "--time", at(10))
    assert exact["interpolated"] is False

    # An older sample is refused unless it is a correction.
    err = cli.error("pose", "append", "robot-1", "--time", at(3), "--frame", "map",
                    "--position", "1,1,1")
    assert err.startswith("qstrr: FAILED_PRECONDITION: ")
    cli.out("pose", "append", "robot-1", "--time", at(3), "--frame", "map",
            "--position", "1,1,1", "--correction")

    rows = table(cli.out("pose", "list", "robot-1"))
    assert rows[0] == ["TIME", "FRAME", "POSITION", "ORIENTATION", "RECORDED"]
    assert [r[0] for r in rows[1:]] == [T0, "2026-12-12T08:00:03Z", "2026-12-12T08:00:10Z"]
    window = cli.json("pose", "list", "robot-1", "--from", at(1), "--to", at(10))
    assert [s["validTime"] for s in window["samples"]] == ["2026-12-12T08:00:03Z"]
    assert len(cli.json("pose", "list", "robot-1", "--limit", "2")["samples"]) == 2
    assert "OUT_OF_RANGE" in cli.error("pose", "get", "robot-1", "--time", at(-10))


def write_csv(path, rows, header=True):
    lines = ["# entity,time,frame,x,y,z,qw,qx,qy,qz"] if header else []
    lines += rows
    path.write_text("\n".join(lines) + "\n")
    return path


def test_pose_stream_csv_file(cli, tmp_path):
    cli.out("entity", "create", "--concept", "Robot", "--id", "robot-1", "--valid-time", T0)
    cli.out("entity", "create", "--concept", "Robot", "--id", "robot-2", "--valid-time", T0)
    rows = []
    for i in range(2500):
        rows.append(f"robot-1,@{T0_UNIX + i * 0.01:.2f},map,{i * 0.01},0,0,1,0,0,0")
        if i % 10 == 0:
            rows.append(f"robot-2, @{T0_UNIX + i // 10}.5 , map, 0 ,{i},0")  # no orientation
        if i % 500 == 0:
            rows.append("")
            rows.append("   # a comment")
    csv = write_csv(tmp_path / "poses.csv", rows)
    out = cli.out("pose", "stream", str(csv), "--batch", "1000")
    assert out == "acknowledged 2750 samples in 3 batches\n"
    samples = cli.json("pose", "list", "robot-1")["samples"]
    assert len(samples) == 2500
    assert samples[1]["validTime"] == "2026-12-12T08:00:00.010Z"
    assert samples[-1]["pose"]["position"]["x"] == pytest.approx(24.99)
    r2 = cli.json("pose", "list", "robot-2")["samples"]
    assert len(r2) == 250
    assert r2[0]["validTime"] == "2026-12-12T08:00:00.500Z"
    assert r2[1]["pose"]["position"] == {"x": 0, "y": 10, "z": 0}
    assert r2[1]["pose"].get("orientation", {"w": 1}) in ({"w": 1}, {"w": 1, "x": 0, "y": 0,
                                                                     "z": 0})

    # --json: one AppendPosesResponse a line, in order; stdin as "-".
    more = "\n".join(f"robot-1,{at(100 + i)},map,1,2,3,1,0,0,0" for i in range(5)) + "\n"
    p = cli.run("--json", "pose", "stream", "-", "--batch", "2", stdin=more)
    acks = [json.loads(line) for line in p.stdout.splitlines()]
    assert [a["batchId"] for a in acks] == ["1", "2", "3"]
    assert [a["accepted"] for a in acks] == ["2", "2", "1"]
    assert len(cli.json("pose", "list", "robot-1")["samples"]) == 2505

    # Corrections go into the past.
    old = write_csv(tmp_path / "old.csv", [f"robot-1,{at(50)},map,9,9,9,1,0,0,0"])
    assert "FAILED_PRECONDITION" in cli.error("pose", "stream", str(old))
    assert cli.out("pose", "stream", str(old), "--correction") == \
        "acknowledged 1 sample in 1 batch\n"


def test_pose_stream_errors_name_the_line(cli, tmp_path):
    cli.out("entity", "create", "--concept", "Robot", "--id", "robot-1", "--valid-time", T0)
    # A bad line: the batches before it are sent and acknowledged, the rest is not.
    rows = [f"robot-1,{at(i)},map,{i},0,0" for i in range(5)]
    rows.insert(3, "robot-1,soon,map,1,2,3")
    bad = write_csv(tmp_path / "bad.csv", rows)
    p = cli.run("pose", "stream", str(bad), "--batch", "2", rc=2)
    assert p.stdout == "acknowledged 2 samples in 1 batch\n"
    assert f"{bad}:5: field 2 (time)" in p.stderr
    assert len(cli.json("pose", "list", "robot-1")["samples"]) == 2

    short = write_csv(tmp_path / "short.csv", ["robot-1,@1,map,1,2"], header=False)
    assert f"{short}:1: expected 10 fields" in cli.error("pose", "stream", str(short), rc=2)

    # A batch the server rejects ends the stream; the error names the sample's line.
    rejected = write_csv(tmp_path / "rejected.csv", [
        f"robot-1,{at(10)},map,1,0,0",
        f"robot-1,{at(11)},map,1,0,0",
        f"robot-1,{at(12)},map,1,0,0",
        f"robot-1,{at(11)},map,1,0,0",  # not after the previous sample: line 5
        f"robot-1,{at(13)},map,1,0,0",
    ])
    p = cli.run("pose", "stream", str(rejected), "--batch", "2", rc=1)
    assert p.stdout == "acknowledged 2 samples in 1 batch\n"
    assert p.stderr.startswith("qstrr: ")
    assert f"{rejected}:5" in p.stderr or f"{rejected} lines 4-5" in p.stderr, p.stderr
    unknown = write_csv(tmp_path / "unknown.csv", [f"ghost,{at(10)},map,1,0,0"])
    err = cli.error("pose", "stream", str(unknown))
    assert err.startswith("qstrr: NOT_FOUND: ") or err.startswith("qstrr: INVALID_ARGUMENT: ")
    assert "ghost" in err and f"({unknown}:2)" in err
    assert "cannot open" in cli.error("pose", "stream", str(tmp_path / "missing.csv"), rc=2)


@pytest.mark.parametrize("window", ["1", "64"])
def test_pose_stream_window_and_a_refused_batch_in_the_middle(cli, tmp_path, window):
    """With up to --window batches in flight, a refused batch still names its line, the ones
    before it are stored and nothing after it is, though the CLI sent them already."""
    cli.out("entity", "create", "--concept", "Robot", "--id", "robot-w", "--valid-time", T0)
    rows = [f"robot-w,{at(i)},map,{i},0,0" for i in range(60)]
    rows[40] = f"robot-w,{at(3)},map,0,0,0"  # batch 9 starts older than what is stored: line 42
    csv = write_csv(tmp_path / "window.csv", rows)
    p = cli.run("pose", "stream", str(csv), "--batch", "5", "--window", window, rc=1)
    assert p.stdout == "acknowledged 40 samples in 8 batches\n"
    assert p.stderr.startswith("qstrr: FAILED_PRECONDITION: batch 9: samples[0]: "), p.stderr
    assert p.stderr.rstrip().endswith(f"({csv}:42)"), p.stderr
    samples = cli.json("pose", "list", "robot-w")["samples"]
    assert [s["pose"]["position"].get("x", 0) for s in samples] == list(range(40))

    more = write_csv(tmp_path / "more.csv", [f"robot-w,{at(100 + i)},map,1,0,0" for i in range(50)])
    assert cli.out("pose", "stream", str(more), "--batch", "3", "--window", window) == (
        "acknowledged 50 samples in 17 batches\n")
    assert "--window: " in cli.error("pose", "stream", str(more), "--window", "0", rc=2)


# --- relations ---------------------------------------------------------------------------------


def test_relations(cli):
    for concept, eid in [("Room", "room-1"), ("Chair", "chair-1"), ("Table", "table-1")]:
        cli.out("entity", "create", "--concept", concept, "--id", eid, "--valid-time", T0)
    out = cli.out("relation", "assert", "chair-1", "TPP", "room-1", "--from", T0,
                  "--id", "r1", "--source", "designer")
    assert out.startswith(f"asserted r1: chair-1 TPP room-1 [{T0}, -) (recorded 20")
    r2 = cli.json("relation", "assert", "table-1", "NTPP", "room-1", "--from", at(0),
                  "--to", at(3600))
    assert r2["id"] and r2["valid"] == {"begin": T0, "end": "2026-12-12T09:00:00Z"}
    cli.out("relation", "assert", "chair-1", "above", "table-1", "--from", at(0))

    rows = table(cli.out("relation", "list"))
    assert rows[0] == ["ID", "SUBJECT", "RELATION", "OBJECT", "FROM", "TO", "SOURCE"]
    assert len(rows) == 4
    r1 = next(r for r in rows if r[0] == "r1")
    assert r1[1:] == ["chair-1", "TPP", "room-1", T0, "-", "designer"]

    by_p = cli.json("relation", "list", "--relation", "P")["assertions"]
    assert sorted(a["relation"] for a in by_p) == ["NTPP", "TPP"]
    by_entity = cli.json("relation", "list", "--entity", "table-1")["assertions"]
    assert sorted(a["relation"] for a in by_entity) == ["NTPP", "above"]
    later = cli.json("relation", "list", "--from", at(7200))["assertions"]
    assert "NTPP" not in {a["relation"] for a in later} and len(later) == 2
    assert len(cli.json("relation", "list", "--limit", "1")["assertions"]) == 1

    retracted = cli.out("relation", "retract", "r1")
    assert retracted.startswith("retracted r1 (recorded 20")
    assert "r1" not in {a["id"] for a in cli.json("relation", "list")["assertions"]}
    with_retracted = cli.json("relation", "list", "--include-retracted")["assertions"]
    r1 = next(a for a in with_retracted if a["id"] == "r1")
    assert r1["retractedAt"].endswith("Z")
    rows = table(cli.out("relation", "list", "--include-retracted"))
    assert rows[0][-1] == "RETRACTED"
    before = cli.json("relation", "list", "--as-of", r2["record"]["recordTime"])["assertions"]
    assert {a["id"] for a in before} == {"r1", r2["id"]}


# --- usage errors: exit 2, a message naming the flag, nothing sent -----------------------------

USAGE_ERRORS = [
    (["frobnicate"], 'unknown area "frobnicate"'),
    (["entity", "frob"], 'unknown verb "frob"'),
    (["entity", "get"], "missing ID"),
    (["relation", "assert", "a", "P"], "missing OBJECT"),
    (["entity", "get", "a", "b"], 'unexpected argument "b"'),
    (["entity", "list", "--nope"], "unknown flag --nope"),
    (["entity", "create"], "--concept is required"),
    (["entity", "create", "--concept"], "--concept needs a value"),
    (["entity", "create", "--concept", "C", "--concept", "D"], "--concept is given twice"),
    (["entity", "create", "--concept", "C", "--box", "1,2,3"],
     "--box: expected 6 comma-separated numbers, got 3"),
    (["entity", "create", "--concept", "C", "--box", "0,0,0,1,1,x"], "--box: item 6"),
    (["entity", "create", "--concept", "C", "--box", "0,0,0,1,1,inf"], "not a finite number"),
    (["entity", "create", "--concept", "C", "--oriented-box", "0,0,0,1,0,0,0,1,1"],
     "--oriented-box: expected 10"),
    (["entity", "create", "--concept", "C", "--hull", "0,0,0,1"],
     "--hull: expected a multiple of 3"),
    (["entity", "create", "--concept", "C", "--frustum", "1,2"], "--frustum: expected 11"),
    (["entity", "create", "--concept", "C", "--extrude", "0 0, 1 0, 1 1"],
     "--extrude needs --z"),
    (["entity", "create", "--concept", "C", "--z", "0,1"], "--z is the height range of --extrude"),
    (["entity", "create", "--concept", "C", "--extrude", "0 0, 1 0, 1 1", "--z", "1"],
     "--z: expected MIN,MAX"),
    (["entity", "create", "--concept", "C", "--extrude", "0 0, 1 0, 1 1 | 0 0, 1", "--z", "0,1"],
     "polygon 2 outer ring point 2"),
    (["entity", "create", "--concept", "C", "--box", "0,0,0,1,1,1", "--hull", "0,0,0"],
     "--box and --hull both give a shape"),
    (["entity", "create", "--concept", "C", "--mesh", "/nonexistent/x.off"],
     "--mesh: /nonexistent/x.off: cannot read the file"),
    (["entity", "create", "--concept", "C", "--mass", "heavy"], '--mass: "heavy" is not a'),
    (["entity", "create", "--concept", "C", "--inertia", "1,2,3"], "--inertia: expected 9"),
    (["entity", "create", "--concept", "C", "--valid-time", "tomorrow"],
     '--valid-time: cannot parse "tomorrow" as a time'),
    (["entity", "update", "x"], "nothing to update"),
    (["entity", "get", "x", "--at", "2026-12-12"], "--at: cannot parse"),
    (["entity", "get", "x", "--as-of", "@1.1234567891"], "--as-of: cannot parse"),
    (["entity", "list", "--limit", "0"], '--limit: "0" is not an integer >= 1'),
    (["entity", "list", "--without-shapes=yes"], "--without-shapes takes no value"),
    (["ontology", "concepts", "--strict"], "--strict needs --under"),
    (["ontology", "add-concept", "X", "--type", "solid"], '--type: unknown qualitative type'),
    (["ontology", "add-relation", "X", "--family", "other"], "--family: unknown relation family"),
    (["ontology", "add-relation", "X", "--axioms", "transitive,funny"], 'unknown axiom "funny"'),
    (["ontology", "add-concept", "X", "--is-a", "A,,B"], "--is-a: empty item"),
    (["ontology", "add-event", "E"], "--sequence is required"),
    (["pose", "append", "r"], "--time is required"),
    (["pose", "append", "r", "--time", "now", "--frame", "map", "--position", "1,2"],
     "--position: expected 3"),
    (["pose", "append", "r", "--time", "now", "--frame", "", "--position", "1,2,3"],
     "--frame: the value must not be empty"),
    (["pose", "append", "r", "--time", "now", "--frame", "m", "--position", "1,2,3",
      "--orientation", "1,0,0"], "--orientation: expected 4"),
    (["pose", "stream", "x.csv", "--batch", "0"], '--batch: "0" is not an integer from 1'),
    (["pose", "get", "r"], "--time is required"),
    (["pose", "list", "r", "--from", "later"], "--from: cannot parse"),
    (["relation", "assert", "a", "P", "b"], "--from is required"),
    (["relation", "assert", "a", "P", "b", "--from", "now", "--to", "never"], "--to: cannot"),
    (["relation", "list", "--as-of", "x"], "--as-of: cannot parse"),
    (["--timeout", "0", "health"], '--timeout: "0" is not a number of seconds'),
    (["--bogus", "health"], "unknown flag --bogus"),
    (["health", "--server="], "--server: the address is empty"),
]


@pytest.mark.parametrize("args,message", USAGE_ERRORS, ids=[" ".join(a) for a, _ in USAGE_ERRORS])
def test_usage_errors_exit_2_before_any_call(offline, args, message):
    p = offline.run(*args, rc=2)
    assert p.stdout == ""
    assert p.stderr.startswith("qstrr: "), p.stderr
    assert message in p.stderr, p.stderr


def test_off_and_json_shape_files_are_checked(offline, tmp_path):
    # (A quad is split into triangles, as `shape check` does: --mesh uses geometry's readers.)
    out_of_range = tmp_path / "range.off"
    out_of_range.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 3\n")
    err = offline.error("entity", "create", "--concept", "C", "--mesh", str(out_of_range), rc=2)
    assert f"{out_of_range}:6: face 0: vertex index 3 out of range (3 vertices)" in err, err
    bad_json = tmp_path / "s.json"
    bad_json.write_text('{"sphere": {"radius": 1}}')
    err = offline.error("entity", "create", "--concept", "C", "--shape-json", str(bad_json), rc=2)
    assert "not a qstrr.v1.Shape in protobuf JSON" in err


# --- server errors: exit 1, "qstrr: CODE: message" ---------------------------------------------


@pytest.fixture(scope="module")
def seeded(module_qstrrd):
    c = Cli(QSTRR_BIN, module_qstrrd.address)
    c.out("entity", "create", "--concept", "Room", "--id", "room-1", "--valid-time", T0)
    c.out("entity", "create", "--concept", "Robot", "--id", "robot-1", "--valid-time", T0)
    c.out("pose", "append", "robot-1", "--time", at(10), "--frame", "map", "--position", "0,0,0")
    return c


SERVER_ERRORS = [
    (["ontology", "concept", "Unicorn"], "NOT_FOUND", "Unicorn"),
    (["ontology", "relation", "XX"], "NOT_FOUND", "XX"),
    (["ontology", "is-a", "Unicorn", "Chair"], "NOT_FOUND", "Unicorn"),
    (["ontology", "add-concept", "Chair"], ("ALREADY_EXISTS", "INVALID_ARGUMENT"), "Chair"),
    (["ontology", "add-concept", "Gizmo", "--is-a", "Nothing"], "INVALID_ARGUMENT", "Nothing"),
    (["ontology", "add-event", "onX", "--sequence", "DC,XX"], "INVALID_ARGUMENT", "XX"),
    (["entity", "create", "--concept", "Unicorn"], "INVALID_ARGUMENT", "Unicorn"),
    (["entity", "create", "--concept", "Room", "--id", "room-1"], "ALREADY_EXISTS", "room-1"),
    (["entity", "create", "--concept", "Room", "--id", "bad id"], "INVALID_ARGUMENT", "id"),
    (["entity", "create", "--concept", "Box", "--box", "1,1,1,0,0,0"], "INVALID_ARGUMENT", "box"),
    (["entity", "create", "--concept", "Box", "--oriented-box", "0,0,0,2,0,0,0,1,1,1"],
     "INVALID_ARGUMENT", "quaternion"),
    (["entity", "get", "ghost"], "NOT_FOUND", "ghost"),
    (["entity", "list", "--concept", "Unicorn"], ("INVALID_ARGUMENT", "NOT_FOUND"), "Unicorn"),
    (["relation", "list", "--relation", "Unknown"], ("INVALID_ARGUMENT", "NOT_FOUND"),
     "Unknown"),
    (["entity", "update", "ghost", "--label", "x"], "NOT_FOUND", "ghost"),
    (["entity", "update", "ghost", "--mass", "1"], "NOT_FOUND", "ghost"),
    (["entity", "delete", "ghost"], "NOT_FOUND", "ghost"),
    (["entity", "history", "ghost"], "NOT_FOUND", "ghost"),
    (["pose", "append", "robot-1", "--time", at(5), "--frame", "map", "--position", "0,0,0"],
     "FAILED_PRECONDITION", "robot-1"),
    (["pose", "append", "robot-1", "--time", at(20), "--frame", "map", "--position", "0,0,0",
      "--orientation", "2,0,0,0"], "INVALID_ARGUMENT", "quaternion"),
    (["pose", "get", "robot-1", "--time", at(0)], "OUT_OF_RANGE", ""),
    (["pose", "get", "ghost", "--time", at(0)], "NOT_FOUND", "ghost"),
    (["relation", "assert", "room-1", "Unknown", "robot-1", "--from", T0], "INVALID_ARGUMENT",
     "Unknown"),
    (["relation", "assert", "room-1", "TPP", "ghost", "--from", T0], "NOT_FOUND", "ghost"),
    (["relation", "assert", "room-1", "TPP", "robot-1", "--from", at(10), "--to", at(0)],
     "INVALID_ARGUMENT", ""),
    (["relation", "retract", "no-such-assertion"], "NOT_FOUND", "no-such-assertion"),
]


@pytest.mark.parametrize("args,code,word", SERVER_ERRORS,
                         ids=[" ".join(a) for a, _, _ in SERVER_ERRORS])
def test_server_errors_exit_1_with_code_and_message(seeded, args, code, word):
    p = seeded.run(*args, rc=1)
    assert p.stdout == ""
    line = p.stderr.strip()
    assert len(line.splitlines()) == 1, p.stderr
    prefix, got_code, message = line.split(": ", 2)
    assert prefix == "qstrr"
    assert got_code in ((code,) if isinstance(code, str) else code), line
    assert word in message and message.strip()
