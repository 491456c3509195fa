"""mpi_pingpong: 2-rank mpi4py ping-pong; one-way time per message size, latency and bandwidth -> JSON.

Run under the MPI launcher (rule mpi_pingpong):  mpiexec -n 2 python mpi_pingpong.py --out X.json
Latency = one-way time of the smallest message; bandwidth = largest size / (its one-way time - latency).
Each size: the fastest of 5 time-boxed rounds (0.25 s each at most), so the whole run takes a few seconds.
"""
import argparse
import json
import platform
import time

import numpy as np
from mpi4py import MPI


def one_way_time(comm, size, repeats, budget_s=0.25):
    """Fastest of 5 rounds (after a warm-up round) of round-trip time / 2 for `size` bytes between ranks 0 and 1.

    A round stops after `repeats` trips or `budget_s` seconds, whichever comes first: rank 0 decides and
    flags the last trip in the message's first byte, so a loaded machine cannot stretch the measurement.
    The minimum, not the median: on a shared machine the fastest round is the closest to the network's cost.
    """
    rank = comm.Get_rank()
    buf = np.zeros(max(size, 1), dtype=np.uint8)
    rounds = []
    for _ in range(6):
        comm.Barrier()
        t0, trips = time.perf_counter(), 0
        while True:
            if rank == 0:
                trips += 1
                buf[0] = 1 if trips >= repeats or time.perf_counter() - t0 > budget_s else 0
                comm.Send([buf, size, MPI.BYTE], dest=1, tag=7)
                comm.Recv([buf, size, MPI.BYTE], source=1, tag=7)
                if trips >= repeats or buf[0] == 1:
                    break
            elif rank == 1:
                comm.Recv([buf, size, MPI.BYTE], source=0, tag=7)
                last = buf[0] == 1
                comm.Send([buf, size, MPI.BYTE], dest=0, tag=7)
                if last:
                    break
            else:
                break
        if rank == 0:
            rounds.append((time.perf_counter() - t0) / (2 * trips))
    return float(min(rounds[1:])) if rounds else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--sizes", type=int, nargs="+", required=True)
    ap.add_argument("--repeats", type=int, default=500)
    ap.add_argument("--launcher", default="")
    a = ap.parse_args()
    comm = MPI.COMM_WORLD
    if comm.Get_size() < 2:
        raise SystemExit("mpi_pingpong: needs 2 ranks (run it under mpiexec -n 2)")
    sizes = sorted(set(a.sizes))
    times = [one_way_time(comm, s, a.repeats) for s in sizes]
    if comm.Get_rank() == 0:
        latency = times[0]
        # the largest message's time beyond the latency; if noise makes it no larger, its plain rate
        extra = times[-1] - latency
        bandwidth = sizes[-1] / (extra if extra > 0.1 * times[-1] else times[-1])
        record = {
            "ranks": comm.Get_size(),
            "launcher": a.launcher,
            "mpi_library": MPI.Get_library_version().replace("\0", "").splitlines()[0].strip(),
            "host": platform.node(),
            "sizes_bytes": sizes,
            "one_way_s": times,
            "latency_s": latency,
            "bandwidth_bytes_per_s": bandwidth,
        }
        with open(a.out, "w") as fh:
            json.dump(record, fh, indent=1)
        print(json.dumps(record, indent=1))


if __name__ == "__main__":
    main()
