"""Issue 10 problems 8, 9 and 12: files that gave tracebacks, TOML that did not round-trip, lax types."""

import math
import tomllib

import numpy as np
import pytest

from conftest import earth, write_case
from wingbeat.bem import polygon_from_csv
from wingbeat.errors import InputError
from wingbeat.io.tables import read_header_csv
from wingbeat.kinematics import SampledKinematics
from wingbeat.motion import PlanarMotion

SINE = "phase,alpha_deg,beta_deg\n" + "".join(
    f"{i / 20},{80 * math.sin(2 * math.pi * i / 20):.6f},{90 + 45 * math.cos(2 * math.pi * i / 20):.6f}\n"
    for i in range(20)
)


def _edit_cell(row: int, col: int, value: str) -> bytes:
    lines = SINE.splitlines()
    cells = lines[row].split(",")
    cells[col] = value
    lines[row] = ",".join(cells)
    return ("\n".join(lines) + "\n").encode()


def _sampled(tmp_path, content: bytes):
    (tmp_path / "wb.csv").write_bytes(content)
    return write_case(
        tmp_path / "s.toml", earth(kinematics={"type": "sampled", "frequency_hz": 167.3, "file": "wb.csv"})
    )


@pytest.mark.parametrize(
    "label,content,fragment",
    [
        ("empty", b"", "empty"),
        ("header only", b"phase,alpha_deg,beta_deg\n", "0 data row"),
        ("one row", b"phase,alpha_deg,beta_deg\n0,0,90\n", "1 data row"),
        ("latin-1", SINE.replace("phase", "phas\xe9").encode("latin-1"), "not UTF-8"),
        ("binary", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "binary"),
        ("ragged", b"phase,alpha_deg,beta_deg\n0,0\n0.25,1,90\n0.5,0,90\n0.75,1,90\n", "has 2 values"),
        ("overflow", _edit_cell(5, 1, "1e400"), "NaN or infinity"),
        ("huge angle", _edit_cell(5, 2, "1e300"), "+-360 deg"),
        ("repeated column", b"phase,phase,beta_deg\n0,0,90\n", "repeated column"),
    ],
)
def test_problem8_sampled_csv_is_a_clean_error(cli, tmp_path, label, content, fragment):
    path = _sampled(tmp_path, content)
    for cmd in (("case", "check", path), ("run", path, "--out", tmp_path / "o")):
        cli.refused(*cmd, field="wb.csv", fragment=fragment)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    "what,content,fragment",
    [
        ("motion", b"", "empty"),
        ("motion", b"t,x,y,theta\n", "0 data row"),
        ("motion", b"t,x,y,theta\n0,0,0,0\n", "1 data row"),
        ("polygon", b"", "empty"),
        ("polygon", b"x,y\n", "0 data row"),
        ("polygon", b"x,y\n0,0\n", "nodes"),
        ("polygon", b"\xff\xfe\x00x", "binary"),
    ],
)
def test_problem8_empty_and_short_motion_and_polygon_files(tmp_path, what, content, fragment):
    path = tmp_path / f"{what}.csv"
    path.write_bytes(content)
    read = PlanarMotion.from_csv if what == "motion" else polygon_from_csv
    with pytest.raises(InputError, match=fragment) as exc:
        read(path)
    assert str(path) in str(exc.value) or exc.value.field.startswith(str(path))


def test_problem8_motion_times_scaled_by_1e300_refused_before_any_file(cli, tmp_path):
    t = np.linspace(0, 0.01, 40)
    rows = "".join(
        f"{ti * 1e300:.6g},{0.001 * math.sin(600 * ti):.6g},0,{0.5 * math.cos(600 * ti):.6g}\n" for ti in t
    )
    (tmp_path / "m.csv").write_text("t,x,y,theta\n" + rows)
    with pytest.raises(InputError, match=r"times must stay within"):
        PlanarMotion.from_csv(tmp_path / "m.csv")
    cli.refused(
        "section",
        "--motion",
        tmp_path / "m.csv",
        "--out",
        tmp_path / "o",
        field="m.csv:t",
        fragment="1e+06 s",
    )
    assert not (tmp_path / "o").exists()


def test_problem8_deeply_nested_toml(cli, tmp_path):
    path = tmp_path / "deep.toml"
    path.write_text("a = " + "[" * 100000 + "]" * 100000 + "\n")
    cli.refused("case", "check", path, field="deep.toml", fragment="malformed TOML")
    path.write_text("x = 1\n" + "[" + ".".join(["a"] * 3000) + "]\n")
    res = cli("case", "check", path)
    assert res.exit_code == 2 and len(res.stderr.strip().splitlines()) == 1


def test_read_header_csv_skips_comments_bom_and_blank_lines(tmp_path):
    path = tmp_path / "t.csv"
    path.write_bytes("\ufeff# a comment\n t , x \n\n1,2\n# another\n3,4\n".encode())
    data = read_header_csv(path, "test", min_rows=2)
    assert data.dtype.names == ("t", "x") and data["x"].tolist() == [2.0, 4.0]
    with pytest.raises(InputError, match="folder"):
        read_header_csv(tmp_path, "test")


@pytest.mark.parametrize(
    "name", ["two\nlines", 'quote " and \\ backslash', "tab\there", "unicode ä ✈", "nul\x00"]
)
def test_problem9_any_name_or_description_gives_valid_toml(cli, case_file, tmp_path, name):
    path = case_file(name=name, description=name + "\n[environment]\ngravity_m_s2 = 1e9")
    res = cli("case", "show", path)
    assert res.exit_code == 0, res.output
    shown = tomllib.loads(res.stdout)
    assert shown["name"] == name and shown["environment"]["gravity_m_s2"] == 9.81
    again = tmp_path / "again.toml"
    again.write_text(res.stdout)
    assert cli("case", "show", again).stdout == res.stdout  # a fixed point
    out = tmp_path / "o"
    assert (
        cli("run", again, "--model", "quasi-steady", "--no-plots", "--cycles", "1", "--out", out).exit_code
        == 0
    )
    assert tomllib.loads((out / "case.toml").read_text())["description"].startswith(name)


@pytest.mark.parametrize(
    "sections,field",
    [
        ({"numerics": {"cycles": True}}, "numerics.cycles"),
        ({"numerics": {"steps_per_cycle": 100.0}}, "numerics.steps_per_cycle"),
        ({"full_model": {"one_station": "yes"}}, "full_model.one_station"),
        ({"full_model": {"one_station": 1}}, "full_model.one_station"),
        ({"morphology": {"wing_length_m": True}}, "morphology.wing_length_m"),
        ({"name": 5}, "name"),
    ],
)
def test_problem12_no_lax_type_coercion(cli, case_file, sections, field):
    cli.refused("case", "check", case_file(**sections), field=field, fragment="valid")


def test_sampled_reader_still_reads_the_shipped_wingbeat():
    from wingbeat.case import package_data_file

    k = SampledKinematics.from_csv(package_data_file("fruitfly-mars-wingbeat.csv", "f"), 50.9)
    assert k.phase.size == 100 and np.all(np.abs(k.alpha) < math.pi)
