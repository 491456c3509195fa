"""Ranks: a communicator (serial or MPI), the block decomposition of Section 2.12 and the ghost (halo) exchange.

The domain is cut into px x py rectangular blocks; each rank owns the particles inside its block. Before a rate
evaluation every rank receives ghost copies of the particles within the ghost margin S h (1+skin) of its block
edges (S h the kernel support, 2h or 3h) from the up to 8 neighbouring blocks; a periodic edge is only a
neighbour relation with a shift of one period, so one rank with periodic edges sends ghosts to itself (DESIGN:
ghosts unify periodicity and MPI).
Particles that leave their block migrate to the owner at each rebuild.

A single-process run uses SerialComm and never imports mpi4py.
"""
import math
import os
import time

import numpy as np

from .errors import InputError
from .jit import njit

# environment variables set by mpiexec / srun launchers
LAUNCHER_SIZE_VARS = ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS")
LAUNCHER_VARS = LAUNCHER_SIZE_VARS + ("PMIX_RANK", "PMI_RANK")
# the 8 neighbour directions (ox, oy); a message in direction d arrives at the neighbour as incoming d
DIRECTIONS = tuple((ox, oy) for oy in (-1, 0, 1) for ox in (-1, 0, 1) if (ox, oy) != (0, 0))


class SerialComm:
    rank = 0
    size = 1
    is_root = True

    def sum(self, a):
        return a

    def max(self, a):
        return a

    def gather(self, obj):
        return [obj]

    def bcast(self, obj):
        return obj


class MPIComm:
    """The few collectives the solver needs, over mpi4py's COMM_WORLD."""

    def __init__(self, mpi):
        self.MPI = mpi
        self.c = mpi.COMM_WORLD
        self.rank = self.c.Get_rank()
        self.size = self.c.Get_size()
        self.is_root = self.rank == 0

    def _reduce(self, a, op):
        if np.isscalar(a):
            return float(self.c.allreduce(float(a), op=op))
        a = np.ascontiguousarray(a, dtype=np.float64)
        out = np.empty_like(a)
        self.c.Allreduce(a, out, op=op)
        return out

    def sum(self, a):
        return self._reduce(a, self.MPI.SUM)

    def max(self, a):
        return self._reduce(a, self.MPI.MAX)

    def gather(self, obj):
        return self.c.gather(obj, root=0)

    def bcast(self, obj):
        return self.c.bcast(obj, root=0)


def rank_invariant_sum(comm, values):
    """The sum of `values` over every rank, the same to the last bit for any rank count and block layout: each value
    is rounded to a multiple u = 2^-30 of the global max |value| (rounded up to a power of two), so every partial sum
    is an integer multiple of u below 2^53 u (for up to 2^23 values) and float64 adds them exactly."""
    m = float(comm.max(float(np.max(np.abs(values), initial=0.0))))
    if m == 0.0:
        return 0.0
    u = 2.0 ** (math.ceil(math.log2(m)) - 30)
    return float(comm.sum(float(np.sum(np.rint(values / u))))) * u


def launched_size():
    """Rank count announced by an MPI launcher, 1 when there is none."""
    for k in LAUNCHER_SIZE_VARS:
        if os.environ.get(k, "").isdigit():
            return int(os.environ[k])
    return 1


_WORLD = None


def world():
    """SerialComm unless the process was started by an MPI launcher (or SPHMIX_MPI=1)."""
    global _WORLD
    if _WORLD is not None:
        return _WORLD
    want = os.environ.get("SPHMIX_MPI", "")
    under_launcher = any(k in os.environ for k in LAUNCHER_VARS)
    if want == "0" or (not under_launcher and want != "1"):
        _WORLD = SerialComm()
        return _WORLD
    try:
        from mpi4py import MPI
    except ImportError:
        n = launched_size()
        if n > 1 or want == "1":
            raise InputError(f"started as one of {n} MPI ranks but mpi4py is not installed "
                             f"(run bash .ci/setup, or pip install mpi4py)") from None
        _WORLD = SerialComm()
        return _WORLD
    comm = MPIComm(MPI)
    _WORLD = comm if comm.size > 1 else SerialComm()
    return _WORLD


# ---------------------------------------------------------------------------------------------- decomposition
def parse_decomposition(text, size):
    """'auto' or 'PXxPY' -> (px, py) or None for auto; px * py must equal the rank count."""
    if text == "auto":
        return None
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.isdigit() and int(p) > 0 for p in parts):
        raise InputError(f"decomposition: expected 'auto' or PXxPY such as 2x1, got {text!r}")
    px, py = int(parts[0]), int(parts[1])
    if px * py != size:
        raise InputError(f"decomposition: {px}x{py} needs {px * py} ranks, but the run has {size}")
    return px, py


def choose_blocks(size, lx, ly):
    """The px x py = size grid whose blocks have the shortest perimeter (least ghost traffic); ties -> more px."""
    best = None
    for px in range(1, size + 1):
        if size % px:
            continue
        py = size // px
        score = (lx / px + ly / py, -px)
        if best is None or score < best[0]:
            best = (score, (px, py))
    return best[1]


@njit(cache=True)
def owner_of(x, y, n, x0, wx, px, y0, wy, py, out):
    """Block (rank) of each particle; edge blocks extend to infinity, a NaN position stays with its rank (-1)."""
    for i in range(n):
        if not (math.isfinite(x[i]) and math.isfinite(y[i])):
            out[i] = -1
            continue
        bx = int(math.floor((x[i] - x0) / wx))
        by = int(math.floor((y[i] - y0) / wy))
        bx = min(max(bx, 0), px - 1)
        by = min(max(by, 0), py - 1)
        out[i] = by * px + bx


@njit(cache=True)
def select_edge(x, y, n, ox, oy, xlo, xhi, ylo, yhi, margin, out):
    """Indices of owned particles within `margin` of the block edge(s) facing direction (ox, oy)."""
    k = 0
    for i in range(n):
        if ox == 1 and not x[i] >= xhi - margin:
            continue
        if ox == -1 and not x[i] < xlo + margin:
            continue
        if oy == 1 and not y[i] >= yhi - margin:
            continue
        if oy == -1 and not y[i] < ylo + margin:
            continue
        out[k] = i
        k += 1
    return k


class Domain:
    """This rank's block, its neighbours and the ghost exchange.

    bounds = (x0, x1, y0, y1) is the box that is cut into blocks: the periodic length in a periodic direction,
    the fluid region plus walls in a walled one (there the edge blocks extend to infinity)."""

    def __init__(self, comm, blocks, bounds, periodic, margin):
        self.comm = comm
        self.px, self.py = blocks
        self.x0, self.x1, self.y0, self.y1 = bounds
        self.lx, self.ly = self.x1 - self.x0, self.y1 - self.y0
        self.wx, self.wy = self.lx / self.px, self.ly / self.py
        self.periodic = periodic
        self.margin = margin
        for p, w, name in ((self.px, self.wx, "x"), (self.py, self.wy, "y")):
            if p > 1 and w < margin:
                raise InputError(f"decomposition {self.px}x{self.py}: blocks are {w:.4g} wide in {name}, narrower "
                                 f"than the ghost margin (kernel support x (1+skin)) = {margin:.4g}; use fewer ranks")
        r = comm.rank
        self.bx, self.by = r % self.px, r // self.px
        inf = math.inf
        self.xlo = self.x0 + self.bx * self.wx if (self.bx > 0 or periodic[0]) else -inf
        self.xhi = (self.x0 + (self.bx + 1) * self.wx if self.bx < self.px - 1 else self.x1) \
            if (self.bx < self.px - 1 or periodic[0]) else inf
        self.ylo = self.y0 + self.by * self.wy if (self.by > 0 or periodic[1]) else -inf
        self.yhi = (self.y0 + (self.by + 1) * self.wy if self.by < self.py - 1 else self.y1) \
            if (self.by < self.py - 1 or periodic[1]) else inf
        # per direction d: (target rank, shift x, shift y) of outgoing messages; incoming d comes from -d
        self.links = [self._neighbour(ox, oy) for ox, oy in DIRECTIONS]
        self.sources = [self._neighbour(-ox, -oy) for ox, oy in DIRECTIONS]
        self.send_idx = [np.zeros(0, np.int64) for _ in DIRECTIONS]
        self.recv_count = [0] * len(DIRECTIONS)
        self.recv_offset = [0] * len(DIRECTIONS)
        self.n_ghost = 0
        self.comm_bytes = 0
        self.comm_messages = 0
        self.comm_time = 0.0

    @property
    def label(self):
        return f"{self.px}x{self.py}"

    def _neighbour(self, ox, oy):
        bx, by = self.bx + ox, self.by + oy
        sx = sy = 0.0
        if bx < 0 or bx >= self.px:
            if not self.periodic[0]:
                return None
            sx = -ox * self.lx  # crossing the periodic edge: the ghost appears one period away
            bx %= self.px
        if by < 0 or by >= self.py:
            if not self.periodic[1]:
                return None
            sy = -oy * self.ly
            by %= self.py
        return by * self.px + bx, sx, sy

    def owners(self, x, y, n):
        out = np.empty(n, np.int64)
        owner_of(x, y, n, self.x0, self.wx, self.px, self.y0, self.wy, self.py, out)
        return out

    # ------------------------------------------------------------------ halo
    def build_halo(self, x, y, n):
        """Send lists for the current owned positions; exchanges the counts. Returns the ghost count."""
        t0 = time.perf_counter()
        scratch = np.empty(n, np.int64)
        for d, (ox, oy) in enumerate(DIRECTIONS):
            if self.links[d] is None:
                self.send_idx[d] = np.zeros(0, np.int64)
                continue
            k = select_edge(x, y, n, ox, oy, self.xlo, self.xhi, self.ylo, self.yhi, self.margin, scratch)
            self.send_idx[d] = scratch[:k].copy()
        counts = self._exchange([np.array([[float(len(s))]]) for s in self.send_idx], 1, [1] * len(DIRECTIONS))
        self.recv_count = [int(c[0, 0]) if c is not None else 0 for c in counts]
        off = 0
        for d in range(len(DIRECTIONS)):
            self.recv_offset[d] = off
            off += self.recv_count[d]
        self.n_ghost = off
        self.comm_time += time.perf_counter() - t0
        return off

    def update(self, n_real, fields, shifted=()):
        """Copy `fields` (arrays over owned + ghost slots) of the send lists into the neighbours' ghost slots;
        fields named by index in `shifted` are x (0) / y (1) positions and get the periodic shift."""
        t0 = time.perf_counter()
        bufs = []
        for d in range(len(DIRECTIONS)):
            link = self.links[d]
            if link is None:
                bufs.append(None)
                continue
            idx = self.send_idx[d]
            buf = np.empty((len(fields), idx.shape[0]))
            for r, f in enumerate(fields):
                buf[r] = f[idx]
                axis = shifted[r] if r < len(shifted) else None
                if axis == "x" and link[1] != 0.0:
                    buf[r] += link[1]
                elif axis == "y" and link[2] != 0.0:
                    buf[r] += link[2]
            bufs.append(buf)
        got = self._exchange(bufs, len(fields), self.recv_count)
        for d in range(len(DIRECTIONS)):
            if got[d] is None or not self.recv_count[d]:
                continue
            a = n_real + self.recv_offset[d]
            b = a + self.recv_count[d]
            for r, f in enumerate(fields):
                f[a:b] = got[d][r]
        self.comm_time += time.perf_counter() - t0

    def _exchange(self, bufs, rows, counts):
        """bufs[d] (rows x count) travels in direction d; returns the incoming buffer of each direction,
        counts[d] columns each. A message to this rank itself is the buffer."""
        got = [None] * len(DIRECTIONS)
        me = self.comm.rank
        reqs = []
        for d in range(len(DIRECTIONS)):
            src = self.sources[d]
            if src is None:
                continue
            if src[0] == me:
                got[d] = bufs[d]
            else:
                got[d] = np.empty((rows, counts[d]))
                reqs.append(self.comm.c.Irecv(got[d], source=src[0], tag=d))
        for d in range(len(DIRECTIONS)):
            link = self.links[d]
            if link is None or link[0] == me:
                continue
            buf = np.ascontiguousarray(bufs[d])
            reqs.append(self.comm.c.Isend(buf, dest=link[0], tag=d))
            self.comm_bytes += buf.nbytes
            self.comm_messages += 1
        if reqs:
            self.comm.MPI.Request.Waitall(reqs)
        return got

    # ------------------------------------------------------------------ migration
    def migrate(self, arrays, n):
        """Send the owned particles (0..n-1) that left this block to their owners (collective). `arrays` are
        the per-particle fields, x and y first. Returns the indices of the particles that stay and the arrivals
        (one row per particle, one column per field); the caller compacts and appends."""
        t0 = time.perf_counter()
        c = self.comm
        own = self.owners(arrays[0], arrays[1], n)
        own[own < 0] = c.rank
        leave = own != c.rank
        k = int(np.count_nonzero(leave))
        order = np.argsort(own[leave], kind="stable")
        idx = np.flatnonzero(leave)[order]
        nf = len(arrays)
        send = np.empty((k, nf))
        for r, a in enumerate(arrays):
            send[:, r] = a[idx]
        counts = np.bincount(own[idx], minlength=c.size).astype(np.int64)
        rcounts = np.empty_like(counts)
        c.c.Alltoall(counts, rcounts)
        sdis = np.concatenate(([0], np.cumsum(counts)[:-1])) * nf
        rdis = np.concatenate(([0], np.cumsum(rcounts)[:-1])) * nf
        recv = np.empty((int(rcounts.sum()), nf))
        c.c.Alltoallv([send, counts * nf, sdis, c.MPI.DOUBLE], [recv, rcounts * nf, rdis, c.MPI.DOUBLE])
        self.comm_bytes += send.nbytes
        self.comm_messages += int(np.count_nonzero(counts))
        self.comm_time += time.perf_counter() - t0
        return np.flatnonzero(~leave), recv
