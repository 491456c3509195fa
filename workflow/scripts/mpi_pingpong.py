"""mpi_pingpong: 2-rank mpi4py ping-pong; one-way time per message size, latency and bandwidth -> JSON.

Run under the MPI launcher (rule mpi_pingpong):  mpiexec -n 2 python mpi_pingpong.py --out X.json
Latency = one-way time of the smallest message; bandwidth = largest size / (its one-way time - latency).
"""
import argparse
import json
import platform
import time

import numpy as np
from mpi4py import MPI


def one_way_time(comm, size, repeats):
    """Median over 5 rounds of (round-trip time / 2) for a message of `size` bytes between ranks 0 and 1."""
    rank = comm.Get_rank()
    buf = np.zeros(size, dtype=np.uint8)
    rounds = []
    for _ in range(6):  # the first round warms up
        comm.Barrier()
        t0 = time.perf_counter()
        for _ in range(repeats):
            if rank == 0:
                comm.Send([buf, MPI.BYTE], dest=1, tag=7)
                comm.Recv([buf, MPI.BYTE], source=1, tag=7)
            elif rank == 1:
                comm.Recv([buf, MPI.BYTE], source=0, tag=7)
                comm.Send([buf, MPI.BYTE], dest=0, tag=7)
        rounds.append((time.perf_counter() - t0) / (2 * repeats))
    return float(np.median(rounds[1:]))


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
    # fewer round trips for large messages: about 4 MB moved per size and round, at least 5 trips
    times = [one_way_time(comm, s, max(5, min(a.repeats, (4 << 20) // s))) for s in sizes]
    if comm.Get_rank() == 0:
        latency = times[0]
        bandwidth = sizes[-1] / max(times[-1] - latency, 1e-12)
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
