#!/usr/bin/env python3
"""The underground garage: a CCTV evaluation with qstrr.

It loads a garage into a running qstrrd (an L-shaped floor plan extruded to 3 m, pillars, a
driving lane, parking spaces and six ceiling cameras whose range spaces are their view frustums),
drives a car along a predefined path at 10 km/h into a parking space, and prints the events
qstrr derived, the coverage of the car by the cameras as a Gantt chart with the blind spots, and
which parts of the garage's floor the cameras see (past the pillars, and at DORI levels).

    PYTHONPATH=build/python /usr/bin/python3 examples/garage/garage.py --server 127.0.0.1:50051

Ids are not reused after a delete, so every run uses a fresh prefix (--prefix to choose it).
"""

import argparse
import datetime as dt
import math
import os
import time

import qstrr

START = dt.datetime(2026, 12, 12, 2, 0, 0, tzinfo=dt.timezone.utc)
SPEED = 10 / 3.6  # 10 km/h in m/s
RATE_HZ = 2  # the tracker's samples per second


def about_z(angle):
    return (math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2))


def camera_orientation(yaw, pitch):
    """A camera looking along yaw (from +x, about z) and pitched down by pitch (radians): the
    frustum looks along its apex frame's +x."""
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    # q = q_yaw * q_pitch (pitch about the camera's own y axis, positive turns +x down).
    return (cy * cp, -sy * sp, cy * sp, sy * cp)


def car_path(car_id):
    """Samples of the car: in through the entrance at the west, along the lane, then a turn into
    parking space P3, at 10 km/h; the orientation follows each leg's heading."""
    waypoints = [(-6.0, 12.0), (27.0, 12.0), (30.0, 15.0), (30.0, 19.0)]
    samples, t = [], 0.0
    for (x0, y0), (x1, y1) in zip(waypoints, waypoints[1:]):
        length = math.hypot(x1 - x0, y1 - y0)
        heading = math.atan2(y1 - y0, x1 - x0)
        steps = max(1, round(length / SPEED * RATE_HZ))
        for i in range(steps):
            f = i / steps
            samples.append(qstrr.PoseSample(
                car_id, START + dt.timedelta(seconds=t + f * length / SPEED),
                (x0 + f * (x1 - x0), y0 + f * (y1 - y0), 0.0), about_z(heading)))
        t += length / SPEED
    samples.append(qstrr.PoseSample(car_id, START + dt.timedelta(seconds=t),
                                    (waypoints[-1][0], waypoints[-1][1], 0.0),
                                    about_z(math.pi / 2)))
    return samples, t


def load(kb, p):
    earlier = START - dt.timedelta(days=1)

    def make(concept, name, shape, label=""):
        return kb.create_entity(concept, id=f"{p}-{name}", label=label, shape=shape,
                                valid_time=earlier)

    # An L: the main hall 40 x 24 m, and a ramp area at its north-east corner.
    make("Garage", "garage", qstrr.extruded_polygon(
        [[(0, 0), (40, 0), (40, 30), (32, 30), (32, 24), (0, 24)]], 0.0, 3.0), "Level -1")
    for i, (x, y) in enumerate((x, y) for x in (10, 20, 30) for y in (7, 17)):
        make("Pillar", f"pillar-{i + 1}", qstrr.box((x - 0.3, y - 0.3, 0), (x + 0.3, y + 0.3, 3)))
    make("Lane", "lane", qstrr.box((-6, 10, 0), (40, 14, 2.2)), "driving lane")
    for i, x in enumerate((22.5, 25.5, 28.5, 31.5)):
        make("ParkingSpace", f"P{i + 1}", qstrr.box((x, 15.5, 0), (x + 2.5, 20.5, 2)), f"P{i + 1}")
    # Five cameras under the ceiling along the lane, 70 x 45 degree fields of view, 7 m range,
    # pitched down by 40 degrees; between the first two the lane is not covered. A sixth watches
    # the north parking row from its wall, pillar-4 in its view. Their sensors: 1280 x 720.
    cameras = [("cam-1", (1, 12), 0.0, 40, 7), ("cam-2", (14, 9), 0.4, 40, 7),
               ("cam-3", (24, 14.5), -0.4, 40, 7), ("cam-4", (34, 10), 2.6, 40, 7),
               ("cam-5", (37, 22), -2.0, 40, 7), ("cam-6", (20, 23), -math.pi / 2, 35, 8)]
    views = []
    for name, (x, y), yaw, pitch, far in cameras:
        make("Camera", name, qstrr.box((x - 0.1, y - 0.1, 2.8), (x + 0.1, y + 0.1, 3.0)))
        view = make("CameraRangeSpace", f"{name}-view", qstrr.frustum(
            math.radians(70), math.radians(45), 0.3, far, apex=(x, y, 2.8),
            orientation=camera_orientation(yaw, math.radians(pitch)), pixels=(1280, 720)))
        views.append(view.id)
    return views


def gantt(coverage, begin, end, width=60):
    length = (end - begin).total_seconds()
    rows = [(name, spans) for name, spans in coverage.visible.items()]
    rows.append(("blind", coverage.blind))
    name_width = max(len(n) for n, _ in rows)
    lines = []
    for name, spans in rows:
        cells = []
        for c in range(width):
            t = (c + 0.5) * length / width
            on = any((b - begin).total_seconds() <= t < (e - begin).total_seconds()
                     for b, e in spans)
            cells.append("\u2588" if on else "\u00b7")
        total = sum((e - b).total_seconds() for b, e in spans)
        lines.append(f"{name:<{name_width}} |{''.join(cells)}| {total:6.1f} s")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default=os.environ.get("QSTRR_SERVER") or qstrr.DEFAULT_ADDRESS,
                        help="HOST:PORT (default: $QSTRR_SERVER, else %(default)s)")
    parser.add_argument("--prefix", default=f"g{time.time_ns() // 1000 % 10**9}")
    args = parser.parse_args()
    p = args.prefix
    with qstrr.Client(args.server) as kb:
        views = load(kb, p)
        car = kb.create_entity("Car", id=f"{p}-car", label="a visitor's car",
                               shape=qstrr.box((-2.25, -0.9, 0), (2.25, 0.9, 1.5)),
                               valid_time=START - dt.timedelta(days=1))
        samples, seconds = car_path(car.id)
        kb.append_poses(samples)
        end = START + dt.timedelta(seconds=seconds + 1)
        print(f"the car drove {len(samples)} samples over {seconds:.1f} s at 10 km/h\n")
        print("events:")
        for e in kb.events(entity=car.id, begin=START, end=end):
            if not (e.subject.startswith(f"{p}-") and e.object.startswith(f"{p}-")):
                continue  # another run's garage on the same server: not this evaluation's
            t = (e.time - START).total_seconds()
            print(f"  {t:6.2f} s  {e.type:<14} {e.subject[len(p) + 1:]} -> {e.object[len(p) + 1:]}")
        # Blind spots only while the car is in the garage (not on the ramp before it); each
        # camera sees past the pillars only (occlusion: on this lane none hides the car).
        coverage = kb.coverage(car.id, START, end, range_spaces=views, area=f"{p}-garage",
                               occlusion=True)
        named = qstrr.Coverage({k[len(p) + 1:]: v for k, v in coverage.visible.items()},
                               coverage.blind)
        print(f"\ncoverage of the car by the cameras, 0 to {seconds + 1:.1f} s:")
        print(gantt(named, START, end))
        print("\nblind spots:")
        for b, e in coverage.blind:
            print(f"  {(b - START).total_seconds():6.2f} s .. {(e - START).total_seconds():6.2f} s")
        # The designer's question: which parts of the floor does no camera see, at a person's
        # torso (1.0 m), past the pillars; and where could a face be recognised or identified.
        print("\nfloor of the garage at 1.0 m seen by the cameras:")
        print(f"  {'':<16} {'seen m2':>9} {'share':>7} {'blind m2':>9} {'by 2+ m2':>9}")
        for level in (None, "recognition", "identification"):
            floor = kb.floor_coverage(f"{p}-garage", height=1.0, level=level, range_spaces=views,
                                      valid_time=end)
            print(f"  {level or 'whole frusta':<16} {floor.seen_area:9.2f} "
                  f"{100 * floor.seen_fraction:6.1f}% {floor.blind_area:9.2f} "
                  f"{floor.redundant_area:9.2f}")
        floor = kb.floor_coverage(f"{p}-garage", range_spaces=views, valid_time=end)
        through = kb.floor_coverage(f"{p}-garage", range_spaces=views, valid_time=end,
                                    occlusion=False)
        hidden = {c.range_space: t.area - c.area for c, t in zip(floor.cameras, through.cameras)}
        print("  hidden by the pillars: " + ", ".join(
            f"{k[len(p) + 1:]} {v:.2f} m2" for k, v in hidden.items() if v > 0.005))


if __name__ == "__main__":
    main()
