"""[[dispersions]] and [sweep] (harness.case, harness.dispersion): the
tables validated as every other (one line, exit 2), each run's draws from
(seed, run) alone and from the distribution asked for, and each run a
complete case that reads back from its own file; [vehicle]'s mass reaching
JSBSim and the harness's reader alike."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from harness.case import CaseError, load_case, parse_case, render_case
from harness.dispersion import DispersedCase, draws

ROOT = Path(__file__).resolve().parent.parent
NOMINAL = (ROOT / "cases" / "nesc_atmos_09.toml").read_text()
SWEPT = """
[[dispersions]]
field = "initial.v_east_fps"
distribution = "normal"
sigma = 50.0

[[dispersions]]
field = "initial.lat_gd_deg"
distribution = "uniform"
low = -60.0
high = 60.0

[[dispersions]]
field = "wind.east_fps"
distribution = "choice"
values = [0.0, 10.0, 20.0]

[sweep]
runs = 10
seed = 7
"""


def write(tmp_path, text, name="swept.toml") -> Path:
    (tmp_path / "aircraft").symlink_to(ROOT / "aircraft")
    path = tmp_path / name
    path.write_text(text)
    return path


def parse(extra: str):
    return parse_case(NOMINAL + extra, ROOT / "cases" / "x.toml", root=ROOT)


@pytest.mark.kernel
def test_a_swept_case_resolves_and_round_trips():
    case = parse(SWEPT)
    assert [d.field for d in case.dispersions] == ["initial.v_east_fps", "initial.lat_gd_deg", "wind.east_fps"]
    assert case.dispersions[0].mean == case.dispersions[0].nominal == 1000.0  # normal: about the case's value
    assert case.dispersions[2].nominal == 0.0  # a field the case leaves at its default
    assert (case.sweep.runs, case.sweep.seed, case.sweep.worst) == (10, 7, 3)
    assert parse_case(render_case(case), case.path, root=ROOT) == case


BAD = [
    ('[[dispersions]]\nfield = "initial.v_east_fps"\ndistribution = "gauss"\nsigma = 1.0\n', "dispersions[0].distribution", "is not one of"),
    ('[[dispersions]]\nfield = "initial.v_east_fps"\ndistribution = "normal"\n', "dispersions[0].sigma", "missing"),
    ('[[dispersions]]\nfield = "initial.v_east_fps"\ndistribution = "normal"\nsigma = 0.0\n', "dispersions[0].sigma", "outside"),
    ('[[dispersions]]\nfield = "initial.v_east_fps"\ndistribution = "normal"\nsigma = 1.0\nlow = 3.0\n', "dispersions[0].low", "not a parameter"),
    ('[[dispersions]]\nfield = "initial.v_east_fps"\ndistribution = "uniform"\nlow = 3.0\nhigh = 3.0\n', "dispersions[0].high", "must be above low"),
    ('[[dispersions]]\nfield = "initial.v_east_fps"\ndistribution = "choice"\nvalues = []\n', "dispersions[0].values", "at least 1"),
    ('[[dispersions]]\nfield = "initial.u_fps"\ndistribution = "normal"\nsigma = 1.0\n', "dispersions[0].field", "sets no number initial.u_fps"),
    ('[[dispersions]]\nfield = "initial.rates_frame"\ndistribution = "normal"\nsigma = 1.0\n', "dispersions[0].field", "not a number"),
    ('[[dispersions]]\nfield = "tolerances.x.limit"\ndistribution = "normal"\nsigma = 1.0\n', "dispersions[0].field", "only the numbers of"),
    ('[[dispersions]]\nfield = "initial..alt"\ndistribution = "normal"\nsigma = 1.0\n', "dispersions[0].field", "not a field path"),
    ('[[dispersions]]\nfield = "inputs[3].value[0]"\ndistribution = "normal"\nsigma = 1.0\n', "dispersions[0].field", "has no entry [3]"),
    ('[[dispersions]]\nfield = "initial.alt_gd_ft"\ndistribution = "normal"\nsigma = 1.0\n' * 2, "dispersions[1].field", "dispersed twice"),
    ('[[dispersions]]\nfield = "initial.alt_gd_ft"\ndistribution = "normal"\nsigma = 1.0\nclip_low = 5.0\nclip_high = 1.0\n', "dispersions[0].clip_high", "must be above"),
    ('[sweep]\nruns = 5\n', "sweep", "needs [[dispersions]]"),
    ('[[dispersions]]\nfield = "initial.alt_gd_ft"\ndistribution = "normal"\nsigma = 1.0\n[sweep]\nruns = 2.5\n', "sweep.runs", "expected a whole number"),
    ('[[dispersions]]\nfield = "initial.alt_gd_ft"\ndistribution = "uniform"\nlow = -1e308\nhigh = 1e308\n', "dispersions[0].high", "wider than a double"),
    ('[vehicle]\nempty_mass_slug = -1.0\n', "vehicle.empty_mass_slug", "outside"),
]


@pytest.mark.kernel
@pytest.mark.parametrize("extra,field,message", BAD, ids=[b[1] + ":" + b[2] for b in BAD])
def test_a_bad_dispersion_names_its_field(extra, field, message):
    with pytest.raises(CaseError) as info:
        parse(extra)
    assert info.value.field == field and message in str(info.value), str(info.value)


@pytest.mark.kernel
def test_a_seed_keeps_every_digit_and_the_worst_quantity_must_exist():
    case = parse(SWEPT.replace("seed = 7", "seed = 9007199254740993"))  # 2**53 + 1: a float would make it 2**53
    assert case.sweep.seed == 2**53 + 1
    from harness.compare.tolerances import check_quantities

    with pytest.raises(CaseError) as info:
        check_quantities(parse(SWEPT + 'worst_quantity = "positon_error_ft"\n'))
    assert info.value.field == "sweep.worst_quantity"


def test_harness_check_refuses_a_bad_dispersion_in_one_line(tmp_path):
    path = write(tmp_path, NOMINAL + '[[dispersions]]\nfield = "initial.v_east_fps"\ndistribution = "normal"\n')
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-m", "harness", "check", str(path)], capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 2
    assert out.stderr.strip().count("\n") == 0 and "dispersions[0].sigma: missing" in out.stderr, out.stderr


@pytest.mark.kernel
def test_a_runs_draws_depend_on_the_seed_and_its_index_alone():
    case = parse(SWEPT)
    first = [draws(case.dispersions, 7, k) for k in range(50)]
    assert [draws(case.dispersions, 7, k) for k in reversed(range(50))] == first[::-1]  # in any order
    assert draws(case.dispersions, 7, 49) == first[49]  # however many runs come before
    assert draws(case.dispersions, 8, 3) != first[3]
    assert len({tuple(d.values()) for d in first}) == 50


@pytest.mark.kernel
def test_the_draws_follow_their_distributions():
    # 4,000 draws: the sample mean of a normal within 4 standard errors
    # (0.0063 of sigma would be 1 error: 50 / sqrt(4000) = 0.79 ft/s),
    # its standard deviation within 5 %; a uniform inside its bounds with
    # its mean within 4 errors (120 / sqrt(12 * 4000) = 0.55 deg); each of
    # three choices 1/3 of the time within 4 errors (0.0075).
    case = parse(SWEPT)
    n = 4000
    d = [draws(case.dispersions, 11, k) for k in range(n)]
    v = np.array([x["initial.v_east_fps"] for x in d])
    lat = np.array([x["initial.lat_gd_deg"] for x in d])
    wind = np.array([x["wind.east_fps"] for x in d])
    assert abs(v.mean() - 1000.0) < 4 * 50.0 / np.sqrt(n)
    assert abs(v.std() / 50.0 - 1.0) < 0.05
    assert lat.min() >= -60.0 and lat.max() < 60.0 and abs(lat.mean()) < 4 * 120.0 / np.sqrt(12 * n)
    assert set(wind) == {0.0, 10.0, 20.0}
    for value in (0.0, 10.0, 20.0):
        assert abs(np.mean(wind == value) - 1 / 3) < 4 * np.sqrt(2 / 9 / n)


@pytest.mark.kernel
def test_clipping_holds_the_bounds():
    case = parse('[[dispersions]]\nfield = "initial.v_down_fps"\ndistribution = "normal"\nsigma = 1000.0\nclip_low = -1500.0\nclip_high = -500.0\n')
    v = np.array([draws(case.dispersions, 0, k)["initial.v_down_fps"] for k in range(400)])
    assert v.min() == -1500.0 and v.max() == -500.0  # sigma = 1000 about -1000: both bounds are reached
    assert np.mean((v > -1500.0) & (v < -500.0)) > 0.3  # and most draws (38 %) lie between


def test_a_run_is_a_complete_case_that_reads_back_from_its_file(tmp_path):
    path = write(tmp_path, NOMINAL + SWEPT)
    dc = DispersedCase(path)
    run = dc.run(3)
    d = dc.draws(3)
    assert run.name == "nesc_atmos_09_run00003"
    assert run.initial.velocity_fps[1] == d["initial.v_east_fps"] and run.initial.lat_gd_deg == d["initial.lat_gd_deg"]
    assert run.wind.steady_fps == (0.0, d["wind.east_fps"], 0.0)
    # the nominal's recorded engines, band and the tolerances on them are the nominal's alone
    assert run.recorded == () and run.band is None and run.dispersions == () and run.sweep is None
    assert {t.name for t in run.tolerances} == {t.name for t in dc.case.tolerances if t.pair[1] in run.engines}
    written = tmp_path / f"{run.name}.toml"
    written.write_text(render_case(run))
    assert dataclasses.replace(load_case(written), path=run.path) == run


def test_a_draw_outside_a_fields_range_is_that_runs_case_error(tmp_path):
    path = write(tmp_path, NOMINAL + '[[dispersions]]\nfield = "initial.lat_gd_deg"\ndistribution = "choice"\nvalues = [10.0, 95.0]\n')
    dc = DispersedCase(path)
    outcomes = set()
    for k in range(20):
        try:
            outcomes.add(dc.run(k).initial.lat_gd_deg)
        except CaseError as exc:
            assert exc.field == "initial.lat_gd_deg" and "outside" in str(exc)
            outcomes.add("error")
    assert outcomes == {10.0, "error"}


def test_an_input_schedule_value_is_dispersed(tmp_path):
    text = (ROOT / "cases" / "hl10_boost.toml").read_text()
    path = write(tmp_path, text + '[[dispersions]]\nfield = "inputs[0].value[0]"\ndistribution = "uniform"\nlow = 15000.0\nhigh = 25000.0\n')
    run = DispersedCase(path).run(0)
    assert 15000.0 <= run.inputs[0].value[0] < 25000.0 and run.inputs[0].value[1] == 0.0


@pytest.mark.jsbsim
def test_a_cases_empty_mass_reaches_jsbsim_and_the_harness_alike(tmp_path):
    # [vehicle] empty_mass_slug: the harness's reader replaces <emptywt>,
    # JSBSim reads a copy of the file with it replaced.  JSBSim's own mass
    # (inertia/mass-slugs, from its copy) and the harness's agree to the
    # identity check's 1e-9, and both are the case's, not the file's 419.59 slug.
    from harness import pipeline

    text = (ROOT / "cases" / "hl10_boost.toml").read_text().replace("duration_s = 120.0", "duration_s = 12.0")
    path = write(tmp_path, text + "\n[vehicle]\nempty_mass_slug = 500.0\n")
    result = pipeline.fly_case(path, ["afrc", "jsbsim"])
    assert result.error is None and not result.failures, (result.error, result.failures)
    _, vehicle, _ = pipeline.load(path)
    assert abs(vehicle.mass_slug - 500.0) < 1e-12
    mass_row = next(r for r in result.identity if r["quantity"] == "mass")
    assert mass_row["passed"] and mass_row["difference"] <= 1e-9, mass_row
    # and the mass is flown: the trajectory moves (same inputs, 19 % more mass)
    nominal = pipeline.fly_case(dataclasses.replace(load_case(path), vehicle_overrides=dataclasses.replace(load_case(path).vehicle_overrides, empty_mass_slug=None)), ["afrc"])
    assert result.frames["afrc"]["altitudeMsl_ft"].iloc[-1] != nominal.frames["afrc"]["altitudeMsl_ft"].iloc[-1]
