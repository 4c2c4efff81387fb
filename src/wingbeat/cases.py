"""The thesis cases as presets.

``fruitfly-earth``: Drosophila hovering on Earth (thesis 6.1; Tables 6.1, 6.2) with the
smooth laws and the defaults of docs/model.md section 1 (alpha_m = pi/2, beta_a = pi/2,
beta_m = pi/4, where the OCR text is unreadable), f = 167.3 Hz.

``fruitfly-mars``: the fruit-fly-like vehicle on Mars (thesis 6.2; Table 6.3): wings scaled
uniformly by n = 4.2, f = 50.9 Hz, flapping with a sampled wingbeat (thesis 6.2.1 discrete
input). The thesis' optimised Mars wingbeat exists only as figures; the shipped table
``data/fruitfly-mars-wingbeat.csv`` was made the way its source made it, by optimising the
kinematics for minimum quasi-steady power at lift = weight (:mod:`wingbeat.optimize`), by
the two-start :class:`~wingbeat.optimize.HoverOptimizer` (which ``wingbeat optimize
fruitfly-mars-smooth --frequency 50.9 --harmonics 3 --samples 100`` ran before issue 13
generalised the command)::

    opt = HoverOptimizer(fruitfly_mars_smooth(), 50.9, HoverBounds(harmonics=3)).run()
    to_csv(opt.kinematics, "fruitfly-mars-wingbeat.csv", samples=100)

Its full model merges wake vortices anywhere (``merge_distance_chords = 0``): at the vehicle's
Reynolds number of about 10 the blobs' viscous cores grow to chords within a wingbeat, and the
merge rule's core-aware error estimate alone keeps the loads those of the unmanaged wake
(whole wing, 2 wingbeats from rest: cycle means within 0.021 %, lift within 0.039 % rms, at 1/175
of the unmanaged wake's cost; docs/vortex.md, "Wake management"). On Earth it does not
(fruitfly-earth keeps the default 0.5 chords).

``fruitfly-mars-smooth``: the same vehicle with the Earth smooth laws, which fall short of
hover (about three quarters of the weight, docs/model.md section 9); kept as the optimiser's start.

Insects and vehicles from the literature, one TOML file each in ``wingbeat/data/presets/``
with each input's source and how it was checked (primary, secondary, unconfirmed,
assumption, derived) in a comment beside it, summarised in the ``source`` field: ``hawkmoth`` (Manduca sexta),
``bumblebee`` (Bombus terrestris), ``honeybee`` (Apis mellifera), ``hoverfly`` (Eristalis
tenax), ``robofly`` (Dickinson et al. 1999, mineral oil), ``robobee`` (Ma et al. 2013).
``docs/presets.md`` tabulates their lift/weight with both models.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from pathlib import Path

from wingbeat.atmosphere import EARTH, MARS
from wingbeat.case import Case, case_from_dict, read_case_file
from wingbeat.errors import InputError
from wingbeat.io.outdir import slug

#: Wing inertia about the joint, wing frame (thesis Table 6.1), in units of 1e-16 kg m^2.
WING_INERTIA_E16 = [[2.889, -8.368, 0.0], [-8.368, 48.255, 0.0], [0.0, 0.0, 51.144]]
#: Uniform wing scale of the Mars vehicle (thesis 6.2.1).
MARS_SCALE = 4.2


def _inertia(scale: float) -> list[list[float]]:
    return [[float(f"{v * 1e-16 * scale**5:.12g}") for v in row] for row in WING_INERTIA_E16]


def fruitfly_earth_dict() -> dict:
    """Plain data of the Earth preset (every number of thesis Tables 6.1-6.2)."""
    return {
        "name": "fruitfly-earth",
        "description": "Fruit fly (D. melanogaster) hovering on Earth, thesis section 6.1",
        "morphology": {
            "wing_length_m": 2.5e-3,
            "mean_chord_m": 6.7e-4,
            "thickness_m": 2.5e-5,
            "pivot_fraction": 0.25,
            "planform": "drosophila",
            "r1_hat": 0.53,
            "r2_hat": 0.58,
            "body_mass_kg": 9.6e-7,
            "wing_mass_kg": 2.4e-9,
            "wing_inertia_kg_m2": _inertia(1.0),
        },
        "environment": {
            "density_kg_m3": EARTH.density_kg_m3,
            "viscosity_pa_s": EARTH.viscosity_pa_s,
            "gravity_m_s2": EARTH.gravity_m_s2,
        },
        "kinematics": {
            "type": "smooth",
            "frequency_hz": 167.3,
            "stroke_amplitude_deg": 90.0,
            "stroke_shape": 0.7,
            "pitch_amplitude_deg": 45.0,
            "pitch_shape": 2.0,
            "pitch_phase_deg": 0.0,
            "pitch_offset_deg": 90.0,
        },
        "quasi_steady": {"rotational_coefficient": 1.55},
        "numerics": {"steps_per_cycle": 100, "cycles": 1},
    }


def fruitfly_mars_smooth_dict() -> dict:
    """Plain data of the Mars vehicle with smooth laws (thesis Table 6.3, n = 4.2, f = 50.9 Hz)."""
    n = MARS_SCALE
    data = fruitfly_earth_dict()
    data["name"] = "fruitfly-mars-smooth"
    data["description"] = (
        "Fruit-fly-like vehicle (wings scaled by n = 4.2) on Mars, thesis section 6.2, "
        "with the Earth smooth laws (falls short of hover)"
    )
    data["morphology"].update(
        {
            "wing_length_m": 2.5e-3 * n,
            "mean_chord_m": 6.68e-4 * n,
            "thickness_m": 2.3e-5 * n,
            "body_mass_kg": 0.96e-6,
            "wing_mass_kg": 2.4e-9 * n**3,
            "wing_inertia_kg_m2": _inertia(n),
        }
    )
    data["environment"] = {
        "density_kg_m3": MARS.density_kg_m3,
        "viscosity_pa_s": MARS.viscosity_pa_s,
        "gravity_m_s2": MARS.gravity_m_s2,
    }
    data["kinematics"]["frequency_hz"] = 50.9
    return data


def fruitfly_mars_dict() -> dict:
    """Plain data of the Mars preset: Table 6.3 vehicle with the optimised sampled wingbeat."""
    data = fruitfly_mars_smooth_dict()
    data["name"] = "fruitfly-mars"
    data["description"] = (
        "Fruit-fly-like vehicle (wings scaled by n = 4.2) hovering on Mars, thesis section 6.2, "
        "with the quasi-steady minimum-power hovering wingbeat"
    )
    data["kinematics"] = {
        "type": "sampled",
        "frequency_hz": 50.9,
        "file": "package:fruitfly-mars-wingbeat.csv",
    }
    data["full_model"] = {"merge_distance_chords": 0.0}  # (module docstring)
    return data


def fruitfly_earth() -> Case:
    """Preset ``fruitfly-earth``."""
    return case_from_dict(fruitfly_earth_dict())


def fruitfly_mars() -> Case:
    """Preset ``fruitfly-mars``."""
    return case_from_dict(fruitfly_mars_dict())


def fruitfly_mars_smooth() -> Case:
    """Preset ``fruitfly-mars-smooth``."""
    return case_from_dict(fruitfly_mars_smooth_dict())


#: Folder of the literature presets (TOML, one per insect or vehicle).
PRESET_DIR = Path(__file__).parent / "data" / "presets"
#: Literature presets in the order ``wingbeat case list`` shows them.
LITERATURE_PRESETS = ("hawkmoth", "bumblebee", "honeybee", "hoverfly", "robofly", "robobee")


def preset_dict(name: str) -> dict:
    """Plain data of a literature preset, read from its TOML file."""
    from wingbeat.io.tomlfile import read_toml

    return read_toml(PRESET_DIR / f"{name}.toml", 1_000_000)


def toml_preset(name: str) -> Case:
    """A literature preset as a :class:`Case`."""
    return case_from_dict(preset_dict(name), PRESET_DIR)


PRESETS: dict[str, Callable[[], Case]] = {
    "fruitfly-earth": fruitfly_earth,
    "fruitfly-mars": fruitfly_mars,
    "fruitfly-mars-smooth": fruitfly_mars_smooth,
    **{name: partial(toml_preset, name) for name in LITERATURE_PRESETS},
}


def case_label(case_arg: str | Path) -> str:
    """The default folder name of a case argument: a preset's name, else the case file's stem (slugged)."""
    key = str(case_arg)
    return key if key in PRESETS else slug(Path(key).stem)


def case_owner(case_arg: str | Path) -> str:
    """The owner recorded in a case's output folders: ``preset:NAME`` or ``file:<absolute path>``."""
    key = str(case_arg)
    return f"preset:{key}" if key in PRESETS else f"file:{Path(key).resolve()}"


def load_case(name_or_path: str | Path) -> Case:
    """A preset by name (``fruitfly-earth``, ``fruitfly-mars``) or a TOML case file."""
    key = str(name_or_path)
    if key in PRESETS:
        return PRESETS[key]()
    path = Path(key)
    if not path.is_file():
        raise InputError(
            "CASE", f"'{key}' is neither a preset ({', '.join(PRESETS)}) nor an existing TOML file"
        )
    return read_case_file(path)
