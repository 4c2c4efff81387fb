"""Issue 13: a sweep killed mid-way (SIGKILL of its process) resumes with nothing lost or duplicated."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import tomli_w

from conftest import earth, write_case
from wingbeat.design.sweep import sweep

POINTS = 16


def _journal_rows(out: Path) -> list[str]:
    try:
        lines = (out / "points.csv").read_text().splitlines()
    except FileNotFoundError:
        return []
    return lines[1:]


def test_sweep_killed_mid_way_resumes_only_the_missing_points(tmp_path):
    # a slow quasi-steady case (fine time and span grids): about 0.1 s a point (2 cores shared)
    case = write_case(
        tmp_path / "slow.toml", earth(numerics={"steps_per_cycle": 2000, "span_stations_qs": 128})
    )
    spec = tmp_path / "spec.toml"
    spec.write_text(
        tomli_w.dumps(
            {
                "case": case.name,
                "vary": {
                    "kinematics.frequency_hz": {"start": 150.0, "stop": 180.0, "num": POINTS // 2},
                    "kinematics.stroke_amplitude_deg": {"values": [80.0, 90.0]},
                },
            }
        )
    )
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "wingbeat.cli",
        "sweep",
        str(spec),
        "--out",
        str(out),
        "--workers",
        "1",
        "--no-progress",
    ]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while len(_journal_rows(out)) < 3 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = _journal_rows(out)
    assert 3 <= len(before) < POINTS, "the kill must land mid-way"
    # the same command again: only the missing points are computed
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    after = _journal_rows(out)
    assert len(after) == POINTS  # nothing duplicated
    assert after[: len(before)] == before  # finished rows kept as they were, not recomputed
    df = pd.read_parquet(out / "results.parquet")
    assert list(df["point"]) == list(range(POINTS)) and (df["status"] == "ok").all()
    # the resumed table equals an uninterrupted sweep, bit for bit (wall times aside)
    fresh = sweep(spec, workers=1, progress=False)
    cols = [c for c in fresh.columns if c != "wall_time_s"]
    pd.testing.assert_frame_equal(df[cols], fresh[cols], check_exact=True)
