"""Cell-linked list (Section 2.11) and periodic ghost particles.

Particles 0..n_real-1 are owned; ghost copies (of particles near a periodic edge or on a neighbouring rank,
see solver/parallel.py) are appended after them. The thesis uses cells of side 2h and a 3x3 stencil; we use
cells of side 2h (1 + skin) / REACH and a (2 REACH + 1)^2 stencil: with REACH = 2 the candidate area is
30 h^2 instead of 44 h^2 for the same 12.6 h^2 of true neighbours. The skin lets a list built at one position
serve a later evaluation as long as no particle has moved more than skin*h since the build.
Owned particles are counting-sorted by cell (so neighbours are close in memory); the cell list indexes both
owned and ghost particles through ``cell_order``.
"""
import math

import numpy as np
from numba import njit

REACH = 2  # cells per interaction radius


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
            elif x[i] >= xhi:
                x[i] -= lx
        if periodic_y:
            if y[i] < ylo:
                y[i] += ly
            elif y[i] >= yhi:
                y[i] -= ly


class CellList:
    """Grid, cell list and ghost bookkeeping, rebuilt from the current positions. The grid is anchored at
    `origin` (any fixed point, the same on every rank); entries of a cell are ordered by particle id."""

    def __init__(self, support, skin=0.1, origin=(0.0, 0.0)):
        self.reach_length = support * (1.0 + skin)  # support = 2h: interaction radius plus skin
        self.cell = self.reach_length / REACH
        self.skin_length = support * skin
        self.inv_cell = 1.0 / self.cell
        self.origin = (float(origin[0]), float(origin[1]))
        self.ncx = self.ncy = 0
        self.cell_start = np.zeros(1, np.int64)
        self.cell_order = np.zeros(0, np.int64)
        self.cell_of = np.zeros(0, np.int64)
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

    def build(self, x, y, ids, n_total):
        """Cell list over particles 0..n_total-1 (owned and ghosts)."""
        ix0, iy0, ncx, ncy = self._grid(x, y, n_total)
        self.ncx, self.ncy = ncx, ncy
        if self.cell_start.shape[0] < ncx * ncy + 1:
            self.cell_start = np.zeros(ncx * ncy + 1, np.int64)
        if self.cell_of.shape[0] < n_total:
            self.cell_of = np.zeros(int(n_total * 1.2) + 16, np.int64)
            self.cell_order = np.zeros_like(self.cell_of)
        assign_cells(x, y, n_total, self.origin[0], self.origin[1], self.inv_cell, ix0, iy0, ncx, ncy,
                     self.cell_of)
        counting_sort(self.cell_of, n_total, ncx * ncy, self.cell_start, self.cell_order)
        sort_cells_by_key(self.cell_start, self.cell_order, ncx * ncy, ids)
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


@njit(cache=True)
def brute_force_pairs(x, y, n_real, n_total, radius):
    """All (a, b) with a owned, b any, a != b, |r_ab| < radius: the reference for the cell list."""
    r2 = radius * radius
    out = []
    for a in range(n_real):
        for b in range(n_total):
            if b != a:
                dx = x[a] - x[b]
                dy = y[a] - y[b]
                if dx * dx + dy * dy < r2:
                    out.append((a, b))
    return out


@njit(cache=True)
def cell_list_pairs(x, y, n_real, cell_of, cell_start, cell_order, ncx, ncy, radius):
    """The same pairs found through the cell list (for tests)."""
    r2 = radius * radius
    out = []
    for a in range(n_real):
        c = cell_of[a]
        cy = c // ncx
        cx = c - cy * ncx
        for oy in range(-REACH, REACH + 1):
            yy = cy + oy
            if yy < 0 or yy >= ncy:
                continue
            for ox in range(-REACH, REACH + 1):
                xx = cx + ox
                if xx < 0 or xx >= ncx:
                    continue
                nb = yy * ncx + xx
                for k in range(cell_start[nb], cell_start[nb + 1]):
                    b = cell_order[k]
                    if b != a:
                        dx = x[a] - x[b]
                        dy = y[a] - y[b]
                        if dx * dx + dy * dy < r2:
                            out.append((a, b))
    return out
