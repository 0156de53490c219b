"""A real single-node SLURM cluster on this machine, for tests/cluster (Debian/Ubuntu, as root).

``single_node_slurm()`` (a context manager) installs ``slurm-wlm``, ``slurmdbd``, ``munge`` and
``mariadb-server`` with apt if they are missing, then starts everything privately under a fresh
state directory, without systemd and without touching /etc:

- ``munged`` on its own socket and key;
- ``mariadbd`` on its own data directory, 127.0.0.1:<port> (the accounting database);
- ``slurmdbd`` (accounting store: the executor plugin polls job states with ``sacct``);
- ``slurmctld`` and ``slurmd`` with one node of 2 CPUs in a partition named as in
  workflow/profiles/slurm (``standard``), ``cons_tres`` with CPU and memory as consumables;

and yields the environment (``SLURM_CONF`` pointing at the generated slurm.conf) that the SLURM
clients (sbatch, sacct, ...) need. On exit every daemon it started is stopped (by pid) and the
state directory removed. ``SlurmUnavailable`` says why a cluster cannot be brought up here.

Standalone: ``python tests/cluster/slurm_cluster.py`` brings the cluster up and opens a shell with
the environment set (``exit`` tears it down).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PARTITION = "standard"  # = default-resources slurm_partition of workflow/profiles/slurm
ACCOUNT = "flutter"
NODE_CPUS = 2
NODE_MEM_MB = 6000
PACKAGES = ["slurm-wlm", "slurmdbd", "munge", "mariadb-server"]
BINARIES = ["munged", "mariadbd", "mariadb-install-db", "slurmdbd", "slurmctld", "slurmd",
            "sbatch", "sacct", "sacctmgr", "sinfo"]


class SlurmUnavailable(RuntimeError):
    """SLURM cannot be brought up on this machine (the message says why)."""


def _which(name):
    return shutil.which(name) or shutil.which(name, path="/usr/sbin:/usr/bin:/sbin:/bin")


def ensure_installed(log=print):
    """The Debian packages, installed with apt-get when a binary is missing."""
    if os.geteuid() != 0:
        raise SlurmUnavailable("needs root (to start munged, slurmctld, slurmd, slurmdbd, mariadbd)")
    missing = [b for b in BINARIES if _which(b) is None]
    if not missing:
        return
    if _which("apt-get") is None:
        raise SlurmUnavailable(f"missing {missing} and no apt-get to install {PACKAGES}")
    log(f"installing {PACKAGES} (missing: {missing})")
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    for cmd in (["apt-get", "update", "-q"], ["apt-get", "install", "-y", "-q", *PACKAGES]):
        r = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if r.returncode != 0:
            raise SlurmUnavailable(f"{' '.join(cmd)} failed: {r.stderr[-2000:]}")
    missing = [b for b in BINARIES if _which(b) is None]
    if missing:
        raise SlurmUnavailable(f"still missing after apt-get install: {missing}")


def _free_ports(n):
    socks, ports = [], []
    for _ in range(n):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        socks.append(s)
        ports.append(s.getsockname()[1])
    for s in socks:
        s.close()
    return ports


def _wait(pred, timeout, what, logs=()):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if pred():
            return
        time.sleep(0.5)
    tails = "\n".join(f"--- {p}:\n{Path(p).read_text(errors='replace')[-3000:]}"
                      for p in logs if Path(p).exists())
    raise SlurmUnavailable(f"{what} did not come up within {timeout} s\n{tails}")


def _ok(cmd, env):
    return subprocess.run(cmd, env=env, capture_output=True, text=True).returncode == 0


class _Daemons:
    """Processes started here, stopped by pid (newest first)."""

    def __init__(self):
        self.procs = []  # (name, Popen or pid file)

    def start(self, name, cmd, env, log):
        fh = open(log, "ab")
        p = subprocess.Popen(cmd, env=env, stdout=fh, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, start_new_session=True)
        self.procs.append((name, p))
        return p

    def stop(self):
        for name, p in reversed(self.procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait(5)
        self.procs.clear()


def _write(path, text, mode=0o644):
    path = Path(path)
    path.write_text(text)
    path.chmod(mode)
    return path


@contextlib.contextmanager
def single_node_slurm(log=print, keep=False):
    """Bring up munge + MariaDB + slurmdbd + slurmctld + slurmd; yield a dict with ``env`` (to
    run SLURM clients and snakemake with), ``dir`` (state directory), ``node``, ``partition``,
    ``account`` and ``versions``. Everything is stopped and removed on exit."""
    ensure_installed(log)
    root = Path(tempfile.mkdtemp(prefix="mf-slurm-"))
    root.chmod(0o755)
    d = _Daemons()
    node = socket.gethostname().split(".")[0]
    dbport, dbdport, ctldport, slurmdport = _free_ports(4)
    env = {**os.environ, "SLURM_CONF": str(root / "slurm.conf")}
    for k in [k for k in env if k.startswith(("SLURM_", "SBATCH_", "SRUN_", "SALLOC_"))]:
        if k != "SLURM_CONF":
            env.pop(k)
    try:
        # ----- munge: own key and socket ---------------------------------------------------
        key = root / "munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        msock = root / "munge.sock"
        d.start("munged", [_which("munged"), "--foreground", "--force", f"--socket={msock}",
                           f"--key-file={key}", f"--pid-file={root / 'munged.pid'}",
                           f"--seed-file={root / 'munge.seed'}", f"--log-file={root / 'munged.log'}"],
                env, root / "munged.out")
        _wait(msock.exists, 20, "munged", [root / "munged.log", root / "munged.out"])

        # ----- MariaDB: own data directory, TCP on 127.0.0.1 -------------------------------
        db = root / "mysql"
        r = subprocess.run([_which("mariadb-install-db"), f"--datadir={db}", "--user=root",
                            "--auth-root-authentication-method=socket", "--skip-test-db"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise SlurmUnavailable(f"mariadb-install-db failed: {r.stderr[-2000:]}")
        dbsock = root / "mysql.sock"
        d.start("mariadbd", [_which("mariadbd"), "--no-defaults", f"--datadir={db}", "--user=root",
                             f"--socket={dbsock}", f"--port={dbport}", "--bind-address=127.0.0.1",
                             f"--pid-file={root / 'mariadbd.pid'}", "--innodb-buffer-pool-size=256M", "--innodb-lock-wait-timeout=900",
                             f"--log-error={root / 'mariadbd.log'}"],
                env, root / "mariadbd.out")
        mysql = [_which("mariadb") or _which("mysql"), "--no-defaults", f"--socket={dbsock}", "-uroot"]
        _wait(lambda: _ok([*mysql, "-e", "select 1"], env), 60, "mariadbd", [root / "mariadbd.log"])
        pw = os.urandom(8).hex()
        sql = (f"CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY '{pw}';"
               f"CREATE USER 'slurm'@'localhost' IDENTIFIED BY '{pw}';"
               "GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';"
               "GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost'; FLUSH PRIVILEGES;")
        r = subprocess.run([*mysql, "-e", sql], capture_output=True, text=True)
        if r.returncode != 0:
            raise SlurmUnavailable(f"creating the accounting database user failed: {r.stderr}")

        # ----- slurmdbd ---------------------------------------------------------------------
        _write(root / "slurmdbd.conf", f"""\
AuthType=auth/munge
AuthInfo=socket={msock}
DbdHost=localhost
DbdAddr=127.0.0.1
DbdPort={dbdport}
SlurmUser=root
LogFile={root / 'slurmdbd.log'}
PidFile={root / 'slurmdbd.pid'}
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort={dbport}
StorageUser=slurm
StoragePass={pw}
StorageLoc=slurm_acct_db
DebugLevel=info
""", mode=0o600)
        # ----- slurm.conf: one node, the profile's partition ------------------------------------
        _write(root / "slurm.conf", f"""\
ClusterName=mfcluster
SlurmctldHost={node}(127.0.0.1)
SlurmctldPort={ctldport}
SlurmdPort={slurmdport}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={msock}
CredType=cred/munge
StateSaveLocation={root / 'ctld'}
SlurmdSpoolDir={root / 'slurmd'}
SlurmctldPidFile={root / 'slurmctld.pid'}
SlurmdPidFile={root / 'slurmd.pid'}
SlurmctldLogFile={root / 'slurmctld.log'}
SlurmdLogFile={root / 'slurmd.log'}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
# time limits are enforced every 30 s (PERIODIC_TIMEOUT); SIGTERM, then SIGKILL after KillWait
KillWait=10
OverTimeLimit=0
MinJobAge=600
InactiveLimit=0
SlurmctldTimeout=60
SlurmdTimeout=60
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort={dbdport}
# the munge socket for slurmdbd connections (AuthInfo does not apply to them)
AccountingStoragePass={msock}
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=2
JobCompType=jobcomp/none
AccountingStoreFlags=job_comment
NodeName={node} NodeAddr=127.0.0.1 CPUs={NODE_CPUS} RealMemory={NODE_MEM_MB} State=UNKNOWN
PartitionName={PARTITION} Nodes={node} Default=YES MaxTime=INFINITE State=UP
""")
        (root / "ctld").mkdir()
        (root / "slurmd").mkdir()
        # slurmdbd.conf lives next to SLURM_CONF (slurmdbd finds it there)
        d.start("slurmdbd", [_which("slurmdbd"), "-D"], env, root / "slurmdbd.out")
        _wait(lambda: _ok([_which("sacctmgr"), "-n", "list", "cluster"], env), 60, "slurmdbd",
              [root / "slurmdbd.log", root / "slurmdbd.out"])
        sacctmgr = [_which("sacctmgr"), "-i"]
        for cmd in (["add", "cluster", "mfcluster"], ["add", "account", ACCOUNT, "Cluster=mfcluster"],
                    ["add", "user", "root", f"Account={ACCOUNT}", "Cluster=mfcluster"]):
            r = subprocess.run([*sacctmgr, *cmd], env=env, capture_output=True, text=True)
            if r.returncode != 0 and "Nothing new added" not in r.stdout + r.stderr:
                raise SlurmUnavailable(f"sacctmgr {' '.join(cmd)} failed: {r.stdout}{r.stderr}")
        d.start("slurmctld", [_which("slurmctld"), "-D", "-i"], env, root / "slurmctld.out")
        _wait(lambda: _ok([_which("scontrol"), "ping"], env), 60, "slurmctld",
              [root / "slurmctld.log", root / "slurmctld.out"])
        d.start("slurmd", [_which("slurmd"), "-D", "-N", node], env, root / "slurmd.out")

        def node_idle():
            r = subprocess.run([_which("sinfo"), "-h", "-N", "-o", "%t"], env=env,
                               capture_output=True, text=True)
            return r.stdout.strip() == "idle"

        _wait(node_idle, 60, f"node {node} (idle in sinfo)", [root / "slurmd.log", root / "slurmctld.log"])
        ver = subprocess.run([_which("sinfo"), "-V"], env=env, capture_output=True, text=True).stdout.strip()
        log(f"SLURM up: {ver}, node {node} ({NODE_CPUS} CPUs, {NODE_MEM_MB} MB), partition "
            f"{PARTITION}, accounting via slurmdbd + MariaDB; state in {root}")
        yield {"env": env, "dir": root, "node": node, "partition": PARTITION, "account": ACCOUNT,
               "versions": {"slurm": ver}}
    finally:
        d.stop()
        if not keep:
            shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    try:
        with single_node_slurm() as c:
            print("SLURM_CONF=" + c["env"]["SLURM_CONF"] + "; `exit` tears the cluster down")
            subprocess.run([os.environ.get("SHELL", "/bin/bash")], env=c["env"])
    except SlurmUnavailable as e:
        sys.exit(f"SLURM unavailable: {e}")
