"""The machine a benchmark runs on: what it is, how busy it is, and what code it runs.

* cpu_busy / wait_idle: the busy share of all CPUs (from /proc/stat) and a wait for it to drop;
* OtherLoad: the share of the CPUs that other processes used during a block;
* machine_info / loadavg / solver_source_hash: what is recorded with the results.
"""
import datetime
import os
import platform
import resource
import subprocess
import time
from pathlib import Path

from _config import ROOT, log

IDLE_THRESHOLD = 0.15  # busy share of all CPUs under which the machine counts as idle


def _proc_stat():
    """(total, idle) jiffies of all CPUs."""
    f = [int(v) for v in Path("/proc/stat").read_text().splitlines()[0].split()[1:]]
    return sum(f[:8]), f[3] + (f[4] if len(f) > 4 else 0)


def cpu_busy(window=2.0):
    """Fraction of all CPUs busy over `window` seconds (from /proc/stat), or None."""
    try:
        t0, i0 = _proc_stat()
        time.sleep(window)
        t1, i1 = _proc_stat()
    except (OSError, ValueError, IndexError):
        return None
    return 1.0 - (i1 - i0) / max(t1 - t0, 1)


def wait_idle(max_wait, threshold=IDLE_THRESHOLD):
    """Wait (up to max_wait seconds) until the machine is idle; returns the last busy fraction."""
    t0 = time.time()
    busy = cpu_busy()
    while busy is not None and busy > threshold and time.time() - t0 < max_wait:
        log(f"machine {100 * busy:.0f}% busy; waiting for it to go idle ({time.time() - t0:.0f} of {max_wait:.0f} s)")
        time.sleep(10)
        busy = cpu_busy()
    return busy


class OtherLoad:
    """Share of the machine's CPU time that other processes used during a block: all busy CPU time from
    /proc/stat minus this process's own (or, with children=True, its finished children's) CPU time."""

    def __init__(self, children=False):
        self.children = children
        self.other = None

    def _own(self):
        if self.children:
            r = resource.getrusage(resource.RUSAGE_CHILDREN)
            return r.ru_utime + r.ru_stime
        return time.process_time()

    def __enter__(self):
        try:
            self.s0 = _proc_stat()
        except (OSError, ValueError, IndexError):
            self.s0 = None
        self.c0 = self._own()
        self.t0 = time.perf_counter()
        return self

    def __exit__(self, *exc):
        wall = time.perf_counter() - self.t0
        own = self._own() - self.c0
        if self.s0 is None or wall < 0.2:  # /proc/stat counts in 10 ms ticks: too short to tell
            return False
        s1 = _proc_stat()
        tick = os.sysconf("SC_CLK_TCK")
        busy = ((s1[0] - self.s0[0]) - (s1[1] - self.s0[1])) / tick
        self.other = min(1.0, max(0.0, (busy - own) / (wall * (os.cpu_count() or 1))))
        return False


def machine_info(python):
    """CPU model and count, platform, the versions `python` imports, the git commit and date."""
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass

    def git(*a):
        try:
            return subprocess.run(["git", *a], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                  text=True, timeout=30).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    vers = subprocess.run([python, "-c", "import numba, numpy, platform; print(numba.__version__, "
                           "numpy.__version__, platform.python_version())"], stdout=subprocess.PIPE, text=True,
                          timeout=300).stdout.split()
    return {"cpu_model": cpu, "logical_cpus": os.cpu_count(), "platform": platform.platform(),
            "python": vers[2] if len(vers) > 2 else "", "numba": vers[0] if vers else "",
            "numpy": vers[1] if len(vers) > 1 else "", "python_executable": python,
            "git_commit": git("rev-parse", "HEAD"), "git_solver_dirty": bool(git("status", "--porcelain", "--", "solver")),
            "git_tree_dirty": bool(git("status", "--porcelain")),
            "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}


def loadavg():
    try:
        f = Path("/proc/loadavg").read_text().split()
        return {"1min": float(f[0]), "5min": float(f[1]), "running": f[3]}
    except OSError:
        return None


def solver_source_hash():
    """sha256 over the solver's Python sources (what a worker actually imported, if nobody edits mid-run)."""
    import hashlib

    h = hashlib.sha256()
    for f in sorted((ROOT / "solver").rglob("*.py")):
        h.update(str(f.relative_to(ROOT)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()
