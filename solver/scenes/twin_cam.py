"""The twin-cam mixer of Chapter 3 (Robinson 2009; Avalosse & Crochet 1997): two equilateral triangular cams
turning inside a double-barrelled casing, in millimetres and seconds.

Geometry (Fig. 3.3 is a drawing without dimensions; every number here is inferred, see
docs/twin_cam.md): the casing is the union of two discs of radius R = `barrel_radius` whose centres lie on a
horizontal line R above the casing's lower-left corner (the origin), (R, R) and (W - R, R) with W = `width`, so
the centres are W - 2R apart. With W = 120 mm (the text's L = 0.8125 mm = W/150 and 15 mm = W/8) and the upper
cusp at (60, 55) mm (Sec. 3.6.2's "top corner of the outside chamber"), R + sqrt(R^2 - (W/2 - R)^2) = 55 gives
R = 33.76 mm and centres 52.48 mm apart; the cusps are at (60, 55) and (60, 12.52) mm. The cams are equilateral
triangles of circumradius `cam_radius` centred on the barrel centres; 27.5 mm leaves a tip gap of 6.26 mm and
gives 7978, 18 468 and 51 782 fluid particles at 160, 240 and 400 across (clearance 0.5 dp, measured), 0.2, 0.2
and 0.4 % below the thesis' 7995, 18 500 and 52 000 (Sec. 3.5.2-3.5.3; 28 mm gives 7888, 18 078 and 50 918,
1.3-2.3 % below). `cam_angle` is the direction of one tip of the left cam at t = 0 (the thesis does not give it).

Motion: both cams turn at `rpm` (0.5 rpm: one revolution in 120 s) counter-clockwise (`rotation: co`, the
thesis' standard case), or the left counter-clockwise and the right clockwise (`rotation: counter` and
`rotation: mirrored`, Sec. 3.6.2). The right cam starts as the left one translated (co), mirrored about the line
through the barrel centres (counter) or mirrored about the vertical x = W/2 (mirrored). At cam_radius 27.5
co-rotating cams of the same orientation keep >= 4.85 mm apart over a turn (3.98 mm at 28), counter-rotating
ones >= 11.23 mm (10.48 at 28). `counter` is not mirror-symmetric about x = W/2: it is the `mirrored`
arrangement shifted by 60 degrees, a space-time symmetry (the reflection about x = W/2 followed by half a flow period). In the `mirrored`
arrangement the cams are mirror images about x = W/2 at every time and their least distance over a turn is
exactly (W - 2R) - 2 cam_radius (a tip of each on the centres' line), so they collide for any cam_radius above
half the centre distance, W/2 - R = 26.24 mm (`mirrored_collision_radius`), which every radius that fits the
particle counts exceeds: `mirrored` needs smaller cams, at most W/2 - R - dp/2 (the build refuses cams closer than
a particle spacing; e.g. 25.5 mm, 1.48 mm apart) and is refused otherwise.
The flow is time-periodic with period 1/3 revolution (the cams' three-fold symmetry).

Fluid: rho = 1500 kg/m^3, mu = `mu` (the experiment's 50 Pa s; the thesis ran 0.005 Pa s and checked 0.05,
Sec. 3.5.1), nu = mu/rho in mm^2/s. Fluid particles start at rest on the square lattice of spacing
dp = W / `n_across` inside the casing and outside the cams, at least `clearance` dp from every wall.
The velocity scale is the cam-tip speed omega * cam_radius (1.44 mm/s at 0.5 rpm, 27.5 mm), so `sound_speed` (30)
sets c0 = 30 tip speeds = 43 mm/s (the thesis does not state its sound speed; 10 tip speeds compress the fluid by
10 % in the tip gaps, see the key's documentation).

Walls (`boundary`): `force` (the thesis, Sec. 2.6 and 3.3): one layer of Monaghan boundary-force particles along
the casing and the cams at spacing `boundary_spacing` dp, the casing's two cusps and the cams' tips single corner
particles with their two sides' normals (Fig. 2.2); `layers`: `wall_layers` layers of fixed SPH particles on the
fluid's lattice (the casing outside the union of discs, the cams' rims inside the triangles), turning with the
cams (zeroth-order no-slip).
"""
import math

import numpy as np

from ..errors import InputError
from .base import FLUID, WALL, SceneSetup, WallMotion, lattice
from .params import Param

NAME = "twin_cam"
DOC = ("the twin-cam mixer of Chapter 3: two triangular cams turning at 0.5 rpm in a double-barrelled casing, "
       "viscous glucose-like fluid, millimetres and seconds (Robinson 2009 Sec. 3.5; Avalosse & Crochet 1997)")
RHO = 1500.0  # kg/m^3 (Sec. 3.5)
ROTATIONS = ("co", "counter", "mirrored")
BOUNDARIES = ("force", "layers")
PARAMS = [
    Param("n_across", 160, "-", "fluid particles across the casing's width (dp = width / n_across); the thesis "
          "ran 160, 240 and 400 (7995, 18 500 and 52 000 particles)", int, minimum=20),
    Param("width", 120.0, "mm", "casing width W (inferred: L = W/150 = 0.8125 mm and W/8 = 15 mm in Sec. 3.6.3)",
          float, minimum=0.0, exclusive_minimum=True),
    Param("barrel_radius", 33.76, "mm", "radius R of each barrel; the centres are W - 2R apart (inferred from "
          "the upper cusp at (60, 55) mm, Sec. 3.6.2)", float, minimum=0.0, exclusive_minimum=True),
    Param("cam_radius", 27.5, "mm", "circumradius of each triangular cam (inferred from the particle counts: "
          "7978 / 18 468 / 51 782 fluid particles at 160 / 240 / 400 across, thesis 7995 / 18 500 / 52 000; "
          "tip gap R - cam_radius = 6.26 mm; co-rotating cams keep >= 4.85 mm apart over a turn). rotation "
          "mirrored needs cam_radius below half the centre distance, W/2 - R = 26.24 mm, less half a spacing",
          float, minimum=0.0, exclusive_minimum=True),
    Param("cam_angle", 90.0, "deg", "direction of one tip of the left cam at t = 0, counter-clockwise from +x "
          "(not given by the thesis)", float),
    Param("rotation", "co", "-", "co: both cams counter-clockwise, the right one the left translated (the "
          "thesis' standard case); counter: left counter-clockwise, right clockwise, the right cam the left one "
          "mirrored about the line through the centres (Sec. 3.6.2; not mirror-symmetric about x = W/2); mirrored: "
          "left counter-clockwise, right clockwise, the right cam the left one's mirror image about x = W/2 at "
          "every time (the cams collide unless cam_radius < W/2 - R = 26.24 mm, less half a spacing: e.g. 25.5)", str,
          ROTATIONS),
    Param("rpm", 0.5, "1/min", "cam speed (Sec. 3.5: 0.5 rpm, one revolution in 120 s)", float, minimum=0.0,
          exclusive_minimum=True),
    Param("spin_up", 4.0, "s", "the cams' speed rises as sin^2 from rest to rpm over this time (an impulsive start "
          "compresses the fluid at the tips by about tip speed / c0 = 10 %; the thesis does not say how it started); "
          "the cams then lag the impulsive start by spin_up/2 (1.7 % of a revolution at 4 s); 0 = impulsive", float,
          minimum=0.0),
    Param("mu", 0.005, "Pa s", "dynamic viscosity; the experiment's glucose solution is 50 Pa s, the thesis ran "
          "0.005 (Sec. 3.5.1: 1e-4 of it, transport unchanged up to 0.05)", float, minimum=0.0,
          exclusive_minimum=True),
    Param("boundary", "force", "-", "force: one layer of boundary-force particles (Sec. 2.6, the thesis); layers: "
          "wall_layers layers of fixed SPH particles turning with the cams", str, BOUNDARIES),
    Param("boundary_spacing", 0.5, "dp", "spacing of the boundary-force particles (the width of G, 2.6.3) in "
          "fluid spacings (not stated by the thesis; Monaghan uses dp/2)", float, minimum=0.05, maximum=1.0),
    Param("clearance", 0.5, "dp", "least distance of a fluid particle from a wall at t = 0", float, minimum=0.0),
    # the thesis' numerics for this chapter (Sec. 3.3)
    Param("kernel", "cubic_spline", "-", "SPH kernel (Sec. 3.3: the cubic spline); see `sphmix scenes` for the "
          "others", str, ("cubic_spline", "wendland_c2", "generalised_cubic", "wendland_c4", "wendland_c6",
                          "quintic_spline")),
    Param("h_over_dp", 1.3, "-", "smoothing length over particle spacing (Sec. 3.3: 1.3)", float, minimum=0.5),
    Param("anticlump", 0.01, "-", "anti-clumping strength of (2.10.2) (Sec. 3.3: Monaghan's term, 0.01)", float,
          minimum=0.0),
    Param("smoothing_length", "variable", "-", "variable (Sec. 3.3: h_a = 1.3 (m_a/rho_a)^(1/2), 2.8.1) or "
          "constant", str, ("constant", "variable")),
    Param("sound_speed", 30.0, "tip speeds", "sound speed c0 in cam-tip speeds (not stated by the thesis). At 10 the "
          "viscous pressure that drives the fluid through the tip gaps (5.8 mm at cam_radius 28, where this was "
          "measured), of order 6 nu U L / d^2 = 40 mm^2/s^2 against c0^2 = 215, compresses the fluid by 10 % and "
          "the density guard stops the run at t ~ 11 s; 30 keeps max |rho/rho0 - 1| at 2-3 % (measured, 160 across, "
          "fixed-layer walls)", float, minimum=0.0,
          exclusive_minimum=True),
    Param("t_end", 120.0, "s", "end time (120 s = one revolution at 0.5 rpm)", float, minimum=0.0,
          exclusive_minimum=True),
    Param("n_snapshots", 12, "-", "snapshots evenly spaced in time after t = 0", int, minimum=1),
]

# The sphmix method's own choices for this scene (explicit keys override them; the scene's defaults are the
# thesis' Sec. 3.3): fixed-layer walls turning with the cams instead of boundary-force particles (the fluid's
# own pressure and continuity at the wall, no repulsion layer), the Wendland C2 kernel without anti-clumping
# (Chapter 7: it does not clump), a constant h (Sec. 2.8: the same at |drho/rho| of 1-3 %; cheaper) and the linear
# signal velocity (its viscosity is the one the mapping to nu describes).
PRESETS = {"sphmix": {"boundary": "layers", "kernel": "wendland_c2", "anticlump": 0.0,
                      "smoothing_length": "constant", "signal_velocity": "linear"}}


# ------------------------------------------------------------------ geometry
def barrel_centres(width, radius):
    """The two barrel centres (R, R) and (W - R, R), origin at the casing's lower-left corner."""
    if 2.0 * radius >= width:
        raise InputError(f"barrel_radius: 2 R = {2 * radius:g} mm must be below the width {width:g} mm (the "
                         f"barrels must overlap, not coincide)")
    if width - 2.0 * radius >= 2.0 * radius:
        raise InputError(f"barrel_radius: the barrels do not overlap (centres {width - 2 * radius:g} mm apart, "
                         f"2 R = {2 * radius:g} mm)")
    return np.array([[radius, radius], [width - radius, radius]])


def cusps(width, radius):
    """The casing's upper and lower cusps: where the two circles meet, on x = W/2."""
    half = 0.5 * width - radius
    dy = math.sqrt(radius * radius - half * half)
    return np.array([[0.5 * width, radius + dy], [0.5 * width, radius - dy]])


def cam_angles(p):
    """Tip direction of each cam at t = 0: the right cam is the left one translated (co), mirrored about the
    line through the barrel centres (counter: a tip up on the left, a tip down on the right) or mirrored about the
    vertical x = W/2 (mirrored: a tip at pi - cam_angle; the triangle's vertex set is then the mirror image)."""
    a = math.radians(p["cam_angle"])
    return {"co": (a, a), "counter": (a, -a), "mirrored": (a, math.pi - a)}[p["rotation"]]


def cam_omegas(p):
    """Angular velocity of each cam (rad/s, counter-clockwise positive)."""
    om = 2.0 * math.pi * p["rpm"] / 60.0
    return (om, om) if p["rotation"] == "co" else (om, -om)


# the thesis' fluid particle counts by n_across (Secs. 3.5.2-3.5.3)
THESIS_FLUID_COUNTS = {160: 7995, 240: 18500, 400: 52000}


def fluid_count(p, n_across):
    """Fluid particles of the scene's lattice at n_across for the parameters p (no build, no walls)."""
    return int(fluid_lattice(p, p["width"] / n_across)[0].size)


def mirrored_collision_radius(width, radius):
    """The largest cam_radius for which cams mirrored about x = W/2 (rotation mirrored) do not collide: half the
    centre distance, W/2 - R. Mirror images touch at x = W/2 as soon as a tip reaches it, which every tip does
    once a turn (26.24 mm at the default geometry)."""
    return 0.5 * width - radius


def triangle(centre, radius, angle):
    """Vertices (3, 2) of the equilateral triangle of circumradius `radius` with a tip in direction `angle`,
    counter-clockwise."""
    k = np.arange(3)
    th = angle + 2.0 * math.pi * k / 3.0
    return np.column_stack([centre[0] + radius * np.cos(th), centre[1] + radius * np.sin(th)])


def segment_distance(x, y, a, b):
    """Distance of the points (x, y) from the segment a-b."""
    ab = b - a
    t = np.clip(((x - a[0]) * ab[0] + (y - a[1]) * ab[1]) / float(ab @ ab), 0.0, 1.0)
    return np.hypot(x - a[0] - t * ab[0], y - a[1] - t * ab[1])


def triangle_signed_distance(x, y, verts):
    """Signed distance from a counter-clockwise triangle: positive outside, negative inside."""
    d = np.minimum.reduce([segment_distance(x, y, verts[i], verts[(i + 1) % 3]) for i in range(3)])
    inside = np.ones(np.shape(x), bool)
    for i in range(3):
        a, b = verts[i], verts[(i + 1) % 3]
        inside &= (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) > 0.0
    return np.where(inside, -d, d)


def casing_signed_distance(x, y, width, radius):
    """Signed distance from the casing wall: positive inside the union of the two discs (the fluid side),
    negative outside. The wall is the arc of each circle outside the other disc, meeting at the cusps."""
    c = barrel_centres(width, radius)
    cu = cusps(width, radius)
    r0 = np.hypot(x - c[0, 0], y - c[0, 1])
    r1 = np.hypot(x - c[1, 0], y - c[1, 1])
    inside = (r0 < radius) | (r1 < radius)
    # the nearest point of circle i (along the radius) is on the wall when it lies outside the other disc
    d = np.full(np.shape(x), np.inf)
    for i, (ri, other) in enumerate(((r0, 1), (r1, 0))):
        s = radius / np.maximum(ri, 1e-300)
        px = c[i, 0] + (x - c[i, 0]) * s
        py = c[i, 1] + (y - c[i, 1]) * s
        on_wall = np.hypot(px - c[other, 0], py - c[other, 1]) >= radius
        d = np.where(on_wall, np.minimum(d, np.abs(ri - radius)), d)
    for q in cu:  # the arcs' ends
        d = np.minimum(d, np.hypot(x - q[0], y - q[1]))
    return np.where(inside, d, -d)


def wall_distance(x, y, p, angles=None):
    """Least signed distance from any wall at the cams' angles (t = 0 by default): positive in the fluid."""
    c = barrel_centres(p["width"], p["barrel_radius"])
    angles = cam_angles(p) if angles is None else angles
    d = casing_signed_distance(x, y, p["width"], p["barrel_radius"])
    for i in range(2):
        d = np.minimum(d, triangle_signed_distance(x, y, triangle(c[i], p["cam_radius"], angles[i])))
    return d


def cam_angles_at(p, t):
    """Both cams' tip directions at time t (the spin-up's lag included)."""
    a0, om = cam_angles(p), cam_omegas(p)
    return [a0[i] + cam_angle_at(t, om[i], p["spin_up"]) for i in range(2)]


def inside_solid(x, y, p, t, margin):
    """Which points lie more than `margin` inside a cam or outside the casing at time t (the solver's guard: half-
    plane tests only, cheap enough for every step)."""
    W, R = p["width"], p["barrel_radius"]
    c = barrel_centres(W, R)
    out = (np.hypot(x - c[0, 0], y - c[0, 1]) > R + margin) & (np.hypot(x - c[1, 0], y - c[1, 1]) > R + margin)
    for i, a in enumerate(cam_angles_at(p, t)):
        verts = triangle(c[i], p["cam_radius"], a)
        inside = np.ones(np.shape(x), bool)
        for k in range(3):
            e0, e1 = verts[k], verts[(k + 1) % 3]
            ex, ey = e1 - e0
            inside &= (ex * (y - e0[1]) - ey * (x - e0[0])) / math.hypot(ex, ey) > margin
        out |= inside
    return out


def check_geometry(p):
    """One clear line for a cam that does not fit its barrel or meets the other cam within a turn."""
    R, rc, W = p["barrel_radius"], p["cam_radius"], p["width"]
    barrel_centres(W, R)
    if rc >= R:
        raise InputError(f"cam_radius: {rc:g} mm does not fit the barrel of radius {R:g} mm")
    if p["rotation"] == "mirrored":
        # mirror images about x = W/2: the least distance is W - 2 max(x) of the left cam, least when a tip points
        # along +x, i.e. (W - 2R) - 2 cam_radius, exactly
        r_max = mirrored_collision_radius(W, R)
        if rc >= r_max:
            raise InputError(f"cam_radius: {rc:g} mm collides in the mirrored arrangement (cams mirrored about "
                             f"x = {0.5 * W:g} mm meet there once a turn); it needs cam_radius below half the centre "
                             f"distance, {r_max:.4g} mm, less half a particle spacing (e.g. 25.5)")
        return 2.0 * (r_max - rc)
    # the least distance between the two cams over one period of the motion (1/3 turn)
    c = barrel_centres(W, R)
    a0 = cam_angles(p)
    om = cam_omegas(p)
    gap = np.inf
    s = np.linspace(0.0, 1.0, 400)
    for th in np.linspace(0.0, 2.0 * math.pi / 3.0, 241):
        t0 = triangle(c[0], rc, a0[0] + th)
        t1 = triangle(c[1], rc, a0[1] + th * om[1] / om[0])
        pts = np.concatenate([t0[i] + np.outer(s, t0[(i + 1) % 3] - t0[i]) for i in range(3)])
        gap = min(gap, float(np.min(triangle_signed_distance(pts[:, 0], pts[:, 1], t1))))
    if gap <= 0.0:
        raise InputError(f"cam_radius/cam_angle: the cams collide within a turn ({p['rotation']}-rotating, "
                         f"cam_radius {rc:g} mm, centres {W - 2 * R:g} mm apart)")
    return gap


# ------------------------------------------------------------------ particles
def fluid_lattice(p, dp):
    """Fluid particles: the cell-centred lattice of spacing dp over the casing's bounding box, inside the casing
    and outside the cams, at least clearance dp from every wall."""
    W, R = p["width"], p["barrel_radius"]
    nx = int(round(W / dp))
    ny = int(math.ceil(2.0 * R / dp))
    x, y = lattice(nx, ny, dp)
    keep = wall_distance(x, y, p) >= p["clearance"] * dp - 1e-12
    return x[keep], y[keep]


def layer_walls(p, dp, layers):
    """Fixed SPH wall particles on the fluid's lattice: the casing within `layers` dp outside the union of the
    discs (group 0, at rest), each cam's rim within `layers` dp inside its triangle (groups 1 and 2)."""
    W, R = p["width"], p["barrel_radius"]
    pad = layers * dp
    nx = int(round((W + 2 * pad) / dp))
    ny = int(math.ceil((2 * R + 2 * pad) / dp))
    x, y = lattice(nx, ny, dp, -pad, -pad)
    dc = casing_signed_distance(x, y, W, R)
    casing = (dc < 0.0) & (dc > -pad)
    xs, ys, gs = [x[casing]], [y[casing]], [np.zeros(int(casing.sum()), np.int16)]
    c = barrel_centres(W, R)
    for i, a in enumerate(cam_angles(p)):
        dt_ = triangle_signed_distance(x, y, triangle(c[i], p["cam_radius"], a))
        rim = (dt_ < 0.0) & (dt_ > -pad)
        xs.append(x[rim])
        ys.append(y[rim])
        gs.append(np.full(int(rim.sum()), i + 1, np.int16))
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(gs)


def spin_factor(t, spin_up):
    """The cams' speed over its final value: sin^2(pi t / (2 spin_up)) up to spin_up, then 1."""
    if spin_up <= 0.0 or t >= spin_up:
        return 1.0
    return math.sin(0.5 * math.pi * max(t, 0.0) / spin_up) ** 2


def cam_angle_at(t, omega, spin_up):
    """The angle a cam has turned by at t: omega (t - spin_up/2) after the spin-up (the sin^2 ramp's integral)."""
    if spin_up <= 0.0 or t >= spin_up:
        return omega * (t - 0.5 * max(spin_up, 0.0))
    s = max(t, 0.0)
    return omega * (0.5 * s - spin_up / (2.0 * math.pi) * math.sin(math.pi * s / spin_up))


def motions(p):
    """Wall groups: 0 the casing (at rest), 1 and 2 the cams turning about their barrel centres."""
    c = barrel_centres(p["width"], p["barrel_radius"])
    om = cam_omegas(p)
    ts = p["spin_up"]
    return [WallMotion("rest")] + [WallMotion("rotate", centre=(float(c[i, 0]), float(c[i, 1])),
                                              omega=(lambda t, w=om[i]: w * spin_factor(t, ts)))
                                   for i in range(2)]


def tip_speed(p):
    """The cams' tip speed omega * cam_radius (mm/s): the scene's velocity scale."""
    return 2.0 * math.pi * p["rpm"] / 60.0 * p["cam_radius"]


def build(p):
    gap = check_geometry(p)
    W = p["width"]
    dp = W / p["n_across"]
    if gap < dp:
        hint = ""
        if p["rotation"] == "mirrored":
            hint = (f"; mirrored needs cam_radius <= {mirrored_collision_radius(W, p['barrel_radius']) - 0.5 * dp:.4g}"
                    f" mm here")
        raise InputError(f"cam_radius/cam_angle: the cams come {gap:.3g} mm close within a turn, less than a particle "
                         f"spacing ({dp:.3g} mm at n_across {p['n_across']}){hint}")
    xf, yf = fluid_lattice(p, dp)
    if p["boundary"] == "layers":
        xw, yw, gw = layer_walls(p, dp, p["wall_layers"])
        boundary = None
    else:
        xw, yw, gw = np.zeros(0), np.zeros(0), np.zeros(0, np.int16)
        boundary = force_boundary(p, dp)
    x = np.concatenate([xf, xw])
    y = np.concatenate([yf, yw])
    group = np.concatenate([np.full(xf.size, -1, np.int16), gw])
    kind = np.where(group < 0, FLUID, WALL).astype(np.int8)
    m = np.full(x.size, RHO * dp * dp)
    R = p["barrel_radius"]
    pad = (p["wall_layers"] + 1) * dp
    extra = {} if boundary is None else {"boundary_particles": boundary}
    # the guard's tolerance: boundary-force walls sit on the geometric surface; fixed layers sample it on the
    # lattice, which blunts the cams' tips by up to a spacing
    margin = (0.05 if boundary is not None else 1.0) * dp
    return SceneSetup(
        x=x, y=y, u=np.zeros(x.size), v=np.zeros(x.size), rho=np.full(x.size, RHO), m=m, kind=kind, group=group,
        wall_motions=motions(p), dp=dp, rho_fluid=RHO, velocity_scale=tip_speed(p),
        nu=p["mu"] / RHO * 1e6,  # Pa s / (kg/m^3) = m^2/s -> mm^2/s
        domain=(-pad, W + pad, -pad, 2 * R + pad), periodic=(False, False),
        solid_test=lambda xs, ys, t: inside_solid(xs, ys, p, t, margin),
        attrs={"rotation": p["rotation"], "boundary": p["boundary"], "tip_speed": tip_speed(p),
               "revolution_period": 60.0 / p["rpm"], "cam_gap_min": gap},
        units={"length": "mm", "time": "s", "velocity": "mm/s", "density": "kg/m^3"}, **extra)


def casing_arcs(width, radius):
    """The casing wall as two arcs (centre, theta0, theta1), counter-clockwise, each from one cusp to the other
    around the outside of its barrel."""
    c = barrel_centres(width, radius)
    top, bottom = cusps(width, radius)
    a_top0 = math.atan2(top[1] - c[0, 1], top[0] - c[0, 0])  # the upper cusp seen from the left centre
    a_top1 = math.atan2(top[1] - c[1, 1], top[0] - c[1, 0])
    return [(c[0], a_top0, 2.0 * math.pi - a_top0),  # left: from the upper cusp round by the left to the lower
            (c[1], -a_top1, a_top1)]  # right: from the lower cusp round by the right to the upper


def force_boundary(p, dp):
    """The boundary-force particles (Sec. 2.6) at spacing boundary_spacing dp: the casing's two arcs (normals
    towards the barrel centres, the cusps excluded), the two cusps as corner particles with both arcs' normals, and
    each cam's triangle with a corner particle at each tip (Fig. 2.2); groups 0 (casing), 1 and 2 (the cams).
    A corner particle takes the normal of the side arriving at it and of the side leaving it, walking the wall
    with the fluid on the left (counter-clockwise round the casing): at the upper cusp the right barrel's arc
    arrives and the left one leaves, at the lower cusp the other way round."""
    from .. import boundary_force as bf

    W, R = p["width"], p["barrel_radius"]
    spacing = p["boundary_spacing"] * dp
    mass = RHO * dp * dp
    arcs = casing_arcs(W, R)
    widths = [R * (t1 - t0) / max(1, int(round(R * (t1 - t0) / spacing))) for _, t0, t1 in arcs]
    parts = [bf.arc_particles(centre, R, t0, t1, spacing, 0, fluid_inside=True, endpoints=False, mass=mass)
             for centre, t0, t1 in arcs]
    c = barrel_centres(W, R)
    top, bottom = cusps(W, R)
    towards = [(c[i] - top) / np.hypot(*(c[i] - top)) for i in range(2)]
    parts.append(bf.corner_particle(top[0], top[1], towards[1], towards[0], 0, spacing, widths[1], widths[0], mass))
    towards = [(c[i] - bottom) / np.hypot(*(c[i] - bottom)) for i in range(2)]
    parts.append(bf.corner_particle(bottom[0], bottom[1], towards[0], towards[1], 0, spacing, widths[0], widths[1],
                                    mass))
    for i, a in enumerate(cam_angles(p)):
        parts.append(bf.polygon_particles(triangle(c[i], p["cam_radius"], a), spacing, i + 1, outward=True,
                                          mass=mass))
    return bf.concat(parts)
