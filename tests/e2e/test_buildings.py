"""Buildings as scopes, the first step: every entity names the Building it belongs to (or the
default one), listings can be limited to a building, and what names a building is checked."""

import datetime

import pytest

import qstrr
from test_cli import Cli

T0 = datetime.datetime(2026, 12, 1, 8, 0, 0)


def test_entities_belong_to_a_building_and_list_by_it(kb):
    kb.create_entity("Building", id="house", shape=qstrr.box((0, 0, 0), (10, 8, 6)), valid_time=T0)
    kb.create_entity("Room", id="kitchen", building="house",
                     shape=qstrr.box((0, 0, 0), (4, 4, 3)), valid_time=T0)
    kb.create_entities([{"concept": "Room", "id": "hall", "building": "house",
                         "shape": qstrr.box((4, 0, 0), (10, 4, 3))},
                        {"concept": "Room", "id": "shed", "shape": qstrr.box((20, 0, 0), (22, 2, 2))}],
                       valid_time=T0)
    assert kb.get_entity("kitchen").building == "house"
    assert kb.get_entity("shed").building == ""  # the default building
    assert kb.get_entity("house").building == ""  # a Building is its own scope
    assert [e.id for e in kb.list_entities(building="house")] == ["hall", "house", "kitchen"]
    assert [e.id for e in kb.list_entities(concept="Room", building="house")] == ["hall", "kitchen"]
    # A new version keeps the building.
    kb.update_entity("kitchen", label="the kitchen")
    assert kb.get_entity("kitchen").building == "house"


def test_what_names_a_building_is_checked(kb):
    kb.create_entity("Building", id="house", valid_time=T0)
    kb.create_entity("Room", id="kitchen", building="house", valid_time=T0)
    cases = [
        (dict(concept="Room", id="bath", building="castle"), "NOT_FOUND", "no building 'castle'"),
        (dict(concept="Room", id="bath", building="kitchen"), "INVALID_ARGUMENT",
         "'kitchen' is a Room, not a Building"),
        (dict(concept="Building", id="annex", building="house"), "INVALID_ARGUMENT",
         "is its own building"),
        (dict(concept="Room", id="bath", building="bad id!"), "INVALID_ARGUMENT",
         "entity.building_id"),
    ]
    for kwargs, code, text in cases:
        with pytest.raises(qstrr.QstrrError) as e:
            kb.create_entity(valid_time=T0, **kwargs)
        assert e.value.code.name == code, (kwargs, e.value)
        assert text in str(e.value), (kwargs, e.value)
    with pytest.raises(qstrr.QstrrError) as e:
        kb.create_entity("Room", id="bath", building="house",
                         valid_time=T0 - datetime.timedelta(days=1))
    assert e.value.code.name == "FAILED_PRECONDITION" and "does not exist at" in str(e.value)
    assert [e.id for e in kb.list_entities(concept="Room")] == ["kitchen"]  # nothing written
    # A building becomes nothing else, and is deleted after what it holds.
    with pytest.raises(qstrr.QstrrError) as e:
        kb.update_entity("house", concept="Room")
    assert e.value.code.name == "FAILED_PRECONDITION"
    with pytest.raises(qstrr.QstrrError) as e:
        kb.delete_entity("house")
    assert e.value.code.name == "FAILED_PRECONDITION" and "'kitchen'" in str(e.value)
    kb.delete_entity("kitchen")
    kb.delete_entity("house")


def test_the_cli_creates_and_lists_by_building(qstrrd, qstrr_bin):
    cli = Cli(qstrr_bin, qstrrd.address)
    cli.run("entity", "create", "--concept", "Building", "--id", "depot")
    made = cli.out("entity", "create", "--concept", "Room", "--id", "bay-1", "--building", "depot",
                   "--box", "0,0,0,4,4,3")
    assert any(line.split()[:2] == ["building", "depot"] for line in made.splitlines()), made
    cli.run("entity", "create", "--concept", "Room", "--id", "yard")
    listed = cli.out("entity", "list", "--building", "depot")
    ids = [line.split()[0] for line in listed.splitlines()[1:]]
    assert ids == ["bay-1", "depot"], listed
    err = cli.error("entity", "create", "--concept", "Room", "--building", "castle")
    assert "no building 'castle'" in err


def two_depots_and_a_robot(kb, concept, prefix, shape, path):
    """Depots north and south, each with an entity `prefix-DEPOT` of `concept` at the same local
    coordinates; a robot in the north depot driving along y = 5 through `path` ((s, x), ...)."""
    for depot in ("north", "south"):
        kb.create_entity("Building", id=depot, valid_time=T0)
        kb.create_entity(concept, id=f"{prefix}-{depot}", building=depot, shape=shape,
                         valid_time=T0)
    kb.create_entity("Robot", id="robot", building="north", shape=qstrr.box((-1, -1, 0), (1, 1, 1)),
                     valid_time=T0)
    kb.append_poses([qstrr.PoseSample("robot", T0 + datetime.timedelta(seconds=s), (x, 5, 0.1))
                     for s, x in path])


def test_events_stay_within_their_building(kb):
    # The robot drives into the bay of its depot and out again.
    two_depots_and_a_robot(kb, "Room", "bay", qstrr.box((0, 0, 0), (20, 10, 3)),
                           ((1, -10), (3, 10), (5, -10)))
    events = [(e.type, e.subject, e.object) for e in kb.events(entity="robot")]
    assert events, "the robot's own bay gave no events"
    assert all("bay-north" in (s, o) for _, s, o in events), events
    assert not [e for e in kb.events() if "bay-south" in (e.subject, e.object)]
    # Listed by building: the north depot's are the robot's; the south depot has none.
    assert [e.seq for e in kb.events(building="north")] == [e.seq for e in kb.events()]
    assert list(kb.events(building="south")) == []
    assert list(kb.events(building="south", concept="Room")) == []


def test_coverage_sees_only_with_the_range_spaces_of_the_subjects_building(kb):
    # The same view in both depots; the robot stands in the north one's.
    two_depots_and_a_robot(kb, "CameraRangeSpace", "view", qstrr.box((0, 0, 0), (10, 10, 3)),
                           ((1, 5), (3, 5)))
    begin, end = T0 + datetime.timedelta(seconds=1), T0 + datetime.timedelta(seconds=3)
    report = kb.coverage("robot", begin, end)
    assert set(report.visible) == {"view-north"}, report.visible
    with pytest.raises(qstrr.QstrrError) as e:
        kb.coverage("robot", begin, end, range_spaces=["view-north", "view-south"])
    assert e.value.code.name == "INVALID_ARGUMENT"
    assert "range_space_ids[1]" in str(e.value) and "building 'south'" in str(e.value)


def test_reasoning_stays_within_a_building_and_relations_do_not_cross_one(kb):
    """Two depots with a shelf each at the same local coordinates and a crate in the north one's
    shelf: the crate is related to the north shelf only, and no assertion joins the depots."""
    for depot in ("north", "south"):
        kb.create_entity("Building", id=depot, valid_time=T0)
        kb.create_entity("Shelf", id=f"shelf-{depot}", building=depot,
                         shape=qstrr.box((0, 0, 0), (4, 2, 3)), valid_time=T0)
    kb.create_entity("Box", id="crate", building="north",
                     shape=qstrr.box((1, 0.5, 1), (2, 1.5, 2)), valid_time=T0)
    at = T0 + datetime.timedelta(seconds=1)
    related = kb.related("crate", "P", concept="Shelf", entity_is_subject=True, at=at)
    assert list(related) == ["shelf-north"], related
    topological, _ = kb.inferred("crate", at=at)
    assert {t.object for t in topological} == {"shelf-north"}, topological
    # Two entities of two buildings have no measured relation: nothing is known of them.
    inference = kb.infer_relation("crate", "shelf-south", at=at)
    assert inference.basis != "MEASURED" and len(inference.relations) == 8, inference

    with pytest.raises(qstrr.QstrrError) as refused:
        kb.assert_relation("crate", "NTPP", "shelf-south", begin=T0)
    assert refused.value.code.name == "FAILED_PRECONDITION"
    assert "'crate' belongs to building 'north' and 'shelf-south' to building 'south'" in \
        str(refused.value), refused.value
    with pytest.raises(qstrr.QstrrError) as refused:
        kb.apply_changes(create=[{"concept": "Box", "id": "bin", "building": "south"}],
                         relations=[{"subject": "bin", "relation": "P", "object": "shelf-north",
                                     "begin": at}], valid_time=at)
    assert refused.value.code.name == "FAILED_PRECONDITION"
    assert "relations[0]: 'bin' belongs to building 'south'" in str(refused.value), refused.value
    with pytest.raises(qstrr.QstrrError):
        kb.get_entity("bin")  # nothing written
    # Two buildings may be related on their site; and within one building all is as before.
    kb.assert_relation("north", "DC", "south", begin=T0)
    kb.assert_relation("crate", "NTPP", "shelf-north", begin=T0)
    assert kb.check_consistency(at=at)


def test_a_listing_by_building_names_a_building(kb):
    kb.create_entity("Building", id="depot", valid_time=T0)
    kb.create_entity("Room", id="bay", building="depot", valid_time=T0)
    for listing in (kb.list_entities, kb.relations, kb.events):
        with pytest.raises(qstrr.QstrrError) as e:
            list(listing(building="bay"))
        assert e.value.code.name == "INVALID_ARGUMENT", listing
        assert "building_id: 'bay' is a Room, not a Building" in str(e.value), e.value
        with pytest.raises(qstrr.QstrrError) as e:
            list(listing(building="castle"))
        assert e.value.code.name == "NOT_FOUND" and "no building 'castle'" in str(e.value)
    assert [x.id for x in kb.list_entities(building="depot")] == ["bay", "depot"]


def test_a_control_room_watches_the_events_of_its_building(kb):
    """A watcher of the north depot gets its events, stored and then live; never the south's,
    though the two depots' bays and robots are at the same local coordinates."""
    import threading

    for depot in ("north", "south"):
        kb.create_entity("Building", id=depot, valid_time=T0)
        kb.create_entity("Room", id=f"bay-{depot}", building=depot,
                         shape=qstrr.box((0, 0, 0), (20, 10, 3)), valid_time=T0)
        kb.create_entity("Robot", id=f"robot-{depot}", building=depot,
                         shape=qstrr.box((-1, -1, 0), (1, 1, 1)), valid_time=T0)

    def drive(first, last):
        for s in range(first, last):
            x = 10 if s % 2 else -10
            kb.append_poses([qstrr.PoseSample(f"robot-{d}", T0 + datetime.timedelta(seconds=s),
                                              (x, 5, 0.1)) for d in ("north", "south")])

    drive(1, 4)  # in, out, in: stored before the watch begins
    stored = [e.seq for e in kb.events(building="north")]
    assert stored and all(e.subject == "robot-north" for e in kb.events(building="north"))
    seen, target = [], []
    stream = kb.watch_events(building="north")

    def watch():
        for e in stream:
            seen.append(e)
            if target and len(seen) >= target[0]:
                break
    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    drive(4, 7)  # out, in, out: live
    everything = [e.seq for e in kb.events(building="north")]
    assert len(everything) > len(stored)
    target.append(len(everything))
    drive(7, 8)  # in once more: the watcher, up to date, sees it and stops
    thread.join(timeout=20)
    assert not thread.is_alive(), (len(seen), len(everything), [e.seq for e in seen])
    stream.close()
    assert [e.seq for e in seen][:len(everything)] == everything
    assert all(e.subject == "robot-north" and e.object == "bay-north" for e in seen), seen
    with pytest.raises(qstrr.QstrrError) as e:
        next(kb.watch_events(building="bay-north"))
    assert e.value.code.name == "INVALID_ARGUMENT" and "not a Building" in str(e.value)


def test_a_consistency_check_of_one_building(kb, qstrrd, qstrr_bin):
    """The north depot's requirements contradict its geometry; the south's hold: checked
    building by building, only the north one is inconsistent."""
    for depot in ("north", "south"):
        kb.create_entity("Building", id=depot, valid_time=T0)
        kb.create_entity("Shelf", id=f"shelf-{depot}", building=depot,
                         shape=qstrr.box((0, 0, 0), (4, 2, 3)), valid_time=T0)
        kb.create_entity("Box", id=f"crate-{depot}", building=depot,
                         shape=qstrr.box((1, 0.5, 1), (2, 1.5, 2)), valid_time=T0)
    kb.assert_relation("crate-north", "DC", "shelf-north", begin=T0)  # it is inside: wrong
    kb.assert_relation("crate-south", "NTPP", "shelf-south", begin=T0)
    at = T0 + datetime.timedelta(seconds=1)
    assert not kb.check_consistency(at=at)
    north = kb.check_consistency(at=at, building="north")
    assert not north and all("crate-north" in c.message for c in north.conflicts), north
    assert kb.check_consistency(at=at, building="south")
    out = Cli(qstrr_bin, qstrrd.address).out("reason", "check", "--building", "south", "--at",
                                              "2026-12-01T08:00:01Z")
    assert out.startswith("consistent"), out
    with pytest.raises(qstrr.QstrrError) as e:
        kb.check_consistency(at=at, building="shelf-north")
    assert e.value.code.name == "INVALID_ARGUMENT"


def test_two_buildings_placed_on_their_site(kb, qstrrd, qstrr_bin):
    """Each depot's frame has its place on the site: 100 m apart, the south one turned a
    quarter; their contents keep the same local coordinates, and only a Building is placed."""
    kb.create_entity("Building", id="north", placement=((0, 0, 0), (1, 0, 0, 0)), valid_time=T0)
    quarter = (2 ** -0.5, 0, 0, 2 ** -0.5)
    kb.create_entity("Building", id="south", placement=((0, -100, 0), quarter), valid_time=T0)
    p = kb.get_entity("south").placement
    assert (p.position.y, p.orientation.w, p.orientation.z) == pytest.approx((-100, *quarter[::3]))
    with pytest.raises(qstrr.QstrrError) as e:
        kb.create_entity("Room", id="bay", building="north", placement=((1, 2, 3), (1, 0, 0, 0)))
    assert e.value.code.name == "INVALID_ARGUMENT" and "only a Building" in str(e.value)
    with pytest.raises(qstrr.QstrrError) as e:
        kb.create_entity("Building", id="east", placement=((0, 0, 0), (2, 0, 0, 0)))
    assert e.value.code.name == "INVALID_ARGUMENT" and "entity.placement" in str(e.value)
    # Moved on the site later: a new version; the old placement is history.
    later = T0 + datetime.timedelta(days=1)
    kb.update_entity("north", placement=((50, 0, 0), (1, 0, 0, 0)), valid_time=later)
    assert kb.get_entity("north").placement.position.x == 50
    assert kb.get_entity("north", at=T0).placement.position.x == 0
    cli = Cli(qstrr_bin, qstrrd.address)
    out = cli.out("entity", "create", "--concept", "Building", "--id", "west", "--placement",
                  "-100,0,0", "--placement-orientation", "0,0,0,1")
    assert "placement" in out and "-100,0,0" in out, out
