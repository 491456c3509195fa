"""Cell-linked list (Section 2.11) and periodic ghost particles.

Particles 0..n_real-1 are owned; ghost copies (of particles near a periodic edge or on a neighbouring rank,
see solver/parallel.py) are appended after them. The thesis uses cells of side 2h and a 3x3 stencil; we use
cells of side S h (1 + skin) / REACH and a (2 REACH + 1)^2 stencil, S h the kernel support (2h; 3h for the
quintic spline, solver.kernels.kernel_support): with S = 2, REACH = 2 and skin 0.2 the candidate area is 36 h^2
instead of 52 h^2 for the 18 h^2 of the list radius 2.4 h. The skin lets a list built at one position serve later
evaluations as long as no two particles have approached by more than skin*S h (each moved at most skin*S h/2)
since the build.
Owned particles are counting-sorted by cell (so neighbours are close in memory); the cell list indexes both
owned and ghost particles through ``cell_order``.

The pair loops walk a half Verlet list (NeighbourList) built from the cell list with the same radius
S h (1 + skin): each owned pair once, each owned-ghost pair once from the owned side. It is built in one pass
(scan_half_pairs, into chunk regions of a scratch sized from the previous build) and compacted to CSR.
(A second list filtered from it at 2h x 1.05 and refiltered when particles may have approached by 0.1h was
tried: the filtering cost what the shorter loops saved; benchmarks/README.md.)
"""
import math

import numpy as np
from numba import prange

from .jit import njit

REACH = 2  # cells per interaction radius
SKIN = 0.2  # neighbour-list skin: cells of side S h (1 + SKIN) / REACH, list radius S h (1 + SKIN)


@njit(cache=True)
def bounding_box(x, y, n):
    xmin = x[0]
    xmax = x[0]
    ymin = y[0]
    ymax = y[0]
    for i in range(1, n):
        if x[i] < xmin:
            xmin = x[i]
        elif x[i] > xmax:
            xmax = x[i]
        if y[i] < ymin:
            ymin = y[i]
        elif y[i] > ymax:
            ymax = y[i]
    return xmin, xmax, ymin, ymax


@njit(cache=True)
def assign_cells(x, y, n, x0, y0, inv_cell, ix0, iy0, ncx, ncy, cell_of):
    """Cell of each particle on the grid anchored at (x0, y0): the same cell on every rank for the same
    position, so neighbour sums run in the same order however the domain is cut."""
    for i in range(n):
        cx = int(math.floor((x[i] - x0) * inv_cell)) - ix0
        cy = int(math.floor((y[i] - y0) * inv_cell)) - iy0
        cx = min(max(cx, 0), ncx - 1)
        cy = min(max(cy, 0), ncy - 1)
        cell_of[i] = cy * ncx + cx


@njit(cache=True)
def sort_cells_by_key(cell_start, order, ncell, key):
    """Within each cell, order the entries by key (particle id): insertion sort, cells hold a few particles."""
    for c in range(ncell):
        for k in range(cell_start[c] + 1, cell_start[c + 1]):
            e = order[k]
            ke = key[e]
            j = k - 1
            while j >= cell_start[c] and key[order[j]] > ke:
                order[j + 1] = order[j]
                j -= 1
            order[j + 1] = e


@njit(cache=True)
def counting_sort(cell_of, n, ncell, cell_start, order):
    """Stable counting sort of indices 0..n-1 by cell; cell_start has ncell+1 entries."""
    for c in range(ncell + 1):
        cell_start[c] = 0
    for i in range(n):
        cell_start[cell_of[i] + 1] += 1
    for c in range(ncell):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:ncell].copy()
    for i in range(n):
        c = cell_of[i]
        order[fill[c]] = i
        fill[c] += 1


@njit(cache=True)
def count_from(cell_of, lo, hi, ncell, count):
    """count[c] = the number of particles lo..hi-1 in cell c."""
    for c in range(ncell):
        count[c] = 0
    for i in range(lo, hi):
        count[cell_of[i]] += 1


@njit(cache=True)
def permute(src, order, n, dst):
    for p in range(n):
        dst[p] = src[order[p]]


@njit(cache=True)
def wrap_periodic(x, y, n, periodic_x, periodic_y, xlo, xhi, ylo, yhi):
    lx = xhi - xlo
    ly = yhi - ylo
    for i in range(n):
        if periodic_x:
            if x[i] < xlo:
                x[i] += lx
                if x[i] >= xhi:  # -tiny + lx rounds to xhi: keep the result in [xlo, xhi) (wrap is idempotent)
                    x[i] = xlo
            elif x[i] >= xhi:
                x[i] -= lx
        if periodic_y:
            if y[i] < ylo:
                y[i] += ly
                if y[i] >= yhi:
                    y[i] = ylo
            elif y[i] >= yhi:
                y[i] -= ly


@njit(cache=True)
def max_displacement2(x, y, x0, y0, n):
    """max_i |r_i - r0_i|^2 over owned particles."""
    d = 0.0
    for i in range(n):
        dx = x[i] - x0[i]
        dy = y[i] - y0[i]
        d = max(d, dx * dx + dy * dy)
    return d


class CellList:
    """Grid, cell list and ghost bookkeeping, rebuilt from the current positions. The grid is anchored at
    `origin` (any fixed point, the same on every rank); entries of a cell are ordered by particle id."""

    def __init__(self, support, skin=0.1, origin=(0.0, 0.0)):
        self.reach_length = support * (1.0 + skin)  # support = S h (kernels.kernel_support): radius plus skin
        self.cell = self.reach_length / REACH
        self.skin_length = support * skin
        self.inv_cell = 1.0 / self.cell
        self.origin = (float(origin[0]), float(origin[1]))
        self.ncx = self.ncy = 0
        self.cell_start = np.zeros(1, np.int64)
        self.cell_order = np.zeros(0, np.int64)
        self.cell_of = np.zeros(0, np.int64)
        self.ghosts_in_cell = np.zeros(1, np.int64)
        self.n_total = 0

    def _grid(self, x, y, n):
        xmin, xmax, ymin, ymax = bounding_box(x, y, n)
        x0, y0 = self.origin
        ix0 = int(math.floor((xmin - x0) * self.inv_cell))
        iy0 = int(math.floor((ymin - y0) * self.inv_cell))
        ncx = int(math.floor((xmax - x0) * self.inv_cell)) - ix0 + 1
        ncy = int(math.floor((ymax - y0) * self.inv_cell)) - iy0 + 1
        if not (ncx > 0 and ncy > 0) or ncx * ncy > 64 * n + 4096:
            raise RuntimeError("particles are spread over far too many cells (a particle has escaped)")
        return ix0, iy0, ncx, ncy

    def build(self, x, y, ids, n_total, n_owned=0):
        """Cell list over particles 0..n_total-1 (owned and ghosts); ghosts_in_cell counts the particles from
        n_owned on (the ghosts) in each cell."""
        ix0, iy0, ncx, ncy = self._grid(x, y, n_total)
        self.ncx, self.ncy = ncx, ncy
        if self.cell_start.shape[0] < ncx * ncy + 1:
            self.cell_start = np.zeros(ncx * ncy + 1, np.int64)
            self.ghosts_in_cell = np.zeros(ncx * ncy, np.int64)
        if self.cell_of.shape[0] < n_total:
            self.cell_of = np.zeros(int(n_total * 1.2) + 16, np.int64)
            self.cell_order = np.zeros_like(self.cell_of)
        assign_cells(x, y, n_total, self.origin[0], self.origin[1], self.inv_cell, ix0, iy0, ncx, ncy,
                     self.cell_of)
        counting_sort(self.cell_of, n_total, ncx * ncy, self.cell_start, self.cell_order)
        sort_cells_by_key(self.cell_start, self.cell_order, ncx * ncy, ids)
        count_from(self.cell_of, n_owned, n_total, ncx * ncy, self.ghosts_in_cell)
        self.n_total = n_total

    def sort_order(self, x, y, ids, n):
        """Permutation that puts particles 0..n-1 in (cell, id) order: locality, and an order that does not
        depend on the history of the arrays."""
        ix0, iy0, ncx, ncy = self._grid(x, y, n)
        cell_of = np.empty(n, np.int64)
        assign_cells(x, y, n, self.origin[0], self.origin[1], self.inv_cell, ix0, iy0, ncx, ncy, cell_of)
        start = np.empty(ncx * ncy + 1, np.int64)
        order = np.empty(n, np.int64)
        counting_sort(cell_of, n, ncx * ncy, start, order)
        sort_cells_by_key(start, order, ncx * ncy, ids)
        return order


@njit(parallel=True, cache=True)
def scan_half_pairs(x, y, n_real, cell_of, cell_start, cell_order, ghosts_in_cell, ncx, ncy, r2list, r2core, ch_lo,
                    scr_off, scratch, local_start, ch_count, top):
    """One pass over the cell stencils, chunk by chunk: the partners b > a (owned or ghost) of each owned a with
    |r_ab|^2 < r2list, those closer than sqrt(r2core) (the interaction radius) first and the skin ones after
    them (so the pair loops' distance test is well predicted), appended to the chunk's scratch region
    scr_off[c]..scr_off[c+1]-1 from local_start[a]; top[a] = 1 + the largest owned partner (at least a + 1).
    ch_count[c] = the entries written, or -1 when the region could be too small (then nothing is usable).
    The owned particles are in cell order (row by row), so those in the stencil rows below a's and left of a's
    cell come before a: such cells are not scanned unless they hold ghosts (which come after every owned one)."""
    nch = ch_lo.shape[0] - 1
    for c in prange(nch):
        p = scr_off[c]
        end = scr_off[c + 1]
        skin_b = np.empty(256, np.int32)
        ch_count[c] = -1
        full = False
        for a in range(ch_lo[c], ch_lo[c + 1]):
            cell = cell_of[a]
            cy = cell // ncx
            cx = cell - cy * ncx
            x0 = max(cx - REACH, 0)
            x1 = min(cx + REACH + 1, ncx)
            y0 = max(cy - REACH, 0)
            y1 = min(cy + REACH + 1, ncy)
            cand = 0
            for yy in range(y0, y1):
                cand += cell_start[yy * ncx + x1] - cell_start[yy * ncx + x0]
            if p + cand > end:
                full = True
                break
            if cand > skin_b.shape[0]:
                skin_b = np.empty(2 * cand, np.int32)
            local_start[a] = p
            xa = x[a]
            ya = y[a]
            ns = 0
            t = a + 1
            for yy in range(y0, y1):
                # the stencil cells of one row are consecutive in cell_order: one loop per row
                lo = cell_start[yy * ncx + x0]
                if yy <= cy:
                    xe = x1 if yy < cy else cx  # the cells of this row whose owned particles come before a
                    g = 0
                    for xx in range(x0, xe):
                        g += ghosts_in_cell[yy * ncx + xx]
                    if g == 0:
                        lo = cell_start[yy * ncx + xe]
                for k in range(lo, cell_start[yy * ncx + x1]):
                    b = cell_order[k]
                    if b <= a:
                        continue
                    dx = xa - x[b]
                    dy = ya - y[b]
                    r2 = dx * dx + dy * dy
                    inside = r2 < r2list
                    core = r2 < r2core
                    # branch-free (no `and`/`or`: they branch): write, then keep it only if accepted
                    scratch[p] = b
                    p += core
                    skin_b[ns] = b
                    ns += inside != core
                    t = max(t, (b + 1) * (inside & (b < n_real)))
            for i in range(ns):
                scratch[p + i] = skin_b[i]
            p += ns
            top[a] = t
        if not full:
            ch_count[c] = p - scr_off[c]


@njit(parallel=True, cache=True)
def compact_half_pairs(n_real, ch_lo, scr_off, scratch, local_start, ch_count, nbr_start, nbr_index):
    """Chunk regions of the scratch -> the CSR list (nbr_start has n_real + 1 entries)."""
    nch = ch_lo.shape[0] - 1
    base = np.zeros(nch + 1, np.int64)
    for c in range(nch):
        base[c + 1] = base[c] + ch_count[c]
    nbr_start[n_real] = base[nch]
    for c in prange(nch):
        shift = base[c] - scr_off[c]
        for a in range(ch_lo[c], ch_lo[c + 1]):
            nbr_start[a] = local_start[a] + shift
        for k in range(ch_count[c]):
            nbr_index[base[c] + k] = scratch[scr_off[c] + k]


@njit(cache=True)
def chunk_table(top, ch_lo, ch_top, ch_off, ch_first):
    """Chunk c owns particles ch_lo[c]..ch_lo[c+1]-1 and accumulates into rows ch_off[c].. of the shared buffer
    for particles ch_lo[c]..ch_top[c]-1 (its own and the later owned partners); ch_first[c] is the first chunk
    whose window reaches chunk c. Returns the rows."""
    nch = ch_lo.shape[0] - 1
    off = 0
    for c in range(nch):
        t = ch_lo[c + 1]
        for a in range(ch_lo[c], ch_lo[c + 1]):
            t = max(t, top[a])
        ch_top[c] = t
        ch_off[c] = off
        off += t - ch_lo[c]
    ch_off[nch] = off
    for c in range(nch):
        f = c
        for c2 in range(c):
            if ch_top[c2] > ch_lo[c]:
                f = c2
                break
        ch_first[c] = f
    return off


def n_chunks(n_real):
    """Chunks of the pair loops: a function of n_real only (never of the thread count), so that the sums, and
    hence the results, do not depend on the number of threads. A multiple of 24 (prange splits its range
    evenly over the threads: 1, 2, 3, 4, 6, 8, 12 or 24 threads get equal shares), about 4096 particles each,
    at least 64 particles each."""
    return max(1, min(n_real // 64, 24 * max(1, round(n_real / (24 * 4096)))))


class NeighbourList:
    """Half Verlet list in CSR form: the partners of owned a are nbr_index[nbr_start[a]:nbr_start[a+1]], every
    b > a (owned or ghost) closer than `radius` when built, those closer than `core` (the interaction radius)
    first. Each pair is visited once; the loops add the partner's share into chunk-private rows of `acc` (see
    chunk_table), reduced in a fixed order."""

    def __init__(self, radius, core):
        self.radius = radius
        self.core = core
        self.n_real = -1
        self.rows = 0
        self._acc = np.zeros(0)
        self.nbr_index = np.zeros(0, np.int32)
        self._scratch = np.zeros(0, np.int32)

    def _resize(self, n_real):
        nch = n_chunks(n_real)
        self.nbr_start = np.zeros(n_real + 1, np.int64)
        self._local = np.zeros(n_real, np.int64)
        self._top = np.zeros(n_real, np.int64)
        self.ch_lo = np.array([(c * n_real) // nch for c in range(nch + 1)], np.int64)
        self.ch_top = np.zeros(nch, np.int64)
        self.ch_off = np.zeros(nch + 1, np.int64)
        self.ch_first = np.zeros(nch, np.int64)
        self._ch_count = np.zeros(nch, np.int64)
        # scratch entries per chunk, grown to 1.3x what the builds need (doubled for a chunk a build overflows)
        self._cap = 40 * np.diff(self.ch_lo) + 1024
        self.n_real = n_real

    def build(self, x, y, n_real, cells):
        """The list from `cells` (built with n_owned = n_real), the owned particles being in cell order."""
        if n_real != self.n_real:
            self._resize(n_real)
        while True:
            scr_off = np.zeros(self._cap.shape[0] + 1, np.int64)
            np.cumsum(self._cap, out=scr_off[1:])
            if self._scratch.shape[0] < scr_off[-1]:
                self._scratch = np.zeros(int(scr_off[-1]), np.int32)
            scan_half_pairs(x, y, n_real, cells.cell_of, cells.cell_start, cells.cell_order, cells.ghosts_in_cell,
                            cells.ncx, cells.ncy, self.radius ** 2, self.core ** 2, self.ch_lo, scr_off,
                            self._scratch, self._local, self._ch_count, self._top)
            short = self._ch_count < 0
            if not short.any():
                break
            self._cap[short] *= 2
        total = int(self._ch_count.sum())
        if self.nbr_index.shape[0] < total:
            self.nbr_index = np.zeros(int(total * 1.1) + 64, np.int32)
        compact_half_pairs(n_real, self.ch_lo, scr_off, self._scratch, self._local, self._ch_count, self.nbr_start,
                           self.nbr_index)
        # room for the next build: 30% more than this one needed, plus one candidate scan
        self._cap = np.maximum(self._cap, (self._ch_count * 13) // 10 + 1024)
        self.rows = chunk_table(self._top, self.ch_lo, self.ch_top, self.ch_off, self.ch_first)
        if self._acc.shape[0] < 8 * self.rows:
            self._acc = np.zeros(8 * (int(self.rows * 1.2) + 64))

    def pairs(self):
        """(start, index) as the pair loops take the list: a's partners are index[start[a]:start[a + 1]]."""
        return self.nbr_start, self.nbr_index

    def acc(self, fields):
        """The accumulation buffer viewed as (rows, fields) (a view; allocated once for the widest request)."""
        if self._acc.shape[0] < self.rows * fields:
            self._acc = np.zeros(fields * (int(self.rows * 1.2) + 64))
        return self._acc[:self.rows * fields].reshape(self.rows, fields)

    def chunks(self):
        return self.ch_lo, self.ch_top, self.ch_off, self.ch_first

