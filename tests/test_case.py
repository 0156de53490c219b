"""Case: validation (one test per kind of bad value), identity and serialization; the CLI."""

import json

import pytest

from solver import Case
from solver.case import prestrain_from_tension
from solver.cli import case_from_args, main

GOOD = dict(R1=0.3, T0=0.3)


@pytest.mark.parametrize(
    "bad,field,allowed",
    [
        (dict(R1=0.0), "R1", "> 0"),
        (dict(R1=-1.0), "R1", "> 0"),
        (dict(R1=None), "R1", "required"),
        (dict(nu=0.6), "nu", "<= 0.5"),
        (dict(nu=-0.1), "nu", ">= 0"),
        (dict(chi=0.0), "chi", "> 0"),
        (dict(bc="FRRF"), "bc", "'FFFF', 'FRFR'"),
        (dict(ic="saddle"), "ic", "'skewed'"),
        (dict(dt=0.0), "dt", "> 0"),
        (dict(dt=-0.05), "dt", "> 0"),
        (dict(n_chord=1), "n_chord", ">= 2"),
        (dict(n_span=1), "n_span", ">= 2"),
        (dict(n_span=4.5), "n_span", "integer"),
        (dict(R3=0.0), "R3", "> 0"),
        (dict(fluid="potential"), "fluid", "'vortex_lattice', 'none'"),
        (dict(strain="hookean"), "strain", "'green_lagrange'"),
        (dict(inplane="yes"), "inplane", "True or False"),
        (dict(t_end=0.1), "t_end", ">= 4*dt"),
        (dict(R1=float("nan")), "R1", "finite"),
        (dict(mode=(0, 1), ic="flat"), "mode", "m >= 1"),
        (dict(T0=-0.1), "T0", "> 0"),
        (dict(wake_coarsening=-0.1), "wake_coarsening", ">= 0"),
        (dict(wake_near=-1.0), "wake_near", ">= 0"),
        (dict(fluid_update="sometimes"), "fluid_update", "'per_step'"),
        (dict(compression_limit=-1.0), "compression_limit", ">= 0"),
    ],
)
def test_bad_values_name_the_field_and_range(bad, field, allowed):
    kw = dict(GOOD)
    kw.update(bad)
    with pytest.raises(ValueError) as err:
        Case(**kw)
    msg = str(err.value)
    assert repr(field) in msg and allowed in msg, msg


def test_pretension_spellings():
    with pytest.raises(ValueError, match="T0c and T0s must be given together"):
        Case(R1=0.3, T0c=0.3)
    with pytest.raises(ValueError, match="conflict"):
        Case(R1=0.3, T0=0.3, T0c=0.5, T0s=0.5)
    with pytest.raises(ValueError, match="'T0'.*required|positive number"):
        Case(R1=0.3)
    # the isotropic pair is the same case as T0
    assert Case(R1=0.3, T0c=0.3, T0s=0.3).run_id == Case(R1=0.3, T0=0.3).run_id


def test_prestrain_reproduces_the_paper_tension_formulas():
    for Tc, Ts, nu in ((0.3, 0.3, 0.0), (10**-0.3, 10**-0.75, 0.5), (0.8, 0.1, 0.3)):
        Ks = 1.0 / (1 - nu**2)
        ec, es = prestrain_from_tension(Tc, Ts, nu, Ks)
        T0c = Ks / 2 * (1 + ec) ** 2 * (((1 + ec) ** 2 - 1) + nu * ((1 + es) ** 2 - 1))
        T0s = Ks / 2 * (1 + es) ** 2 * (((1 + es) ** 2 - 1) + nu * ((1 + ec) ** 2 - 1))
        assert T0c == pytest.approx(Tc, rel=1e-12) and T0s == pytest.approx(Ts, rel=1e-12)
        lc, ls = prestrain_from_tension(Tc, Ts, nu, Ks, "linearized")
        assert Ks * (lc + nu * ls) == pytest.approx(Tc) and Ks * (ls + nu * lc) == pytest.approx(Ts)


def test_run_id_leaves_defaults_out_and_is_stable():
    a = Case(R1=10**-0.5, T0=10**-0.5)
    assert a.run_id == Case(R1=10**-0.5, T0=10**-0.5, dt=0.05, eta=0.2, sigma=1e-3).run_id
    assert a.run_id == Case(R1=0.31622776601683794, T0=0.316227766016838).run_id  # 12 digits
    assert a.run_id != a.replace(nu=0.5).run_id
    assert "dt" not in a.to_dict(drop_defaults=True)
    assert len(a.run_id) == 16 and a.run_id == str(Case(**a.to_dict()).run_id)


def test_the_settled_stops_settings_mean_nothing_with_another_stop():
    # settle_tol and settle_every only shape stop="settled": with another stop rule they are
    # reset, so that a census's settle_tol does not give the paper check's own run a new id
    a = Case(R1=10**-0.5, T0=10**-0.5)
    b = Case(R1=10**-0.5, T0=10**-0.5, settle_tol=1e-2, settle_every=5.0)
    assert (b.settle_tol, b.settle_every) == (1e-3, 10.0) and b.run_id == a.run_id
    s = a.replace(stop="settled", settle_tol=1e-2)
    assert s.settle_tol == 1e-2 and s.run_id != a.replace(stop="settled").run_id
    assert s.replace(stop="t_end").run_id == a.run_id


def test_round_trip_and_unknown_fields():
    c = Case(bc="FRFR", R1=1.0, T0c=0.5, T0s=0.2, nu=0.5, mode=(1, 2), ic="flat")
    d = json.loads(json.dumps(c.to_dict()))
    assert Case.from_dict(d) == c
    with pytest.raises(ValueError, match="unknown Case field.*'R_1'"):
        Case.from_dict({"R_1": 1.0, "T0": 0.3})


def test_cli_parses_types_and_powers():
    c = case_from_args(
        ["bc=FRFR", "R1=10^-0.5", "T0=0.3", "n_span=12", "inplane=false", "fluid=none", "mode=1,2", "ic=flat"]
    )
    assert c.bc == "FRFR" and c.R1 == pytest.approx(10**-0.5) and c.n_span == 12
    assert c.inplane is False and c.fluid == "none" and c.mode == (1, 2)
    a = case_from_args(["R1=1", "T0=0.3", "dt=adaptive", "rtol=1e-4", "dt_max=0.2"])
    assert (a.step_control, a.dt, a.rtol, a.dt_max) == ("adaptive", 0.05, 1e-4, 0.2)


@pytest.mark.parametrize(
    "args,text",
    [
        (["R_1=0.3", "T0=0.3"], "unknown Case field 'R_1'"),
        (["R1=abc", "T0=0.3"], "cannot parse 'abc'"),
        (["R1=0.3", "T0=0.3", "n_chord=1"], "'n_chord'"),
        (["R1"], "expected key=value"),
    ],
)
def test_cli_bad_input_is_a_clear_error(args, text, capsys):
    assert main(["run", *args, "--quiet"]) == 2
    assert text in capsys.readouterr().err
