"""Change detection on real LiDAR scans: the point sets Debian's libcgal-demo ships
(data/points_3/b9_training.ply, an airborne scan of a city block, and building.ply, a building's
walls). Copies of them get objects put in and taken out; `qstrr map diff` must find exactly
those, where they are."""

import math
import struct
import tarfile

import pytest

DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"  # from libcgal-demo (scripts/install-deps)


def read_ply(path):
    """The x, y, z of a PLY file (ASCII or binary little-endian; the properties of these two)."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    count = next(int(line.split()[2]) for line in header if line.startswith("element vertex"))
    props = [line.split()[1:] for line in header if line.startswith("property")]
    if "format ascii 1.0" in header:
        lines = data[end:].decode().splitlines()[:count]
        return [tuple(float(v) for v in line.split()[:3]) for line in lines]
    codes = {"double": "d", "float": "f", "uchar": "B", "int": "i"}
    record = struct.Struct("<" + "".join(codes[t] for t, _ in props))
    return [record.unpack_from(data, end + i * record.size)[:3] for i in range(count)]


def write_xyz(path, points):
    path.write_text("".join(f"{x:.4f} {y:.4f} {z:.4f}\n" for x, y, z in points))


def cube(corner, side, step=0.05):
    """The surface of a cube, sampled every `step`."""
    n = int(round(side / step))
    out = set()
    for a in range(n + 1):
        for b in range(n + 1):
            u, v = a * step, b * step
            for p in ((u, v, 0), (u, v, side), (0, u, v), (side, u, v), (u, 0, v), (u, side, v)):
                out.add(tuple(round(c + d, 4) for c, d in zip(corner, p)))
    return sorted(out)


@pytest.fixture(scope="module")
def scans(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cgal")
    with tarfile.open(DATA) as archive:
        for name in ("b9_training.ply", "building.ply"):
            member = archive.getmember(f"data/points_3/{name}")
            (folder / name).write_bytes(archive.extractfile(member).read())
    return folder


def box_of(points):
    return [min(p[k] for p in points) for k in range(3)], [max(p[k] for p in points) for k in range(3)]


# The airborne scan is sparse (about 0.7 m between points): a larger region, looser clusters.
@pytest.mark.parametrize("name, radius, cut, cluster", [("b9_training.ply", 0.3, 5.0, 2.0),
                                                         ("building.ply", 0.05, 1.5, 0.3)])
def test_exactly_the_changes_are_found(qstrrd, qstrr_bin, scans, tmp_path, name, radius, cut,
                                       cluster):
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    original = read_ply(scans / name)
    lo, hi = box_of(original)
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]
    # Taken away from the reference (so the scan has it): the points within `cut` of a point
    # of the scan near its middle; those of them farther than `radius` from every point left
    # are the ones to find. Put into the scan: a 0.6 m crate above the scene.
    anchor = min(original, key=lambda p: sum((a - b) ** 2 for a, b in zip(p, centre)))
    removed = [p for p in original if math.dist(p, anchor) < cut]
    reference = [p for p in original if math.dist(p, anchor) >= cut]
    shell = [p for p in reference if math.dist(p, anchor) < cut + radius]
    removed = [p for p in removed if all(math.dist(p, q) > radius for q in shell)]
    crate = cube((lo[0] + 2, lo[1] + 2, hi[2] + 1), 0.6)
    scan = original + crate
    write_xyz(tmp_path / "reference.xyz", reference)
    write_xyz(tmp_path / "scan.xyz", scan)
    ids = {}
    for which in ("reference", "scan"):
        out = cli.out("map", "upload", str(tmp_path / f"{which}.xyz"), "--worker", "mapper-1",
                      "--robot", "robot-1", "--frame", "map", "--chunk-points", "40000")
        ids[which] = out.split()[1].rstrip(":")
    doc = cli.json("map", "diff", ids["scan"], "--reference", ids["reference"], "--radius",
                   str(radius), "--cluster-radius", str(cluster), "--min-points", "1",
                   "--out-dir", str(tmp_path))
    # Exactly those points, in clusters inside the crate or the region cut out (a region of a
    # building's walls may fall apart into pieces of wall).
    found = doc["appeared"]
    assert sum(int(c["pointCount"]) for c in found) == len(crate) + len(removed)
    tolerance = 0.1 if name == "b9_training.ply" else 0.01  # float32 of the coordinates
    crate_lo, crate_hi = box_of(crate)
    cut_lo, cut_hi = [a - cut for a in anchor], [a + cut for a in anchor]

    def inside(c, lo_e, hi_e):
        return all(lo_e[k] - tolerance <= c["min"].get(a, 0.0) and
                   c["max"].get(a, 0.0) <= hi_e[k] + tolerance for k, a in enumerate("xyz"))

    in_crate = [c for c in found if inside(c, crate_lo, crate_hi)]
    in_cut = [c for c in found if inside(c, cut_lo, cut_hi)]
    assert len(in_crate) == 1 and int(in_crate[0]["pointCount"]) == len(crate)
    assert len(in_crate) + len(in_cut) == len(found)
    assert [in_crate[0]["min"].get(a, 0.0) for a in "xyz"] == pytest.approx(crate_lo, abs=tolerance)
    assert len(in_crate[0]["hull"]) >= 8
    assert (tmp_path / "appeared-0.ply").exists()
    # And the other way round: what the reference has and the scan lacks.
    doc = cli.json("map", "diff", ids["reference"], "--reference", ids["scan"], "--radius",
                   str(radius), "--cluster-radius", str(cluster), "--min-points", "1",
                   "--missing", "--coverage-radius", "10")
    assert doc.get("appeared", []) == []
    assert sum(int(c["pointCount"]) for c in doc["disappeared"]) == len(crate) + len(removed)


def test_bad_change_requests(qstrrd, qstrr_bin, tmp_path):
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    write_xyz(tmp_path / "a.xyz", cube((0, 0, 0), 1.0))
    out = cli.out("map", "upload", str(tmp_path / "a.xyz"), "--worker", "w", "--robot", "r",
                  "--frame", "map")
    a = out.split()[1].rstrip(":")
    write_xyz(tmp_path / "b.xyz", cube((0, 0, 0), 1.0))
    out = cli.out("map", "upload", str(tmp_path / "b.xyz"), "--worker", "w2", "--robot", "r",
                  "--frame", "odom", "--upload-id", "b")
    b = out.split()[1].rstrip(":")
    err = cli.error("map", "diff", b, "--reference", a)
    assert "FAILED_PRECONDITION" in err and "align" in err
    err = cli.error("map", "diff", a, "--reference", a, "--radius", "-1")
    assert "INVALID_ARGUMENT" in err and "radius" in err
    err = cli.error("map", "diff", a, "--area", "nowhere")
    assert "NOT_FOUND" in err
    err = cli.error("map", "diff", "map-nope", "--reference", a)
    assert "NOT_FOUND" in err and "map-nope" in err


def test_the_walls_of_a_real_building(qstrrd, qstrr_bin, scans):
    # building.ply: a building's facades and roofs, with normals; the sensor on the ground
    # beside it, so its roofs are above it (labelled ceilings) and its facades walls.
    from test_cli import Cli

    cli = Cli(qstrr_bin, qstrrd.address)
    out = cli.out("map", "upload", str(scans / "building.ply"), "--worker", "mapper-1", "--robot",
                  "robot-1", "--frame", "map", "--sensor-position", "0,0,-10")
    map_id = out.split()[1].rstrip(":")
    doc = cli.json("map", "segment", map_id)
    kinds = [s["conceptName"] for s in doc["segments"]]
    assert kinds.count("Wall") >= 4 and doc["planes"] >= len(kinds), kinds
    walls = [s for s in doc["segments"] if s["conceptName"] == "Wall"]
    assert all(abs(s["normal"].get("z", 0.0)) < 0.2 for s in walls)
