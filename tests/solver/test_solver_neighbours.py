"""Cell-linked list and periodic ghosts (Section 2.11): the pairs found through the cell list are exactly
the brute-force pairs, and with ghosts (one rank's halo, solver/parallel.py) they are exactly the
minimum-image pairs of the periodic box."""
import math

import numpy as np
import pytest

import solver
from neighbour_oracles import brute_force_pairs, cell_list_pairs
from solver.neighbours import CellList
from solver.parallel import Domain, SerialComm

from sph_helpers import min_image

SKIN = 0.1


def _pairs_both_ways(x, y, n_real, n_total, radius, cells):
    cl = cell_list_pairs(x, y, n_real, cells.cell_of, cells.cell_start, cells.cell_order, cells.ncx, cells.ncy,
                         radius)
    bf = brute_force_pairs(x, y, n_real, n_total, radius)
    assert len(cl) == len(set(cl)), "cell list reports a pair twice"
    return set(cl), set(bf)


def _edge_points(x0, cell, ncells, rng, n):
    """Points exactly on cell edges (x, y or both), the hardest case for the binning."""
    k = rng.integers(0, ncells + 1, size=(n, 2))
    pts = x0 + k * cell
    free = rng.uniform(x0, x0 + ncells * cell, size=(n, 2))
    which = rng.integers(0, 3, n)
    pts[which == 0, 1] = free[which == 0, 1]
    pts[which == 1, 0] = free[which == 1, 0]
    return pts[:, 0], pts[:, 1]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_cell_list_equals_brute_force_open_box(seed):
    rng = np.random.default_rng(seed)
    h = 0.05
    radius = 2.0 * h
    cells = CellList(radius, SKIN)
    # the grid is anchored at the origin (0, 0), so the cell edges are known
    x = np.concatenate([[0.0, 1.0], rng.uniform(0.0, 1.0, 400)])
    y = np.concatenate([[0.0, 1.0], rng.uniform(0.0, 1.0, 400)])
    x0 = 0.0
    ex, ey = _edge_points(x0, cells.cell, int(1.0 / cells.cell), rng, 120)
    ex, ey = np.clip(ex, 0.0, 1.0), np.clip(ey, 0.0, 1.0)
    # pairs straddling an edge at a separation just under and just over the radius
    e = x0 + 3 * cells.cell
    px = np.array([e - 0.5 * radius, e + 0.5 * radius * (1 - 1e-9), e - 0.4 * radius, e + 0.6 * radius + 1e-9])
    py = np.array([0.5, 0.5, 0.7, 0.7])
    x = np.concatenate([x, ex, px])
    y = np.concatenate([y, ey, py])
    n = x.size
    cells.build(x, y, np.arange(n), n)
    cl, bf = _pairs_both_ways(x, y, n, n, radius, cells)
    assert len(bf) > 1000
    assert cl == bf
    assert (n - 4, n - 3) in bf and (n - 2, n - 1) not in bf
    # and the brute force itself is right: compare with numpy
    d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    ref = {(a, b) for a, b in zip(*np.nonzero(d < radius)) if a != b}
    assert bf == ref


def _serial_halo(x, y, lx, ly, periodic, margin):
    """Ghosts of one rank with periodic edges: positions and the index of the particle each one copies."""
    n = x.size
    dom = Domain(SerialComm(), (1, 1), (0.0, lx, 0.0, ly), periodic, margin)
    g = dom.build_halo(x, y, n)
    xa, ya, ia = (np.concatenate([a, np.zeros(g)]) for a in (x, y, np.arange(n, dtype=float)))
    dom.update(n, [xa, ya, ia], shifted=("x", "y"))
    return g, xa, ya, ia.astype(int)


@pytest.mark.parametrize("seed", [0, 3])
def test_cell_list_with_periodic_ghosts_gives_minimum_image_pairs(seed):
    rng = np.random.default_rng(seed)
    lx, ly = 1.0, 0.8
    h = 0.06
    radius = 2.0 * h
    cells = CellList(radius, SKIN)
    margin = cells.reach_length  # the ghost margin: interaction radius plus skin
    n = 500
    x = rng.uniform(0.0, lx, n)
    y = rng.uniform(0.0, ly, n)
    # particles exactly on the periodic edges and exactly at the ghost margin
    x[:6] = [0.0, 0.0, margin, lx - margin, 0.5, 0.25]
    y[:6] = [0.0, ly - margin, 0.3, 0.0, margin, ly - margin]
    g, xa, ya, owner = _serial_halo(x, y, lx, ly, (True, True), margin)
    assert g > 0
    cells.build(xa, ya, owner, n + g)
    cl, bf = _pairs_both_ways(xa, ya, n, n + g, radius, cells)
    assert cl == bf
    # mapped to owners, the pairs are exactly the minimum-image pairs, each image once
    mapped = [(a, int(owner[b])) for a, b in bf]
    assert len(mapped) == len(set(mapped))
    dx = min_image(x[:, None] - x[None, :], lx)
    dy = min_image(y[:, None] - y[None, :], ly)
    d = np.hypot(dx, dy)
    ref = {(a, b) for a, b in zip(*np.nonzero(d < radius)) if a != b}
    assert set(mapped) == ref
    # ghosts are copies shifted by whole periods, only of particles within the margin of an edge
    sx, sy = xa[n:] - x[owner[n:]], ya[n:] - y[owner[n:]]
    assert np.all(np.isclose(np.abs(sx), 0.0) | np.isclose(np.abs(sx), lx))
    assert np.all(np.isclose(np.abs(sy), 0.0) | np.isclose(np.abs(sy), ly))
    near = (x < margin) | (x >= lx - margin) | (y < margin) | (y >= ly - margin)
    assert set(owner[n:].tolist()) == set(np.flatnonzero(near).tolist())
    # a corner particle has three images, an edge particle one
    counts = np.bincount(owner[n:], minlength=n)
    corner = ((x < margin) | (x >= lx - margin)) & ((y < margin) | (y >= ly - margin))
    assert np.all(counts[corner] == 3) and np.all(counts[near & ~corner] == 1)


def test_ghosts_of_a_direction_that_is_not_periodic_do_not_exist():
    rng = np.random.default_rng(5)
    n = 300
    x, y = rng.uniform(0, 1, n), rng.uniform(0, 1, n)
    g, xa, ya, owner = _serial_halo(x, y, 1.0, 1.0, (True, False), 0.2)
    assert np.all(ya[n:] == y[owner[n:]]) and np.allclose(np.abs(xa[n:] - x[owner[n:]]), 1.0, atol=1e-15)
    assert g == np.count_nonzero((x < 0.2) | (x >= 0.8))


def _ghost_owner(sim):
    """Owned index of the particle each ghost copies (serial run: ids are unique among owned)."""
    n, g = sim.n_real, sim.n_ghost
    index_of = np.empty(sim.id[:n].max() + 1, int)
    index_of[sim.id[:n]] = np.arange(n)
    return np.concatenate([np.arange(n), index_of[sim.id[n:n + g]]])


def _sim_pairs(sim):
    n, g = sim.n_real, sim.n_ghost
    radius = 2.0 * sim.h
    return _pairs_both_ways(sim.x, sim.y, n, n + g, radius, sim.cells)


def test_simulation_cell_list_taylor_green():
    sim = solver.build("taylor_green", {"nx": 16, "jitter": 0.5, "shifting": 0.0, "seed": 7})
    sim.advance(5)
    cl, bf = _sim_pairs(sim)
    assert cl == bf
    n = sim.n_real
    owner = _ghost_owner(sim)
    mapped = {(a, int(owner[b])) for a, b in bf}
    x, y = sim.x[:n], sim.y[:n]
    d = np.hypot(min_image(x[:, None] - x[None, :], 1.0), min_image(y[:, None] - y[None, :], 1.0))
    ref = {(a, b) for a, b in zip(*np.nonzero(d < 2.0 * sim.h)) if a != b}
    assert mapped == ref
    # the rate loop saw exactly these pairs (it counts the interacting pairs it used)
    sim._refresh_ghosts()
    sim._evaluate_full(initial=True)
    assert sim.n_pairs == len(ref)


def test_simulation_cell_list_channel_with_walls():
    """Periodic in x only, with wall particles: the unperturbed lattice puts many particles at exactly
    the same coordinate, and pair separations exactly at multiples of dp."""
    sim = solver.build("couette", {"ny": 10})
    cl, bf = _sim_pairs(sim)
    assert cl == bf
    n = sim.n_real
    lx = sim.xhi - sim.xlo
    owner = _ghost_owner(sim)
    mapped = {(a, int(owner[b])) for a, b in bf}
    x, y = sim.x[:n], sim.y[:n]
    d = np.hypot(min_image(x[:, None] - x[None, :], lx), y[:, None] - y[None, :])
    ref = {(a, b) for a, b in zip(*np.nonzero(d < 2.0 * sim.h)) if a != b}
    assert mapped == ref
