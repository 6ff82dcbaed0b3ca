"""`qstrr reason close` and `qstrr reason solve`: RCC-8 constraint networks from files, computed by
the CLI without a server."""

import pytest

from test_cli_geometry import cli  # noqa: F401 - the fixture


def write(tmp_path, text, name="net.txt"):
    path = tmp_path / name
    path.write_text(text)
    return path


REQUIREMENTS = """\
# The planned server room must lie inside the basement, the basement apart from the escape
# route; the camera's range space must overlap the corridor.
server_room basement NTPP TPP
basement escape_route DC
camera.range corridor PO
"""


def test_close_refines_and_lists_the_pairs(cli, tmp_path):  # noqa: F811
    out = cli.out("reason", "close", write(tmp_path, REQUIREMENTS))
    lines = out.splitlines()
    assert lines[0] == "closed"
    assert "server_room basement TPP NTPP" in lines
    assert "server_room escape_route DC" in lines  # inferred
    assert "basement escape_route DC" in lines
    assert "camera.range corridor PO" in lines
    assert not any(l.startswith("server_room camera.range") for l in lines)  # universal


def test_close_reports_the_clash(cli, tmp_path):  # noqa: F811
    text = REQUIREMENTS + "server_room escape_route EC\n"
    lines = cli.out("reason", "close", write(tmp_path, text)).splitlines()
    assert lines[0] == "inconsistent"
    assert len(lines) == 4
    named = " ".join(lines[1:])
    for name in ("server_room", "basement", "escape_route"):
        assert name in named


def test_solve_gives_an_atomic_scenario_that_refines_the_input(cli, tmp_path):  # noqa: F811
    lines = cli.out("reason", "solve", write(tmp_path, REQUIREMENTS)).splitlines()
    assert lines[0] == "consistent"
    pairs = {tuple(l.split()[:2]): l.split()[2:] for l in lines[1:]}
    assert len(pairs) == 5 * 4 // 2
    assert all(len(r) == 1 for r in pairs.values())
    assert pairs[("server_room", "basement")][0] in ("TPP", "NTPP")
    assert pairs[("server_room", "escape_route")] == ["DC"]
    assert pairs[("camera.range", "corridor")] == ["PO"]


def test_solve_decides_consistency(cli, tmp_path):  # noqa: F811
    text = "a b DC\nb c DC\na c EC\na a EQ\n"
    assert cli.out("reason", "solve", write(tmp_path, text)).splitlines()[0] == "consistent"
    assert cli.out("reason", "solve", write(tmp_path, "a a PO\n")) == "inconsistent\n"


def test_relations_are_case_insensitive_and_pairs_intersect(cli, tmp_path):  # noqa: F811
    text = "A B tpp ntpp po\nB A TPPi NTPPi\n"
    out = cli.out("reason", "close", write(tmp_path, text))
    assert out == "closed\nA B TPP NTPP\n"


@pytest.mark.parametrize("text,message", [
    ("a b\n", "net.txt:1: expected 'A B REL [REL ...]'"),
    ("a b DC\nx y ZZ\n", "net.txt:2: unknown relation 'ZZ'"),
    ("# c\n\na,b c DC\n", "net.txt:3: bad name 'a,b'"),
])
def test_bad_lines_name_the_line(cli, tmp_path, text, message):  # noqa: F811
    p = cli.run("reason", "close", write(tmp_path, text), rc=1)
    assert message in p.stderr and p.stdout == ""


def test_missing_file_is_a_usage_error(cli, tmp_path):  # noqa: F811
    p = cli.run("reason", "solve", tmp_path / "nope.txt", rc=2)
    assert "nope.txt" in p.stderr


def test_stdin(cli):  # noqa: F811
    assert cli.out("reason", "close", "-", stdin="a b NTPP\nb c NTPP\n") == (
        "closed\na b NTPP\na c NTPP\nb c NTPP\n")
