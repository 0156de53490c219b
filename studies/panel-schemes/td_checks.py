"""Time-domain checks of the panel scheme 'cubic' (issue 10; results in studies/panel-schemes/README.md).

Every run appends one JSON line to studies/panel-schemes/td_results.jsonl (re-running a command appends again;
``table`` uses the last record of each key). Run with one thread per process:

    export NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
    # item 3: the paper's appendix statements at 20 x 40 (Case defaults), FFFF chi=1 nu=0
    python studies/panel-schemes/td_checks.py appendix --R1 1                   # T0 = 10^-0.25, -0.3, -0.5
    python studies/panel-schemes/td_checks.py appendix --R1 0.0316227766 10
    python studies/panel-schemes/td_checks.py appendix --R1 1 --log-T0 -0.27 -0.26   # between T0* and 10^-0.25
    python studies/panel-schemes/td_checks.py appendix --R1 10 --log-T0 -0.25 --t-end 200 --item appendix_long
    python studies/panel-schemes/td_checks.py appendix --R1 10 --log-T0 -0.25 --t-end 200 --item appendix_long --n 12x24
    python studies/panel-schemes/td_checks.py appendix --R1 10 --log-T0 -0.25 --t-end 200 --item appendix_long --n 16x32
    python studies/panel-schemes/td_checks.py appendix --R1 10 --log-T0 -0.25 --t-end 200 --item appendix_long --n 12x24 --dt 0.025
    python studies/panel-schemes/td_checks.py appendix --R1 10 --log-T0 -0.25 --t-end 200 --item appendix_long --scheme bilinear
    python studies/panel-schemes/td_checks.py threshold --bc FFFF --n 20x40 --scheme cubic bilinear  # T0*
    # item 1: growth-rate refinement, n x n, dt 0.05
    python studies/panel-schemes/td_checks.py refine --bc FRFR --n 12 16 20 24 --scheme cubic bilinear
    python studies/panel-schemes/td_checks.py refine --bc FFFF --n 12 16 20 24 --scheme cubic bilinear
    python studies/panel-schemes/td_checks.py refine --bc FRFR --n 32 40 48          # cubic, finer
    python studies/panel-schemes/td_checks.py refine --bc FFFF --n 32 40 48
    python studies/panel-schemes/td_checks.py refine --bc FFFF --n 16 24 --dt 0.025 0.0125   # dt check
    python studies/panel-schemes/td_checks.py local --bc FFFF --n 16 24 32      # TE rate: local slopes, sigma 1e-8
    # item 2: the sawtooth check (T0 = 1.25 T0* at the same resolution and scheme)
    python studies/panel-schemes/td_checks.py sawtooth --R1 1 0.1 --n 12 20 --scheme cubic bilinear
    python studies/panel-schemes/td_checks.py sawtooth --R1 10 --n 12 20 --scheme cubic bilinear --t-end 80
    python studies/panel-schemes/td_checks.py sawtooth --R1 10 --n 12 --scheme cubic bilinear --t-end 300 --item sawtooth_long
    # the tables (orders, Richardson) from the records
    python studies/panel-schemes/td_checks.py table
"""

import argparse
import datetime
import json
import math
import time
from pathlib import Path

import numpy as np

from solver import Case, simulate
from solver.linear import divergence_threshold
from solver.study.outcomes import classify

OUT = Path(__file__).with_name("td_results.jsonl")
SERIES = Path(__file__).with_name("td_series")  # t, max|z|, z_center, z at the peak node, last shape

# item 1: the cases of tests/test_coupled.py (FRFR) and studies/panel-schemes/te_mode.py (FFFF)
REFINE = {
    "FRFR": dict(bc="FRFR", chi=1.0, nu=0.0, R1=0.1, T0=0.6, t_end=60.0),
    "FFFF": dict(bc="FFFF", chi=1.0, R1=0.1, T0=0.2, t_end=30.0),
}


def sign_changes(x, t, t0=1.0, rel=1e-3):
    """Sign changes of x(t) for t >= t0, ignoring |x| below rel * max|x| (noise at zero crossings
    of a growing or decaying record are counted once)."""
    x = np.asarray(x, float)[np.asarray(t) >= t0]
    if x.size == 0:
        return 0
    s = np.sign(x[np.abs(x) > rel * np.abs(x).max()])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def record(item, case, ds, extra=None):
    row = classify(ds)
    t = ds.t.values.astype(float)
    z = ds.r.sel(xyz="z").values.astype(float)  # (t, i, j)
    zf = z.reshape(len(t), -1)
    k_peak = int(np.argmax(np.abs(zf[-1])))
    mid = z.shape[2] // 2
    rec = dict(
        item=item,
        bc=case.bc,
        chi=case.chi,
        nu=case.nu,
        R1=case.R1,
        T0=case.T0,
        n_chord=case.n_chord,
        n_span=case.n_span,
        dt=case.dt,
        scheme=case.panel_scheme,
        sigma=case.sigma,
        t_end=case.t_end,
        stop_growth=case.stop_growth,
        stop_reason=ds.attrs.get("stop_reason"),
        t_reached=float(ds.attrs.get("t_reached", np.nan)),
        wall_time=float(ds.attrs.get("wall_time", np.nan)),
        growth_rate=row["growth_rate"],
        growth_t0=row["growth_t0"],
        growth_t1=row["growth_t1"],
        stability=row["stability"],
        instability=row["instability"],
        growth_frequency=row["growth_frequency"],
        # where the fastest mode peaks: node index along the midspan line (as te_mode.py)
        peak_node_midspan=int(np.argmax(np.abs(z[-1][:, mid]))),
        sign_changes_peak=sign_changes(zf[:, k_peak], t),
        sign_changes_center=sign_changes(ds.z_center.values, t) if "z_center" in ds else None,
        zmax_end=float(ds.zmax.values[-1]),
        # shape at the last snapshot along the midspan chord: sign changes of z and of its chordwise
        # difference (extrema); a node-to-node sawtooth has ~n of each, a smooth mode 0-2
        chord_sign_changes=sign_changes(z[-1][:, mid], np.zeros(z.shape[1]), t0=0.0),
        chord_extrema=sign_changes(np.diff(z[-1][:, mid]), np.zeros(z.shape[1] - 1), t0=0.0),
        date=datetime.datetime.now().isoformat(timespec="seconds"),
    )
    if row["growth_t0"] is not None:
        # sign changes inside the classifier's fit window only (the linear phase it measured)
        w = (t >= row["growth_t0"]) & (t <= row["growth_t1"])
        rec["sign_changes_peak_window"] = sign_changes(zf[w, k_peak], t[w], t0=-1.0)
        if "z_center" in ds:
            rec["sign_changes_center_window"] = sign_changes(ds.z_center.values[w], t[w], t0=-1.0)
    if extra:
        rec.update(extra)
    SERIES.mkdir(exist_ok=True)
    tag = f"{item}_{case.bc}_{case.panel_scheme}_{case.n_chord}x{case.n_span}_R{case.R1:.4g}_T{case.T0:.4f}"
    np.savez_compressed(
        SERIES / f"{tag}_dt{case.dt:g}.npz",
        t=t,
        zmax=ds.zmax.values,
        z_center=ds.z_center.values if "z_center" in ds else np.zeros(0),
        probe=zf[:, k_peak],
        z_end=z[-1],
    )
    with OUT.open("a") as f:
        f.write(json.dumps(rec) + "\n")
    print(json.dumps(rec), flush=True)
    return rec


def run(item, extra=None, **kw):
    kw.setdefault("ic", "symmetric")
    kw.setdefault("sigma", 1e-5)
    kw.setdefault("stop", "growth_measured")
    c = Case(**kw)
    t0 = time.time()
    ds = simulate(c)
    rec = record(item, c, ds, extra)
    print(f"  ({time.time() - t0:.0f} s)", flush=True)
    return rec


def parse_n(s):
    a, _, b = s.partition("x")
    return int(a), int(b or a)


def cmd_threshold(a):
    for n in a.n:
        nc, ns = parse_n(n)
        for scheme in a.scheme:
            c = Case(bc=a.bc, chi=1.0, nu=0.0, R1=1.0, T0=0.5, n_chord=nc, n_span=ns, panel_scheme=scheme)
            t0 = time.time()
            T = divergence_threshold(c)[0]
            rec = dict(
                item="threshold",
                bc=a.bc,
                chi=1.0,
                n_chord=nc,
                n_span=ns,
                scheme=scheme,
                T0_star=T,
                log10=math.log10(T),
                wall_time=time.time() - t0,
                date=datetime.datetime.now().isoformat(timespec="seconds"),
            )
            with OUT.open("a") as f:
                f.write(json.dumps(rec) + "\n")
            print(json.dumps(rec), flush=True)


def cmd_appendix(a):
    for R1 in a.R1:
        for e in a.log_T0:
            run(
                a.item,
                extra=dict(log10_T0=e),
                bc="FFFF",
                chi=1.0,
                nu=0.0,
                R1=R1,
                T0=10**e,
                t_end=a.t_end,
                stop_growth=100.0,
                panel_scheme=a.scheme[0],
                n_chord=parse_n(a.n)[0],
                n_span=parse_n(a.n)[1],
                dt=a.dt,
                output_every=max(1, int(round(0.25 / a.dt))),
            )


def cmd_refine(a):
    for n in a.n:
        nc, ns = parse_n(n)
        for scheme in a.scheme:
            for dt in a.dt:
                run(
                    "refine",
                    panel_scheme=scheme,
                    n_chord=nc,
                    n_span=ns,
                    dt=dt,
                    stop_growth=1000.0,
                    output_every=max(1, int(round(0.2 / dt))),
                    **REFINE[a.bc],
                )


def cmd_local(a):
    """The TE mode's rate without the classifier: sigma = 1e-8 so that the linear phase lasts
    longer, local slopes of ln max|z| over windows of 0.5 (is there a plateau?)."""
    for n in a.n:
        nc, ns = parse_n(n)
        c = Case(
            panel_scheme=a.scheme[0],
            n_chord=nc,
            n_span=ns,
            dt=0.05,
            ic="symmetric",
            sigma=1e-8,
            stop="t_end",
            output_every=2,
            **dict(REFINE[a.bc], t_end=a.t_end),
        )
        t0 = time.time()
        ds = simulate(c)
        t, A = ds.t.values.astype(float), ds.zmax.values.astype(float)
        lr = {}
        for tc in np.arange(1.0, a.t_end - 0.2, 0.5):
            sel = (t >= tc - 0.25) & (t <= tc + 0.25) & (A < 0.05) & (A > 0)
            if sel.sum() >= 3:
                lr[f"{tc:.2f}"] = float(np.polyfit(t[sel], np.log(A[sel]), 1)[0])
        rec = dict(
            item="local",
            bc=c.bc,
            R1=c.R1,
            T0=c.T0,
            n_chord=nc,
            n_span=ns,
            dt=c.dt,
            scheme=c.panel_scheme,
            sigma=c.sigma,
            local_rates=lr,
            zmax_end=float(A[-1]),
            wall_time=time.time() - t0,
            date=datetime.datetime.now().isoformat(timespec="seconds"),
        )
        with OUT.open("a") as f:
            f.write(json.dumps(rec) + "\n")
        print(json.dumps(rec), flush=True)


def cmd_sawtooth(a):
    for n in a.n:
        nc, ns = parse_n(n)
        for scheme in a.scheme:
            base = dict(bc="FFFF", chi=1.0, nu=0.0, n_chord=nc, n_span=ns, panel_scheme=scheme)
            T = divergence_threshold(Case(R1=1.0, T0=0.5, **base))[0]
            for R1 in a.R1:
                run(a.item, extra=dict(T0_star=T), R1=R1, T0=1.25 * T, t_end=a.t_end, output_every=4, **base)


# ----- tables -------------------------------------------------------------------------------------


def load():
    recs = {}
    for line in OUT.read_text().splitlines():
        r = json.loads(line)
        key = (
            r["item"],
            r["bc"],
            r.get("R1"),
            round(r.get("T0") or 0, 6),
            r["n_chord"],
            r["n_span"],
            r["scheme"],
            r.get("dt"),
        )
        recs[key] = r
    return list(recs.values())


def order_richardson(ns, v):
    """Observed orders from consecutive triples (nonuniform ratios: solved by bisection) and the
    Richardson estimate from the last triple."""
    from scipy.optimize import brentq

    out = []
    for k in range(len(ns) - 2):
        a, b, c = ns[k : k + 3]
        d1, d2 = v[k + 1] - v[k], v[k + 2] - v[k + 1]
        if d1 == 0 or d2 == 0 or d1 / d2 <= 0:
            out.append((None, None))
            continue

        def f(p, a=a, b=b, c=c, d1=d1, d2=d2):
            return (a**-p - b**-p) / (b**-p - c**-p) - d1 / d2

        try:
            p = brentq(f, 0.02, 12.0)
        except ValueError:
            out.append((None, None))
            continue
        # v = v_inf + C n^-p through the last two points
        C = d2 / (c**-p - b**-p)
        out.append((p, v[k + 2] - C * c**-p))
    return out


def late(r):
    """From the saved series: rate of ln max|z| over the second half of the record (max|z| < 0.05)
    and the sign changes of z_center and of z at the peak node there (None without a series)."""
    f = SERIES / (
        f"{r['item']}_{r['bc']}_{r['scheme']}_{r['n_chord']}x{r['n_span']}_R{r['R1']:.4g}"
        f"_T{r['T0']:.4f}_dt{r['dt']:g}.npz"
    )
    if not f.exists():
        return None, None, None
    d = np.load(f)
    t, A = d["t"], d["zmax"]
    w = (t >= 0.5 * t[-1]) & (A < 0.05) & (A > 0)
    if w.sum() < 5:
        return None, None, None
    rate = float(np.polyfit(t[w], np.log(A[w]), 1)[0])
    return rate, sign_changes(d["z_center"][w], t[w], t0=-1), sign_changes(d["probe"][w], t[w], t0=-1)


def late_txt(r):
    lr, lc, lp = late(r)
    return "—" if lr is None else f"{lr:+.4f}, {lc} / {lp}"


def fmt(x, f="{:.4f}"):
    return "—" if x is None else f.format(x)


def cmd_table(a):
    recs = load()
    for bc in ("FRFR", "FFFF"):
        for scheme in ("cubic", "bilinear"):
            rs = sorted(
                [
                    r
                    for r in recs
                    if r["item"] == "refine"
                    and r["bc"] == bc
                    and r["scheme"] == scheme
                    and r["n_chord"] == r["n_span"]
                    and r["dt"] == 0.05
                ],
                key=lambda r: r["n_chord"],
            )
            if not rs:
                continue
            ns = [r["n_chord"] for r in rs]
            v = [r["growth_rate"] for r in rs]
            orr = order_richardson(ns, v) if None not in v else []
            print(f"\n{bc} R1={rs[0]['R1']} T0={rs[0]['T0']} scheme={scheme}")
            print(
                "| n | growth rate | difference | observed order | Richardson | peak node (midspan) "
                "| stop | wall s |"
            )
            print("|---|---|---|---|---|---|---|---|")
            for k, r in enumerate(rs):
                d = None if k == 0 or v[k] is None or v[k - 1] is None else v[k] - v[k - 1]
                p, R = orr[k - 2] if k >= 2 and k - 2 < len(orr) else (None, None)
                print(
                    f"| {r['n_chord']} | {fmt(r['growth_rate'])} | {fmt(d, '{:+.4f}')} | "
                    f"{fmt(p, '{:.2f}')} | {fmt(R)} | {r['peak_node_midspan']} of {r['n_chord']} | "
                    f"{r['stop_reason']} t={r['t_reached']:.1f} | {r['wall_time']:.0f} |"
                )
    rs = sorted(
        [r for r in recs if r["item"] == "refine" and r["dt"] != 0.05],
        key=lambda r: (r["bc"], r["scheme"], r["n_chord"], -r["dt"]),
    )
    if rs:
        print("\nrefine, dt study")
        print("| bc | scheme | n | dt | growth rate | peak node | stop |")
        print("|---|---|---|---|---|---|---|")
        for r in rs:
            print(
                f"| {r['bc']} | {r['scheme']} | {r['n_chord']} | {r['dt']:g} | {fmt(r['growth_rate'])} | "
                f"{r['peak_node_midspan']} of {r['n_chord']} | {r['stop_reason']} t={r['t_reached']:.1f} |"
            )
    for item in ("sawtooth", "sawtooth_long"):
        rs = sorted(
            [r for r in recs if r["item"] == item], key=lambda r: (r["scheme"], r["n_chord"], -r["R1"])
        )
        if not rs:
            continue
        print(f"\n{item}: FFFF chi=1, T0 = 1.25 T0*")
        print(
            "| scheme | n | R1 | T0* | T0 | growth rate | stability | sign changes in t (peak / center) "
            "| peak node | midspan chord line at the end: sign changes / extrema "
            "| late half: rate, sign changes (center / peak) | stop |"
        )
        print("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rs:
            print(
                f"| {r['scheme']} | {r['n_chord']}x{r['n_span']} | {r['R1']:g} | {r['T0_star']:.4f} | "
                f"{r['T0']:.4f} | {fmt(r['growth_rate'])} | {r['stability']} | "
                f"{r['sign_changes_peak']} / {r['sign_changes_center']} | {r['peak_node_midspan']} | "
                f"{r.get('chord_sign_changes', '—')} / {r.get('chord_extrema', '—')} | "
                f"{late_txt(r)} | {r['stop_reason']} t={r['t_reached']:.1f} |"
            )
    for item in ("appendix", "appendix_long"):
        rs = sorted(
            [r for r in recs if r["item"] == item],
            key=lambda r: (r["R1"], -r["T0"], r["scheme"], r["n_chord"]),
        )
        if not rs:
            continue
        print(f"\n{item}: FFFF chi=1 nu=0, 20x40 unless stated, dt 0.05, symmetric sigma=1e-5")
        print(
            "| R1 | T0 | growth rate | fit window | stability | instability | growth frequency "
            "| sign changes t>1 (peak / center) | in fit window | late half: rate, sign changes "
            "(center / peak) | chord line at the end: sign changes / extrema | stop | wall s |"
        )
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rs:
            tag = "" if r["n_chord"] == 20 and r["n_span"] == 40 else f" {r['n_chord']}x{r['n_span']}"
            tag += "" if r["scheme"] == "cubic" else f" {r['scheme']}"
            tag += "" if r["dt"] == 0.05 else f" dt {r['dt']:g}"
            print(
                f"| {r['R1']:.4g}{tag} | 10^{r['log10_T0']:g} = {r['T0']:.4f} | "
                f"{fmt(r['growth_rate'])} | {r['growth_t0']:.1f}-{r['growth_t1']:.1f} | "
                f"{r['stability']} | {r['instability']} | {fmt(r['growth_frequency'])} | "
                f"{r['sign_changes_peak']} / {r['sign_changes_center']} | "
                f"{r.get('sign_changes_peak_window', '—')} / {r.get('sign_changes_center_window', '—')} | "
                f"{late_txt(r)} | {r.get('chord_sign_changes', '—')} / {r.get('chord_extrema', '—')} | "
                f"{r['stop_reason']} t={r['t_reached']:.1f} | {r['wall_time']:.0f} |"
            )
    rs = [r for r in recs if r["item"] == "threshold"]
    if rs:
        print("\nthreshold: linear divergence threshold T0* (solver.linear.divergence_threshold)")
        print("| bc | panels | scheme | T0* |")
        print("|---|---|---|---|")
        for r in rs:
            print(
                f"| {r['bc']} | {r['n_chord']}x{r['n_span']} | {r['scheme']} | {r['T0_star']:.4f} "
                f"= 10^{r['log10']:.3f} |"
            )


def main():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("threshold")
    s.add_argument("--bc", default="FFFF")
    s.add_argument("--n", nargs="+", default=["20x40"])
    s.add_argument("--scheme", nargs="+", default=["cubic_te"])
    s = sub.add_parser("appendix")
    s.add_argument("--R1", nargs="+", type=float, default=[1.0])
    s.add_argument("--log-T0", nargs="+", type=float, default=[-0.25, -0.3, -0.5])
    s.add_argument("--t-end", type=float, default=80.0)
    s.add_argument("--scheme", nargs=1, default=["cubic_te"])
    s.add_argument("--item", default="appendix", help="record name (appendix_long: a longer record)")
    s.add_argument("--n", default="20x40", help="panels n_chord x n_span (default: the paper's 20x40)")
    s.add_argument("--dt", type=float, default=0.05)
    s = sub.add_parser("refine")
    s.add_argument("--bc", default="FRFR", choices=list(REFINE))
    s.add_argument("--n", nargs="+", default=["12", "16", "20", "24"])
    s.add_argument("--scheme", nargs="+", default=["cubic_te"])
    s.add_argument("--dt", nargs="+", type=float, default=[0.05])
    s = sub.add_parser("sawtooth")
    s.add_argument("--R1", nargs="+", type=float, default=[1.0, 0.1])
    s.add_argument("--n", nargs="+", default=["12", "20"])
    s.add_argument("--scheme", nargs="+", default=["cubic_te"])
    s.add_argument("--t-end", type=float, default=60.0)
    s.add_argument("--item", default="sawtooth", help="record name (sawtooth_long: a longer record)")
    s = sub.add_parser("local")
    s.add_argument("--bc", default="FFFF", choices=list(REFINE))
    s.add_argument("--n", nargs="+", default=["16", "24"])
    s.add_argument("--scheme", nargs=1, default=["cubic_te"])
    s.add_argument("--t-end", type=float, default=7.0)
    sub.add_parser("table")
    a = p.parse_args()
    globals()["cmd_" + a.cmd](a)


if __name__ == "__main__":
    main()
