"""Does a run killed right after a checkpoint resume to the uninterrupted result, bit for bit?

Without SLURM (the cluster test found it there first): runs the cluster test's long case through
the CLI uninterrupted, then again killed (SIGTERM) just after its checkpoint at t >= T_KILL and
resumed, with one numba thread like a simulate job, and compares the two stores variable by
variable (wall_step excepted).

    python tests/cluster/repro_resume.py [T_KILL=1075] [workdir=/tmp/mf-resume]

Seen on 2026-12-15 (commit 1b0699d's solver; fixed since: the last fluid evaluation, about which the
refactored large-deflection Jacobian is built, is now in the checkpoint; tests/test_stepper.py::
test_coupled_resume_at_large_deflection_is_bit_for_bit): T_KILL 1075 or 1100 -> r, z_center, energies, lift,
iterations, residual differ from there on (rel. 1e-7; n_iterations 43451 vs 43449); the
uninterrupted CLI run equals the workflow's store bit for bit.
"""

import os
import pickle
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from solver.store import WALL_ATTRS, store_differences

T_KILL = float(sys.argv[1]) if len(sys.argv) > 1 else 1075.0
WD = Path(sys.argv[2] if len(sys.argv) > 2 else "/tmp/mf-resume")
CASE = [
    "n_chord=10",
    "n_span=10",
    "t_end=1500.0",
    "wake_length=20.0",
    "output_every=20",
    "checkpoint_every=500",
    "R1=0.3",
    "T0=0.3",
]
ENV = {**os.environ, "NUMBA_NUM_THREADS": "1"}


def run(out):
    return [sys.executable, "-m", "solver", "run", *CASE, "--quiet", "--out", str(out)]


def main():
    shutil.rmtree(WD, ignore_errors=True)
    WD.mkdir(parents=True)
    plain, resumed = WD / "plain.zarr", WD / "resumed.zarr"
    p_plain = subprocess.Popen(run(plain), env=ENV)
    p = subprocess.Popen(run(resumed), env=ENV)
    ckpt = Path(str(resumed) + ".ckpt")
    while p.poll() is None:
        try:
            t = pickle.loads(ckpt.read_bytes())["out"]["t"][-1]
        except Exception:
            t = -1.0
        if t >= T_KILL:
            p.send_signal(signal.SIGTERM)
            p.wait()
            print(f"killed after the checkpoint at t = {t}")
            break
        time.sleep(0.1)
    else:
        sys.exit("the run ended before the kill point")
    subprocess.run(run(resumed), env=ENV, check=True)
    p_plain.wait()
    bad = store_differences(resumed, plain, ignore_attrs=WALL_ATTRS | {"resumed_from"})
    for d in bad:
        print(d)
    print("resumed == uninterrupted, bit for bit" if not bad else f"{len(bad)} fields differ")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
