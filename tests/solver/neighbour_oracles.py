"""Test oracles of the neighbour search: every pair by brute force, and the pairs walked through a cell list
(moved out of solver/neighbours.py: they are for tests only)."""
from numba import njit

from solver.neighbours import REACH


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
