"""`qstrr reason check|infer|inferred|related` against a real qstrrd (the ReasoningService)."""

import pytest

from test_cli import Cli, cli, offline, table  # noqa: F401 - fixtures


PAST = "2020-01-01T00:00:00Z"  # the entities exist from then, the assertions begin then


@pytest.fixture
def design(cli):  # noqa: F811
    def create(*flags):
        cli.out("entity", "create", *flags, "--valid-time", PAST)

    create("--concept", "Storey", "--id", "basement", "--box", "0,0,-4,20,20,0")
    create("--concept", "Corridor", "--id", "escape", "--box", "20,0,-4,22,20,0")
    create("--concept", "Room", "--id", "server-room")
    create("--concept", "Chair", "--id", "chair-1", "--box", "2,2,-3,3,3,-2")
    cli.out("relation", "assert", "server-room", "NTPP", "basement", "--from", PAST, "--id", "r1")
    return cli


def test_check_infer_inferred_related(design):
    cli = design
    assert cli.out("reason", "check").startswith("consistent (2 entities, 1 topological assertions, 0 measured")
    assert cli.out("reason", "infer", "server-room", "escape").splitlines()[0] == (
        "server-room DC escape (inferred; holds: DC, DR)")
    doc = cli.json("reason", "infer", "basement", "escape")
    assert doc["relation"]["relations"] == ["EC"] and doc["relation"]["basis"] == "MEASURED"
    rows = table(cli.out("reason", "inferred", "server-room"))
    assert rows[0] == ["SUBJECT", "RELATIONS", "OBJECT", "HOLDS", "BASIS", "ASSERTIONS"]
    assert ["server-room", "NTPP", "basement", "NTPP,PP,P,O,C", "asserted", "r1"] in rows
    rows = table(cli.out("reason", "related", "basement", "P", "--concept", "Furniture"))
    assert [r[0] for r in rows[1:]] == ["chair-1"]
    rows = table(cli.out("reason", "related", "basement", "PP", "--concept", "Room"))
    assert [r[0] for r in rows[1:]] == ["server-room"]


def test_a_conflict_is_printed(design):
    cli = design
    cli.out("relation", "assert", "server-room", "EC", "escape", "--from", PAST, "--id", "r2")
    out = cli.out("reason", "check").splitlines()
    assert out[0].startswith("inconsistent")
    assert out[1] == ("conflict: assertion 'r2' (server-room EC escape) cannot hold with assertion "
                      "'r1' (server-room NTPP basement), the measured relation basement EC escape")
    err = cli.error("reason", "infer", "server-room", "escape")
    assert "FAILED_PRECONDITION" in err and "'r2'" in err


def test_usage_and_server_errors(design, offline):  # noqa: F811
    assert "--tolerance" in offline.error("reason", "check", "--tolerance", "abc", rc=2)
    assert "missing RELATION" in offline.error("reason", "related", "x", rc=2)
    err = design.error("reason", "related", "basement", "nearby")
    assert "INVALID_ARGUMENT" in err and "'nearby'" in err
