"""Issue 10 fuzz: hundreds of generated case files and CSVs, each a clean error or a sound run.

Every generated input goes through the real command (in-process, ``CliRunner``) or the real
reader, and must end one of two ways: exit code 2 with one ``error: FIELD: ...`` line naming
the field (or file) that is wrong, or success; an accepted case whose run is cheap is then
run (quasi-steady) and must give finite results. Any other exception is a traceback: the
test fails. Counts are printed at the end of the module (``pytest -s``).
"""

import collections
import copy
import math
import os

import numpy as np
import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import Cli
from wingbeat import case as case_mod
from wingbeat.cases import fruitfly_earth_dict
from wingbeat.errors import InputError
from wingbeat.motion import PlanarMotion

COUNTS = collections.Counter()
#: ``WINGBEAT_FUZZ_SCALE=20`` runs 20 times as many examples, and random ones (an exploratory pass);
#: by default the examples are derandomized, so the suite is reproducible.
SCALE = float(os.environ.get("WINGBEAT_FUZZ_SCALE", "1"))
FUZZ = settings(
    max_examples=int(300 * SCALE),
    deadline=None,
    derandomize=SCALE == 1,
    database=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
SECTIONS = {
    "morphology": case_mod.MorphologySpec,
    "environment": case_mod.EnvironmentSpec,
    "kinematics": case_mod.SmoothKinematicsSpec,
    "quasi_steady": case_mod.QuasiSteadySpec,
    "full_model": case_mod.FullModelSpec,
    "numerics": case_mod.NumericsSpec,
}
PATHS = ["name", "description"] + [f"{s}.{f}" for s, cls in SECTIONS.items() for f in cls.model_fields]
#: Fields an error may name instead of the mutated one: checks of combinations of fields.
CROSS = (
    "morphology.thickness_m",
    "kinematics.frequency_hz",
    "kinematics.pitch_shape",
    "work",
    "environment.gravity_m_s2",
)


@pytest.fixture(scope="module", autouse=True)
def report():
    yield
    print("\nreliability fuzz:", dict(sorted(COUNTS.items())))


BAD_VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, -1.0, 1e-300, 1e300, 1e-12, 1e6, 0.5, 2.0, 1.0, 90.0, 1e4]),
    st.integers(-(2**63), 2**63 - 1),
    st.booleans(),
    st.text(max_size=12),
    st.lists(st.floats(width=32, allow_nan=False), max_size=4),
    st.lists(st.lists(st.floats(-1e-12, 1e-12), min_size=2, max_size=4), min_size=2, max_size=4),
    st.dictionaries(st.text(min_size=1, max_size=4), st.integers(), max_size=2),
)
MUTATION = st.tuples(
    st.sampled_from(PATHS),
    st.one_of(
        st.tuples(st.just("set"), BAD_VALUES),
        st.tuples(st.just("scale"), st.integers(-300, 300)),
        st.tuples(st.just("delete"), st.none()),
        st.tuples(st.just("unknown"), st.integers()),
    ),
)


def _apply(data: dict, path: str, mutation) -> None:
    kind, arg = mutation
    *parents, key = path.split(".")
    target = data.setdefault(parents[0], {}) if parents else data
    if kind == "set":
        target[key] = arg
    elif kind == "scale":
        value = target.get(key, 1.0)
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            target[key] = float(value) * 10.0 ** max(min(arg, 300), -300)
        else:
            target[key] = arg
    elif kind == "delete":
        target.pop(key, None)
    else:
        target[key + "_extra"] = arg


def _named(err: str, paths: list[str], file: str) -> bool:
    field = err.removeprefix("error: ").split(": ", 1)[0]
    if any(p in err for p in paths) or file in err or field in CROSS:
        return True
    return any(field.split(".")[0] == p.split(".")[0] for p in paths)  # same section (cross-field check)


def _run_if_cheap(path, what: str) -> None:
    from wingbeat.cases import load_case
    from wingbeat.guards import quasi_steady_work
    from wingbeat.runner import run_case

    c = load_case(path)
    if quasi_steady_work(c, 1).seconds < 0.2:
        result = run_case(c, "quasi-steady", cycles=1)
        assert all(
            math.isfinite(v)
            for v in result.summary["models"]["quasi_steady"].values()
            if isinstance(v, float)
        )
        COUNTS[f"{what}: accepted and run"] += 1


@FUZZ
@given(mutations=st.lists(MUTATION, min_size=1, max_size=3))
def test_fuzz_case_files(tmp_path_factory, mutations):
    data = copy.deepcopy(fruitfly_earth_dict())
    for path, mutation in mutations:
        _apply(data, path, mutation)
    folder = tmp_path_factory.mktemp("case")
    path = folder / "fuzz.toml"
    path.write_text(tomli_w.dumps(data), encoding="utf-8")
    res = Cli()("case", "check", path)
    COUNTS["case: inputs tried"] += 1
    if res.exit_code == 0:
        COUNTS["case: accepted"] += 1
        _run_if_cheap(path, "case")
        return
    err = res.stderr.strip()
    assert res.exit_code == 2 and len(err.splitlines()) == 1 and err.startswith("error: "), err
    assert _named(err, [p for p, _ in mutations], "fuzz.toml"), (mutations, err)
    COUNTS["case: clean errors"] += 1
    COUNTS["case: exact field named"] += any(p in err for p, _ in mutations)


CELL = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["", "nan", "inf", "1e400", "-1e300", "abc", " 1 ", "0x10", "1e-320", "#", '"1"']),
    st.text(max_size=5),
)
HEADER = st.lists(
    st.sampled_from(
        [
            "phase",
            "t_s",
            "alpha_deg",
            "alpha_rad",
            "beta_deg",
            "beta_rad",
            "gamma_deg",
            "t",
            "x",
            "y",
            "theta",
            "",
            "é",
            "a b",
        ]
    ),
    max_size=5,
)


def _valid_table(kind: str) -> list[list[str]]:
    n = 24
    s = np.arange(n) / n
    if kind == "sampled":
        cols = (s, 80 * np.sin(2 * np.pi * s), 90 + 45 * np.cos(2 * np.pi * s))
        head = ["phase", "alpha_deg", "beta_deg"]
    elif kind == "motion":
        cols = (s * 0.01, 1e-3 * np.sin(2 * np.pi * s), 0 * s, 0.5 * np.cos(2 * np.pi * s))
        head = ["t", "x", "y", "theta"]
    else:
        cols = (np.cos(2 * np.pi * s), 0.2 * np.sin(2 * np.pi * s))
        head = ["x", "y"]
    return [head] + [[repr(float(v)) for v in row] for row in zip(*cols)]


@st.composite
def csv_bytes(draw, kind: str) -> bytes:
    """A CSV: random garbage, or a valid table of ``kind`` with a few perturbations."""
    if draw(st.integers(0, 3)) == 0:
        table = [draw(HEADER)] + draw(st.lists(st.lists(CELL, max_size=6), max_size=12))
    else:
        table = _valid_table(kind)
        for _ in range(draw(st.integers(1, 3))):
            op = draw(st.sampled_from(["cell", "scale", "drop", "dup", "truncate", "header"]))
            if not table:
                break
            r = draw(st.integers(0, len(table) - 1))
            if op == "cell" and table[r]:
                table[r][draw(st.integers(0, len(table[r]) - 1))] = draw(CELL)
            elif op == "scale" and len(table) > 1:
                e, c = draw(st.integers(-320, 320)), draw(st.integers(0, len(table[1]) - 1))
                table[1:] = [
                    row[:c] + [f"{row[c]}e{e}" if "e" not in row[c] else row[c]] + row[c + 1 :]
                    for row in table[1:]
                ]
            elif op == "drop":
                del table[r]
            elif op == "dup":
                table.insert(r, list(table[r]))
            elif op == "truncate":
                table = table[: draw(st.integers(0, 3))]
            elif table:
                table[0] = draw(HEADER)
    text = "\n".join(",".join(row) for row in table) + draw(st.sampled_from(["", "\n", "\r\n"]))
    enc = draw(st.sampled_from(["utf-8", "utf-8", "latin-1", "utf-16", "binary"]))
    if enc == "binary":
        return draw(st.binary(max_size=64)) + text.encode()
    return text.encode(enc, errors="replace")


def _check_reader_outcome(kind, content, call, folder, path):
    COUNTS[f"{kind} csv: inputs tried"] += 1
    try:
        call(path)
    except InputError as exc:
        msg = str(exc)
        assert "\n" not in msg and str(path) in msg, msg
        COUNTS[f"{kind} csv: clean errors"] += 1
        return
    COUNTS[f"{kind} csv: accepted"] += 1


@FUZZ
@given(content=csv_bytes("sampled"))
def test_fuzz_sampled_wingbeat_csv(tmp_path_factory, content):
    folder = tmp_path_factory.mktemp("wb")
    (folder / "wb.csv").write_bytes(content)
    data = fruitfly_earth_dict()
    data["kinematics"] = {"type": "sampled", "frequency_hz": 167.3, "file": "wb.csv"}
    (folder / "s.toml").write_text(tomli_w.dumps(data))
    res = Cli()("case", "check", folder / "s.toml")
    COUNTS["sampled csv: inputs tried"] += 1
    if res.exit_code == 0:
        COUNTS["sampled csv: accepted"] += 1
        _run_if_cheap(folder / "s.toml", "sampled csv")
        return
    err = res.stderr.strip()
    assert res.exit_code == 2 and len(err.splitlines()) == 1 and "wb.csv" in err, err
    COUNTS["sampled csv: clean errors"] += 1


@settings(FUZZ, max_examples=int(200 * SCALE))
@given(content=csv_bytes("motion"))
def test_fuzz_motion_csv(tmp_path_factory, content):
    folder = tmp_path_factory.mktemp("m")
    (folder / "m.csv").write_bytes(content)

    def read(p):
        m = PlanarMotion.from_csv(p)
        assert all(
            np.all(np.isfinite(getattr(m, a)))
            for a in ("x_dot", "y_dot", "theta_dot", "x_ddot", "theta_ddot")
        )

    _check_reader_outcome("motion", content, read, folder, folder / "m.csv")


@settings(FUZZ, max_examples=int(200 * SCALE))
@given(content=csv_bytes("polygon"))
def test_fuzz_polygon_csv(tmp_path_factory, content):
    folder = tmp_path_factory.mktemp("p")
    (folder / "p.csv").write_bytes(content)
    res = Cli()("added-mass", "--shape", "polygon", "--polygon", folder / "p.csv", "--json")
    COUNTS["polygon csv: inputs tried"] += 1
    if res.exit_code == 0:
        COUNTS["polygon csv: accepted"] += 1
        return
    err = res.stderr.strip()
    assert res.exit_code == 2 and len(err.splitlines()) == 1 and ("p.csv" in err or "--polygon" in err), err
    COUNTS["polygon csv: clean errors"] += 1
