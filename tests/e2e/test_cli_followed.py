"""Bugs found by following the docs as a new user (issue 13, part 8), each with the test that
would have caught it."""

import pytest

from test_cli import Cli
from test_docs import write_cloud, write_mesh


@pytest.fixture
def cli(qstrrd, qstrr_bin):
    return Cli(qstrr_bin, qstrrd.address)


def test_health_of_one_service(cli):
    # It answered NOT_FOUND for every name: the services were not registered with the health
    # service.
    assert cli.out("health", "--service", "qstrr.v1.EntityService") == "SERVING\n"
    assert cli.out("health", "--service", "qstrr.v1.IngestService") == "SERVING\n"
    p = cli.run("health", "--service", "qstrr.v1.NoSuchService", rc=1)
    assert p.stdout == "SERVICE_UNKNOWN\n", p.stdout + p.stderr


def test_a_new_mass_rescales_the_inertia(cli):
    # `entity update --mass` kept the inertia of the old mass.
    cli.out("entity", "create", "--concept", "Chair", "--id", "c", "--box", "0,0,0,1,2,3",
            "--mass", "6")
    before = cli.json("entity", "get", "c")["attributes"]["inertia"]
    assert before[0] == pytest.approx(6 * (4 + 9) / 12)
    after = cli.json("entity", "update", "c", "--mass", "12")["attributes"]
    assert after["mass"] == 12
    assert after["inertia"] == pytest.approx([2 * v for v in before])
    # An inertia given with the mass is kept as given.
    given = cli.json("entity", "update", "c", "--mass", "1",
                     "--inertia", "1,0,0,0,1,0,0,0,1")["attributes"]
    assert given["inertia"] == [1, 0, 0, 0, 1, 0, 0, 0, 1]


@pytest.mark.parametrize("ext", ["off", "ply", "obj"])
def test_entity_create_reads_every_mesh_format(cli, tmp_path, ext):
    # `entity create --mesh` read only ASCII OFF, while `shape check` read PLY and OBJ too.
    path = tmp_path / f"crate.{ext}"
    write_mesh(path, (0, 0, 0), (1, 2, 3))
    e = cli.json("entity", "create", "--concept", "Box", "--id", f"crate-{ext}", "--mesh",
                 str(path))
    assert len(e["shape"]["mesh"]["indices"]) == 36
    broken = tmp_path / f"broken.{ext}"
    broken.write_text("f 1 2 3\n")  # no such vertex in OBJ, no header in OFF and PLY
    assert f"broken.{ext}" in cli.error("entity", "create", "--concept", "Box", "--mesh",
                                        str(broken), rc=2)


def test_map_diff_into_a_missing_folder(cli, tmp_path):
    # It printed its results, then failed with exit 2 ("nothing sent"): the folder was missing.
    floor = [(x * 0.1, y * 0.1, 0.0) for x in range(30) for y in range(30)]
    crate = [(1 + x * 0.04, 1 + y * 0.04, 0.04 + z * 0.04)
             for x in range(6) for y in range(6) for z in range(6)]
    write_cloud(tmp_path / "reference.ply", floor)
    write_cloud(tmp_path / "scan.ply", floor + crate)
    ids = []
    for name in ("reference", "scan"):
        out = cli.out("map", "upload", str(tmp_path / f"{name}.ply"), "--worker", "w",
                      "--robot", "r", "--frame", "map")
        ids.append(out.split()[1].rstrip(":"))
    out_dir = tmp_path / "changes" / "today"
    out = cli.out("map", "diff", ids[1], "--reference", ids[0], "--out-dir", str(out_dir))
    assert "appeared 0" in out and (out_dir / "appeared-0.ply").exists(), out
    # A folder that cannot be made is a usage error before anything is sent.
    (tmp_path / "file").write_text("")
    err = cli.error("map", "diff", ids[1], "--reference", ids[0], "--out-dir",
                    str(tmp_path / "file" / "x"), rc=2)
    assert "--out-dir" in err, err
