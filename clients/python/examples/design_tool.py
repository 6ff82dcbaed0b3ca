#!/usr/bin/env python3
"""What a spatial design tool's script does with qstrr.

It furnishes a room with a CCTV camera, asserts that the camera's range space lies inside the
room, streams the poses of a robot driving through the room, and reads back the robot's pose at a
time between two samples and what the knowledge base believed before a correction.

    PYTHONPATH=build/python /usr/bin/python3 clients/python/examples/design_tool.py \
        --server 127.0.0.1:50051

Ids are not reused after a delete, so every run uses a fresh prefix (--prefix to choose it).
"""

import argparse
import datetime as dt
import math
import os
import time

import qstrr

UTC = dt.timezone.utc


def robot_path(robot_id, start, seconds=6.0, rate_hz=10, batch_size=10):
    """Batches of pose samples of a robot driving along y = 3 m from x = 1 m to x = 7 m."""
    n = int(seconds * rate_hz)
    batch = []
    for i in range(n + 1):
        s = i / rate_hz
        x = 1.0 + 6.0 * i / n
        yaw = 0.1 * math.sin(s)  # a little weaving, as a quaternion about z
        batch.append(qstrr.PoseSample(robot_id, start + dt.timedelta(seconds=s), (x, 3.0, 0.0),
                                      (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)),
                                      frame="map"))
        if len(batch) == batch_size:
            yield batch
            batch = []
    if batch:
        yield batch


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default=os.environ.get("QSTRR_SERVER") or qstrr.DEFAULT_ADDRESS)
    parser.add_argument("--prefix", default=f"demo{time.time_ns() // 1000}")
    args = parser.parse_args()
    p = args.prefix
    t0 = dt.datetime(2025, 3, 1, 9, 0, tzinfo=UTC)  # when the design holds in the world

    with qstrr.Client(args.server) as kb:
        print("server:", kb.health())

        # The room: an 8 m x 6 m floor plan extruded to 3 m.
        room = kb.create_entity(
            "Room", id=f"{p}-room", label="Lab 1.23", valid_time=t0,
            shape=qstrr.extruded_polygon([[(0, 0), (8, 0), (8, 6), (0, 6)]], 0.0, 3.0))

        # A camera high on the west wall, looking east (+x), and its range space: a frustum in
        # the camera's frame, attached to it so that it moves with the camera.
        cam = kb.create_entity("Camera", id=f"{p}-cam", label="CCTV west", valid_time=t0,
                               shape=qstrr.box((-0.1, -0.1, -0.1), (0.1, 0.1, 0.1)),
                               mass=0.8, material="aluminium")
        view = kb.create_entity(
            "CameraRangeSpace", id=f"{p}-cam-view", label="CCTV west view", valid_time=t0,
            shape=qstrr.frustum(math.radians(60), math.radians(45), near=0.2, far=4.0))
        # Attached rigidly (origins locked), its frame the camera's (the identity offset); the
        # orientations are locked too, a fact of the semantic model.
        kb.attach(view.id, cam.id, begin=t0, offset=qstrr.pose(), source="design_tool.py")
        kb.assert_relation(view.id, "orientations_locked", cam.id, begin=t0,
                           source="design_tool.py")
        kb.append_poses([qstrr.PoseSample(cam.id, t0, (0.3, 3.0, 2.5), frame="map")])

        # The designer's claim: the camera sees only the inside of the room.
        inside = kb.assert_relation(view.id, "NTPP", room.id, begin=t0, source="design_tool.py")
        print(f"asserted {inside.subject} {inside.relation} {inside.object} from {inside.begin}")
        parts = [r.relation for r in kb.relations(entity=room.id, relation="P")]
        print("parts of the room (P and its specialisations):", parts)

        # The claim checked against the geometry: the frustum reaches 4 m and opens 45 degrees
        # vertically, so it pokes through the 3 m ceiling.
        measured = kb.infer_relation(view.id, room.id, at=t0)
        print(f"measured: {view.id} {measured.relation} {room.id} ({measured.basis})")
        for conflict in kb.check_consistency(at=t0).conflicts:
            print("conflict:", conflict.message)

        # A robot drives through: its poses streamed in batches, each acknowledged once durable.
        robot = kb.create_entity("Robot", id=f"{p}-robot", label="mapper 1", valid_time=t0,
                                 shape=qstrr.oriented_box((0, 0, 0.4), (0.35, 0.25, 0.4)),
                                 mass=45.0)
        start = t0 + dt.timedelta(minutes=5)
        acks = list(kb.stream_poses(robot_path(robot.id, start)))
        print(f"streamed {sum(a.accepted for a in acks)} poses of {robot.id} "
              f"in {len(acks)} batches")

        # The pose between two samples is interpolated (linear position, slerp orientation).
        t = start + dt.timedelta(seconds=2.25)
        pose = kb.pose_at(robot.id, t)
        print(f"robot at {t:%H:%M:%S.%f}: x={pose.position[0]:.3f} "
              f"(interpolated: {pose.interpolated})")

        # A correction: the localisation was 0.2 m off at that sample. The knowledge base keeps
        # both; an "as of" read shows what it believed before the correction, here as of the
        # record time of the last streamed batch (the server's clock, not ours).
        before = acks[-1].record_time
        sample_t = start + dt.timedelta(seconds=2.2)
        old = kb.pose_at(robot.id, sample_t)
        kb.append_poses([qstrr.PoseSample(robot.id, sample_t,
                                          (old.position[0], 3.2, 0.0), old.orientation)],
                        correction=True)
        now_believed = kb.pose_at(robot.id, sample_t)
        then_believed = kb.pose_at(robot.id, sample_t, as_of=before)
        print(f"y at {sample_t:%H:%M:%S.%f}: now {now_believed.position[1]:.2f}, "
              f"as of {before.isoformat_ns()}: {then_believed.position[1]:.2f}")

        # The same for an entity: rename the room, then read it as of before the rename.
        before = kb.get_entity(room.id).record_time
        kb.update_entity(room.id, label="Robotics lab")
        print("room now:", kb.get_entity(room.id).label,
              "| as of before the rename:", kb.get_entity(room.id, as_of=before).label)


if __name__ == "__main__":
    main()
