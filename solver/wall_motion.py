"""Walls that move: the placement of translating and rotating wall groups, and the rotation angles they carry.

A translating group sits at its initial positions (xw0, yw0) plus velocity t; a rotating group is turned by
theta(t) = int_0^t omega dt about its centre, theta advanced by the step with the midpoint rule. Their particles
take the rigid-body velocity. Plane walls that do not move get the plane of the first-order no-slip condition
(Section 2.6, wall_planes); the pair loops see each group's wall kind through loop_kind_of_group.
"""
import math

import numpy as np


def wall_planes(wall_motions, wall_order):
    """The per-group arrays of the pair loops: (plane_nx, plane_ny, plane_c, plane_of_group, loop_kind_of_group),
    each with a last entry for the fluid (group -1)."""
    # first-order no-slip for plane walls that do not move (Section 2.6); wall_order 0 = zeroth order
    planes = [w.plane if (w.plane is not None and not w.moves and wall_order == 1) else None
              for w in wall_motions]
    plane_nx = np.array([pl[0] if pl else 0.0 for pl in planes] + [0.0])
    plane_ny = np.array([pl[1] if pl else 0.0 for pl in planes] + [0.0])
    plane_c = np.array([pl[2] if pl else 0.0 for pl in planes] + [0.0])
    # index by group (-1 for fluid maps to the last entry, -1)
    plane_of_group = np.array([g if pl else -1 for g, pl in enumerate(planes)] + [-1], np.int64)
    # kind seen by the pair loops: 0 fluid, 1 wall, 2 sliding wall (index by group; fluid -> last entry)
    loop_kind_of_group = np.array([2 if w.kind == "slide" else 1 for w in wall_motions] + [0], np.int8)
    return plane_nx, plane_ny, plane_c, plane_of_group, loop_kind_of_group


def place_moving_walls(sim, t):
    """Positions and velocities of the owned particles of every moving wall group at time t."""
    n = sim.n_real
    x, y, u, v = sim.x[:n], sim.y[:n], sim.u[:n], sim.v[:n]
    for g in sim.moving_groups:
        w = sim.setup.wall_motions[g]
        sel = sim.group[:n] == g
        if w.kind == "translate":
            x[sel] = sim.xw0[:n][sel] + w.velocity[0] * t
            y[sel] = sim.yw0[:n][sel] + w.velocity[1] * t
            u[sel] = w.velocity[0]
            v[sel] = w.velocity[1]
        else:  # rotate: theta(t) = int_0^t omega dt, accumulated by the step
            th = sim._wall_angle.get(g, 0.0)
            om = w.omega_at(t)
            cx, cy = w.centre
            dx, dy = sim.xw0[:n][sel] - cx, sim.yw0[:n][sel] - cy
            ct, st = math.cos(th), math.sin(th)
            xr = cx + ct * dx - st * dy
            yr = cy + st * dx + ct * dy
            x[sel] = xr
            y[sel] = yr
            u[sel] = -om * (yr - cy)
            v[sel] = om * (xr - cx)


def advance_wall_angles(sim, t, dt):
    """theta of every rotating group from t to t + dt."""
    for g in sim.moving_groups:
        w = sim.setup.wall_motions[g]
        if w.kind == "rotate":
            # midpoint rule for theta = int omega dt
            sim._wall_angle[g] = sim._wall_angle.get(g, 0.0) + dt * w.omega_at(t + 0.5 * dt)


def wall_angles(sim):
    """theta of every wall group (zero for those that do not rotate), for a checkpoint."""
    return np.array([sim._wall_angle.get(g, 0.0) for g in range(len(sim.setup.wall_motions))])
