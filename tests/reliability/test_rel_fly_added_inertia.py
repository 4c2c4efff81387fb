"""`wingbeat fly --added-inertia`: on by default (the coupled equations), refused where it would
count the added inertia twice or is needed; recorded in the summary."""

import json

from wingbeat.cli import load_all


def test_added_inertia_refused_with_the_full_models_loads(cli, tmp_path):
    load_all()
    out = tmp_path / "fly"
    cli.refused(
        "fly", "fruitfly-earth", "--aero", "full", "--added-inertia", "--out", out, field="--added-inertia"
    )
    cli.refused(
        "fly",
        "fruitfly-earth",
        "--aero",
        "full-coupled",
        "--no-added-inertia",
        "--out",
        out,
        field="--no-added-inertia",
    )
    cli.refused(
        "fly",
        "fruitfly-earth",
        "--control",
        "lqr",
        "--wing-interaction",
        "--out",
        out,
        field="--wing-interaction",
    )
    assert not out.exists()  # refused before any work or any file


def test_added_inertia_on_is_recorded_in_the_summary(cli, tmp_path):
    load_all()
    out = tmp_path / "fly"
    res = cli(
        "fly",
        "fruitfly-earth",
        "--cycles",
        "1",
        "--steps-per-cycle",
        "32",
        "--no-plots",
        "--out",
        out,
    )
    assert res.exit_code == 0, res.output
    assert "added inertia in the mass matrix: own blocks and wing-wing" in res.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["added_inertia_in_mass_matrix"] is True  # the default
    assert summary["wing_wing_added_mass"] is True
    assert summary["aero"] == "quasi-steady-coupled"
