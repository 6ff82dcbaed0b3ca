"""A full disk: qstrrd keeps its database on a small tmpfs that the test mounts, and clients
write maps and entities until the file system is full. A write that does not fit fails with
RESOURCE_EXHAUSTED naming the file and "No space left on device"; everything acknowledged is
still there, also after qstrrd is restarted on the full file system; once the file system is
made larger the same qstrrd takes writes again, and a restart finds them all.

Mounting needs root (CAP_SYS_ADMIN): without it the test is skipped, and says so.
"""

import datetime
import os
import subprocess

import pytest

import qstrr

T0 = datetime.datetime(2026, 12, 12, 6, 0, 0)
MAP_POINTS = 40_000  # 480 KB of points a map


@pytest.fixture
def small_fs(tmp_path):
    """A 4 MiB tmpfs, unmounted at the end (after the servers of qstrrd_factory stopped: the
    test asks for this fixture first)."""
    if os.geteuid() != 0:
        pytest.skip("filling a real file system needs a tmpfs mounted by root; "
                    "run as root (the FaultEnv unit tests cover a full disk without it)")
    mount_point = tmp_path / "small-fs"
    mount_point.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m,mode=0755", "tmpfs",
                           str(mount_point)], capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs (needs CAP_SYS_ADMIN): {done.stderr.strip()}")
    try:
        yield mount_point
    finally:
        if subprocess.run(["umount", str(mount_point)], capture_output=True).returncode != 0:
            subprocess.run(["umount", "-l", str(mount_point)], capture_output=True)


def cloud(k):
    return [(k + i * 0.001, (i % 97) * 0.01, (i % 13) * 0.1) for i in range(MAP_POINTS)]


def assert_disk_full(error, fs):
    assert error.code.name == "RESOURCE_EXHAUSTED", error
    assert "No space left on device" in error.message, error
    assert str(fs) in error.message, "the message names the file: " + error.message


def assert_all_there(kb, entity_ids, map_ids):
    assert sorted(e.id for e in kb.list_entities()) == sorted(entity_ids)
    assert [m.id for m in kb.maps()] == map_ids
    for k, map_id in enumerate(map_ids):
        points = kb.map_points(map_id)
        assert len(points) == MAP_POINTS
        assert points[0] == pytest.approx(cloud(k)[0]) and points[-1] == pytest.approx(
            cloud(k)[-1])


def test_a_full_disk_refuses_writes_and_keeps_what_was_acknowledged(small_fs, qstrrd_factory):
    server = qstrrd_factory(db_path=small_fs / "qstrr.db")
    entity_ids, map_ids = [], []
    with qstrr.Client(server.address) as kb:
        session = kb.register_worker("worker-1", "robot-1", "map")
        # Maps until the points file does not fit.
        for k in range(100):
            try:
                map_ids.append(kb.upload_map(session, f"scan-{k}", cloud(k), T0).id)
            except qstrr.QstrrError as e:
                assert_disk_full(e, small_fs)
                break
        else:
            pytest.fail("4 MiB took 100 maps")
        assert map_ids, "not even one map fitted"
        # Then entities until the database does not fit.
        for k in range(5000):
            try:
                entity_ids.append(kb.create_entity(
                    "Chair", id=f"chair-{k}", label="x" * 200,
                    shape=qstrr.box((k, 0, 0), (k + 0.5, 0.5, 1))).id)
            except qstrr.QstrrError as e:
                assert_disk_full(e, small_fs)
                break
        else:
            pytest.fail("4 MiB took 5000 entities")
        # The map that did not fit left no bytes behind to take the entities' space.
        assert entity_ids, "no entity fitted after the map that did not"
        # Reads go on.
        assert_all_there(kb, entity_ids, map_ids)

    # A restart on the full file system: it opens, everything is there, writes still fail.
    assert server.restart() is not None
    with qstrr.Client(server.address) as kb:
        assert_all_there(kb, entity_ids, map_ids)
        with pytest.raises(qstrr.QstrrError) as refused:
            kb.upload_map(kb.register_worker("worker-1", "robot-1", "map"), "late", cloud(99), T0)
        assert_disk_full(refused.value, small_fs)

        # Space freed: the same qstrrd takes writes again.
        subprocess.run(["mount", "-o", "remount,size=16m", str(small_fs)], check=True)
        session = kb.register_worker("worker-1", "robot-1", "map")
        map_ids.append(kb.upload_map(session, "after", cloud(len(map_ids)), T0).id)
        entity_ids.append(kb.create_entity("Chair", id="chair-after",
                                           shape=qstrr.box((0, 0, 0), (1, 1, 1))).id)
        assert_all_there(kb, entity_ids, map_ids)

    server.restart()
    with qstrr.Client(server.address) as kb:
        assert_all_there(kb, entity_ids, map_ids)
