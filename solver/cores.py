"""The default thread count of `sphmix run` when NUMBA_NUM_THREADS is not set: the cores that other processes
leave free. Beside a process that keeps one core of two busy, a 2-thread run waits at the end of every parallel
loop for the thread that shares its core (at 50^2 it took 2.3x the 1-thread time; benchmarks/bench_load.py), so a
run takes only the free cores. The results do not depend on the thread count."""
import os
import time
from pathlib import Path

SAMPLE_SECONDS = 0.2  # how long /proc/stat is watched (this process sleeps meanwhile)


def _jiffies():
    """(total, idle + iowait) jiffies of all CPUs, from /proc/stat."""
    f = [int(v) for v in Path("/proc/stat").read_text().splitlines()[0].split()[1:]]
    return sum(f[:8]), f[3] + f[4]


def busy_cores(window=SAMPLE_SECONDS):
    """Cores that other processes kept busy over `window` seconds, or None without /proc/stat."""
    try:
        t0, i0 = _jiffies()
        time.sleep(window)
        t1, i1 = _jiffies()
    except (OSError, ValueError, IndexError):
        return None
    return (os.cpu_count() or 1) * (1.0 - (i1 - i0) / max(t1 - t0, 1))


def free_thread_count(limit, cpus, busy):
    """Threads for a run: the `cpus` less the cores `busy` takes (a core counts when over half busy), at least 1
    and at most `limit`; `limit` when the load is unknown (busy None)."""
    if busy is None:
        return max(1, limit)
    return max(1, min(limit, cpus - int(round(busy))))
