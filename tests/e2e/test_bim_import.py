"""qstrr import ifc: the KIT house (AC14-FZK-Haus.ifc, from Debian's assimp-testmodels) read by
the client and created in qstrrd as one building, all or nothing (issue 14)."""

import datetime
import math
import re

import pytest

import qstrr
from test_cli import Cli

HOUSE = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc"


@pytest.fixture
def cli(qstrrd, qstrr_bin):
    return Cli(qstrr_bin, qstrrd.address)


def test_the_house_is_imported_as_one_building(cli, kb):
    out = cli.out("import", "ifc", HOUSE, "--building", "fzk-haus")
    assert "imported 120 entities and 204 relations into building fzk-haus" in out, out
    entities = list(kb.list_entities(building="fzk-haus", without_shapes=True))
    assert len(entities) == 120
    by_concept = {}
    for e in entities:
        by_concept[e.concept] = by_concept.get(e.concept, 0) + 1
        assert e.building == ("" if e.concept == "Building" else "fzk-haus"), e
    assert by_concept == {"Building": 1, "Storey": 2, "Room": 7, "Wall": 13, "Floor": 4,
                          "Door": 5, "Window": 11, "Furniture": 21, "Beam": 51, "Pillar": 1,
                          "Stairs": 1, "Opening": 3}
    rooms = {e.label for e in entities if e.concept == "Room"}
    assert "Küche" in rooms, rooms
    # Every room, wall and door has its mesh: those IFC++ makes with slivers (the gallery, which
    # the roof clips; walls with openings) or of several bodies (doors) are repaired, and the
    # report says how, a line each (a window's seven bodies, always).
    for e in entities:
        if e.concept in ("Room", "Wall", "Door"):
            kind = kb.get_entity(e.id).kind
            assert kind == "mesh", (e.id, kind)
    assert re.search(r"^meshes repaired: \d+$", out, re.M), out
    window = r"^  fzk-haus:1TAI4ouKX4Xx4lBDZIu5qM: united 7 bodies into 1 \(self-intersecting: "
    assert re.search(window, out, re.M), out
    # Each door is joined to a wall, and contained in a storey.
    doors = [e.id for e in entities if e.concept == "Door"]
    for door in doors:
        rels = list(kb.relations(entity=door))
        assert any(r.relation == "connected_via_joint" for r in rels), (door, rels)
        assert any(r.relation == "contained_in" and r.subject == door for r in rels), (door, rels)
    bounded = list(kb.relations(relation="bounded_by"))
    assert 0 < len(bounded) <= 92
    assert all(r.source == "ifc" for r in bounded)
    # Listed by building: every assertion of the import is the house's; another has none.
    assert len(list(kb.relations(building="fzk-haus"))) == 204
    kb.create_entity("Building", id="shed")
    assert list(kb.relations(building="shed")) == []


def test_an_import_is_all_or_nothing_and_a_dry_run_sends_nothing(cli, kb):
    out = cli.out("import", "ifc", HOUSE, "--building", "fzk-haus", "--dry-run")
    assert "dry run: building fzk-haus is new; 120 entities and 204 relations would be " \
        "created; nothing sent" in out, out
    assert "convex hulls instead of meshes" in out and "open shell" in out
    assert list(kb.list_entities()) == []
    # One of the house's ids taken already: the whole import is refused, the Building too.
    kb.create_entity("Chair", id="fzk-haus:2pk5.TMeTAfP.Cf.5S2PfR")
    err = cli.error("import", "ifc", HOUSE, "--building", "fzk-haus")
    assert "ALREADY_EXISTS" in err and "fzk-haus:2pk5.TMeTAfP.Cf.5S2PfR" in err, err
    assert [e.id for e in kb.list_entities()] == ["fzk-haus:2pk5.TMeTAfP.Cf.5S2PfR"]
    with pytest.raises(qstrr.QstrrError) as no_building:
        kb.get_entity("fzk-haus")
    assert no_building.value.code.name == "NOT_FOUND"


def _revised_house(tmp_path):
    """The house with the living room renamed, a kitchen cabinet moved 20 cm along x and another
    taken out (with the references to it)."""
    text = open(HOUSE, encoding="latin-1").read()
    renamed = text.replace("#199855,#199844,'Wohnen',", "#199855,#199844,'Wohnzimmer',")
    moved = renamed.replace("#32177= IFCCARTESIANPOINT((0.86952141,-3.1944967,0.));",
                            "#32177= IFCCARTESIANPOINT((1.06952141,-3.1944967,0.));")
    lines = [line for line in moved.splitlines()
             if not line.startswith(("#26790= ", "#26822= "))]
    out = re.sub(r"#26790,|,#26790(?=\))", "", "\n".join(lines))
    assert not re.search(r"#26790\b", out) and renamed != text and moved != renamed
    path = tmp_path / "haus-revised.ifc"
    path.write_text(out + "\n", encoding="latin-1")
    return str(path)


def test_a_revision_writes_only_what_changed_and_the_design_before_stays_readable(
        cli, kb, tmp_path):
    t1, t2, t3 = "2026-05-01T08:00:00Z", "2026-06-01T08:00:00Z", "2026-07-01T08:00:00Z"
    june, july = (datetime.datetime(2026, m, 1, 8, tzinfo=datetime.timezone.utc) for m in (6, 7))
    cli.run("import", "ifc", HOUSE, "--building", "fzk-haus", "--valid-time", t1)
    living = "fzk-haus:1LT6zcWS5FfeefomsyGq7a"
    moved = "fzk-haus:167KXdKof41x8LiwyqdgRN"
    removed = "fzk-haus:2pk5.TMeTAfP.Cf.5S2PfR"
    before_shape = kb.get_entity(moved).shape

    # The same file again changes nothing: no version is written.
    out = cli.out("import", "ifc", HOUSE, "--building", "fzk-haus", "--valid-time", t2)
    assert "no changes: building fzk-haus is as the file describes it" in out, out
    assert len(kb.entity_history(living)) == 1

    revised = _revised_house(tmp_path)
    out = cli.out("import", "ifc", revised, "--building", "fzk-haus", "--valid-time", t3,
                  "--dry-run")
    assert "0 created, 2 changed, 1 deleted" in out and "dry run: nothing sent" in out, out
    assert len(kb.entity_history(living)) == 1

    out = cli.out("import", "ifc", revised, "--building", "fzk-haus", "--valid-time", t3)
    assert "revision of building fzk-haus from 2026-07-01T08:00:00Z: 0 created, 2 changed, " \
        "1 deleted" in out, out
    assert f"~ {living}  Room 'Wohnzimmer': label 'Wohnen' -> 'Wohnzimmer'" in out, out
    assert f"~ {moved}  Furniture 'Kuechenschra...': shape" in out, out
    assert f"- {removed}  Furniture 'Kuechenschra...'" in out, out
    ended = [line for line in out.splitlines() if line.startswith("  - relation ")]
    assert ended and all(removed in line for line in ended), out

    # From t3 on, the revised design; at t2, the one before.
    assert kb.get_entity(living, at=july).label == "Wohnzimmer"
    assert kb.get_entity(living, at=june).label == "Wohnen"
    assert len(kb.entity_history(living)) == 2
    assert kb.get_entity(moved, at=june).shape == before_shape
    assert kb.get_entity(moved, at=july).shape != before_shape
    assert kb.get_entity(removed, at=june).concept == "Furniture"
    with pytest.raises(qstrr.QstrrError) as gone:
        kb.get_entity(removed, at=july)
    assert gone.value.code.name == "NOT_FOUND"
    # Its relations held until t3, and hold no more.
    held = list(kb.relations(entity=removed, begin=june, end=june + datetime.timedelta(days=1)))
    assert held and all(r.end == july for r in held), held
    assert list(kb.relations(entity=removed, begin=july)) == []
    # The revised file again: nothing more.
    out = cli.out("import", "ifc", revised, "--building", "fzk-haus", "--valid-time", t3)
    assert "no changes" in out, out
    # A revision before the design it revises is refused, nothing sent.
    err = cli.error("import", "ifc", HOUSE, "--building", "fzk-haus", "--valid-time", t2)
    assert "after the revision's valid time" in err and "nothing sent" in err, err


def test_bad_files_and_ids_are_refused_before_anything_is_sent(cli, kb, tmp_path):
    garbage = tmp_path / "garbage.ifc"
    garbage.write_text("this is not STEP\n")
    err = cli.error("import", "ifc", str(garbage), "--building", "b", rc=2)
    assert "garbage.ifc" in err and "nothing sent" in err
    err = cli.error("import", "ifc", str(tmp_path / "missing.ifc"), "--building", "b", rc=2)
    assert "missing.ifc" in err
    err = cli.error("import", "ifc", HOUSE, "--building", "not an id", rc=2)
    assert "building id" in err
    err = cli.error("import", "ifc", HOUSE, rc=2)
    assert "--building" in err
    assert list(kb.list_entities()) == []


def test_the_room_graph_joins_the_rooms_through_their_doors_and_openings(cli, kb):
    cli.run("import", "ifc", HOUSE, "--building", "fzk-haus")
    entities = list(kb.list_entities(building="fzk-haus", without_shapes=True))
    room = {e.label: e.id for e in entities if e.concept == "Room"}
    door = {e.label: e.id for e in entities if e.concept == "Door"}
    openings = sorted(e.id for e in entities if e.concept == "Opening")
    assert len(openings) == 3
    # The hall (Flur) opens onto the bathroom, the office and the bedroom through the three
    # interior doors, and onto the living room (Wohnen) through an opening without a door (a
    # virtual space boundary); the kitchen and the gallery above lie beyond the living room,
    # each through an opening of its own. The front and terrace doors lead outside, to no room.
    reached = kb.reachable_rooms(room["Flur"])
    first = {r: ds for r, ds in reached if len(ds) == 1}
    assert first == {room["Bad"]: (door["Innentuer-2"],), room["Buero"]: (door["Innentuer-3"],),
                     room["Schlafzimmer"]: (door["Innentuer-1"],),
                     room["Wohnen"]: first[room["Wohnen"]]}, reached
    via_living = first[room["Wohnen"]][0]
    assert via_living in openings
    beyond = {r: ds for r, ds in reached if len(ds) == 2}
    assert set(beyond) == {room["Küche"], room["Galerie"]}, reached
    assert all(ds[0] == via_living and ds[1] in openings for ds in beyond.values()), reached
    assert [r for r, _ in reached][:4] == sorted(first), reached  # nearest first, then by id
    from_bath = dict(kb.reachable_rooms(room["Bad"]))
    assert from_bath[room["Flur"]] == (door["Innentuer-2"],)
    assert from_bath[room["Buero"]] == (door["Innentuer-2"], door["Innentuer-3"])
    assert from_bath[room["Küche"]] == (door["Innentuer-2"],) + beyond[room["Küche"]]
    from_kitchen = dict(kb.reachable_rooms(room["Küche"]))
    assert from_kitchen[room["Wohnen"]] == (beyond[room["Küche"]][1],)
    out = cli.out("reason", "reachable", room["Flur"])
    assert f"{room['Bad']} through {door['Innentuer-2']}" in out, out
    err = cli.error("reason", "reachable", door["Haustuer"])
    assert "INVALID_ARGUMENT" in err and "not a BuildingSpace" in err
    err = cli.error("reason", "reachable", "fzk-haus:nothing")
    assert "NOT_FOUND" in err


def test_a_visitor_walking_from_the_hall_into_the_bathroom(cli, kb):
    """Through Innentuer-2 (x 5.22 - 6.10 in the wall between the hall, y up to 5.75, and the
    bathroom, from y 5.99): a person 0.4 m deep walks along y at 1 m/s from y = 4.6, so its
    front reaches the hall's wall at 0.95 s and the bathroom's at 1.19 s, its back leaves the
    hall at 1.35 s and is inside the bathroom at 1.59 s."""
    cli.run("import", "ifc", HOUSE, "--building", "fzk-haus")
    label = {e.id: e.label for e in kb.list_entities(building="fzk-haus", without_shapes=True)}
    t0 = datetime.datetime(2027, 1, 4, 9, 0, 0, tzinfo=datetime.timezone.utc)
    kb.create_entity("Person", id="visitor", building="fzk-haus",
                     shape=qstrr.box((-0.2, -0.2, 0.1), (0.2, 0.2, 1.8)),
                     valid_time=t0 - datetime.timedelta(seconds=1))
    kb.append_poses([qstrr.PoseSample("visitor", t0, (5.66, 4.6, 0)),
                     qstrr.PoseSample("visitor", t0 + datetime.timedelta(seconds=3.4),
                                      (5.66, 8.0, 0))])
    got = [(e.type, label[e.object], (e.time - t0).total_seconds())
           for e in kb.events(entity="visitor")]
    want = [("onStopInside", "Flur", 0.95), ("onEnter", "Bad", 1.19),
            ("onLeave", "Flur", 1.35), ("onStartInside", "Bad", 1.59)]
    assert [(t, room) for t, room, _ in got] == [(t, room) for t, room, _ in want], got
    for (_, _, at), (_, _, expected) in zip(got, want):
        assert abs(at - expected) < 0.002, got


def _step_records(path):
    """The file's instances: {#id: (CLASS, argument text)}."""
    records = {}
    for line in open(path, encoding="latin-1"):
        m = re.match(r"#(\d+)= ?([A-Z0-9]+)\((.*)\);\s*$", line)
        if m:
            records[int(m.group(1))] = (m.group(2), m.group(3))
    return records


def _extrusion_volumes(path):
    """Each IfcSpace's GlobalId -> the volume of its extruded body, computed from the file
    itself (profile polyline area by the shoelace formula, times the depth), or None for a body
    that is not a plain extrusion (the gallery, clipped by the roof)."""
    records = _step_records(path)
    refs = lambda text: [int(x) for x in re.findall(r"#(\d+)", text)]  # noqa: E731
    volumes = {}
    for cls, args in records.values():
        if cls != "IFCSPACE":
            continue
        global_id = re.match(r"'([^']*)'", args).group(1)
        shape = refs(args)[2]  # OwnerHistory, ObjectPlacement, Representation
        body = None
        for rep in refs(records[shape][1]):
            if "'Body'" in records[rep][1]:
                items = refs(records[rep][1])[1:]
                body = records[items[0]] if len(items) == 1 else None
        if body is None or body[0] != "IFCEXTRUDEDAREASOLID":
            volumes[global_id] = None
            continue
        profile = records[refs(body[1])[0]]
        polyline = records[refs(profile[1])[0]]
        assert profile[0] == "IFCARBITRARYCLOSEDPROFILEDEF" and polyline[0] == "IFCPOLYLINE"
        points = [tuple(float(v) for v in records[p][1].strip("()").split(","))
                  for p in refs(polyline[1])]
        area = abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(points, points[1:]))) / 2
        depth = float(body[1].rsplit(",", 1)[1])
        volumes[global_id] = area * depth
    return volumes


def _mesh_volume(shape):
    v, idx = shape.mesh.vertices_f64, shape.mesh.indices
    total = 0.0
    for i in range(0, len(idx), 3):
        a, b, c = (v[3 * k:3 * k + 3] for k in idx[i:i + 3])
        total += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                  + a[2] * (b[0] * c[1] - b[1] * c[0]))
    return total / 6


def test_each_space_has_the_volume_of_its_extrusion_and_each_piece_of_furniture_a_room(cli, kb):
    cli.run("import", "ifc", HOUSE, "--building", "fzk-haus")
    expected = _extrusion_volumes(HOUSE)
    assert len(expected) == 7 and sum(v is not None for v in expected.values()) == 6, expected
    rooms = [e for e in kb.list_entities(building="fzk-haus", concept="Room")]
    assert len(rooms) == 7
    for room in rooms:
        global_id = room.id.split(":", 1)[1].replace(".", "$")
        volume = expected[global_id]
        if volume is None:
            continue  # the gallery: clipped by the roof, no extrusion to compare with
        assert room.proto.shape.HasField("mesh"), room.id
        assert _mesh_volume(room.proto.shape) == pytest.approx(volume, rel=1e-6), room.label
    # Every furnishing element lies in a room: TPP or NTPP of one, measured from the shapes with
    # the 5 mm the import checks space boundaries with (a bath, a bed, a desk and a WC stand
    # flush against walls and floor; exactly, their hulls come out a few ulps beyond them: PO).
    furniture = {e.id for e in kb.list_entities(building="fzk-haus", concept="Furniture",
                                               without_shapes=True)}
    assert len(furniture) == 21
    placed = {}
    for room in rooms:
        found = kb.related(room.id, "P", concept="Furniture", tolerance=0.005)
        for t in found.topological:
            assert set(t.relations) <= {"TPP", "NTPP"}, t
            placed.setdefault(t.subject, []).append(room.label)
    assert set(placed) == furniture, sorted(furniture - set(placed))
    assert all(len(r) == 1 for r in placed.values()), placed


def test_doors_turn_on_hinges_in_their_walls(cli, kb):
    t0 = datetime.datetime(2026, 5, 1, 8, tzinfo=datetime.timezone.utc)
    cli.run("import", "ifc", HOUSE, "--building", "fzk-haus", "--valid-time", "2026-05-01T08:00:00Z")
    entities = list(kb.list_entities(building="fzk-haus", without_shapes=True))
    concept = {e.id: e.concept for e in entities}
    room = {e.label: e.id for e in entities if e.concept == "Room"}
    door = {e.label: e.id for e in entities if e.concept == "Door"}
    hinges = list(kb.relations(building="fzk-haus", relation="free_rotation_around_axis"))
    assert len(hinges) == 5 and {h.subject for h in hinges} == set(door.values()), hinges
    joints = {(r.subject, r.object) for r in kb.relations(relation="connected_via_joint")}
    for h in hinges:
        assert concept[h.object] == "Wall" and (h.subject, h.object) in joints, h
        axis = h.proto.attachment.axis
        assert (axis.x, axis.y, axis.z) == (0, 0, 1), h
    # The bathroom door (Innentuer-2, in the wall between the hall and the bathroom): its shape
    # is in its hinge's frame, from the jamb on; the hinge places it at x 5.2175, where the
    # opening begins, so it stands where the file put it, closed: EC with the hall.
    bath_door = door["Innentuer-2"]
    hinge = next(h for h in hinges if h.subject == bath_door)
    offset = hinge.proto.attachment.offset.position
    assert (offset.x, offset.y) == pytest.approx((5.2175, 5.8)), offset
    closed = kb.pose_at(bath_door, t0 + datetime.timedelta(seconds=1))
    assert closed.position == pytest.approx((offset.x, offset.y, offset.z))
    assert closed.orientation == pytest.approx((1, 0, 0, 0))
    at = t0 + datetime.timedelta(seconds=1)
    assert kb.infer_relation(bath_door, room["Flur"], at=at).relations == ("EC",)
    assert kb.infer_relation(bath_door, room["Bad"], at=at).relations == ("DC",)
    # Opened a quarter turn over ten seconds, it turns about the jamb into the bathroom: the
    # monitor derives its onEnter, about a second after it starts to turn.
    kb.append_joint_values([(bath_door, t0 + datetime.timedelta(seconds=10), 0.0),
                            (bath_door, t0 + datetime.timedelta(seconds=20), math.pi / 2)])
    opened = kb.pose_at(bath_door, t0 + datetime.timedelta(seconds=20))
    assert opened.position == pytest.approx((offset.x, offset.y, offset.z))
    assert opened.orientation == pytest.approx((math.sqrt(0.5), 0, 0, math.sqrt(0.5)))
    at = t0 + datetime.timedelta(seconds=20)
    assert kb.infer_relation(bath_door, room["Bad"], at=at).relations == ("PO",)
    events = [(e.type, e.object) for e in kb.events(entity=bath_door)]
    assert events == [("onEnter", room["Bad"])], events
    # The same file again: the hinges hold, nothing changes.
    out = cli.out("import", "ifc", HOUSE, "--building", "fzk-haus")
    assert "no changes" in out, out
