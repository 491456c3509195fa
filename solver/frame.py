"""A frame of reference that turns about a fixed centre: the body acceleration of the spinning box (Section 6.6).

The oscillating box of Section 6.6 turns about its centre c with the angular velocity (6.6.1)

    Omega(t) = A sin(f t),    dOmega/dt = A f cos(f t),    theta(t) = int_0^t Omega = (A/f)(1 - cos f t).

In the frame that turns with the box the walls are at rest and every fluid particle feels, with Omega = Omega z,
r measured from c and v the velocity relative to the frame (the standard result of d/dt|lab = d/dt|rot + Omega x),

    a_frame = -2 Omega z x v  (Coriolis)  -  Omega z x (Omega z x r)  (centrifugal, = +Omega^2 r in 2D)
              -  dOmega/dt z x r  (Euler),

i.e. with z x (a, b) = (-b, a):

    a_x =  2 Omega v + Omega^2 x + dOmega/dt y,
    a_y = -2 Omega u + Omega^2 y - dOmega/dt x.

The solver adds it to the half-step accelerations like the forcing (solver/simulation.py: the body-acceleration
slot, evaluate(n, x, y, u, v, kind, t, ax, ay) at r^1/2, v^1/2, t + dt/2) and books its work with the
time-centred velocity (docs/energy.md). `to_lab` turns a rotating-frame state into the lab frame.
"""
import numpy as np
from numba import prange

from .jit import njit


@njit(cache=True, parallel=True)
def frame_acceleration(n, kind, x, y, u, v, cx, cy, omega, omega_dot, ax, ay):
    """a_frame above into ax, ay for the fluid (kind 0); 0 for walls (they keep their prescribed motion)."""
    om2 = omega * omega
    two_om = 2.0 * omega
    for i in prange(n):
        if kind[i] == 0:
            rx = x[i] - cx
            ry = y[i] - cy
            ax[i] = two_om * v[i] + om2 * rx + omega_dot * ry
            ay[i] = -two_om * u[i] + om2 * ry - omega_dot * rx
        else:
            ax[i] = 0.0
            ay[i] = 0.0


def spin_omega(t, amplitude, frequency):
    """(6.6.1) Omega(t) = A sin(f t)."""
    return amplitude * np.sin(frequency * t)


def spin_omega_dot(t, amplitude, frequency):
    """dOmega/dt = A f cos(f t)."""
    return amplitude * frequency * np.cos(frequency * t)


def spin_angle(t, amplitude, frequency):
    """theta(t) = int_0^t Omega dt' = (A/f)(1 - cos f t): the box's turn from its orientation at t = 0."""
    return amplitude / frequency * (1.0 - np.cos(frequency * t))


def rotate(x, y, theta):
    """(x, y) turned counter-clockwise by theta: R(theta) (x, y)."""
    c, s = np.cos(theta), np.sin(theta)
    return c * x - s * y, s * x + c * y


def to_lab(x, y, u, v, theta, omega, centre=(0.0, 0.0)):
    """A rotating-frame state (positions from the lab origin, velocities relative to the frame) in the lab frame
    of a frame turned by theta with angular velocity omega about `centre` (both frames coincide at theta = 0):
    r_lab - c = R(theta)(r - c), v_lab = R(theta)(v + omega z x (r - c)). The vorticity then is
    omega_lab = omega_rot + 2 omega (the curl of omega z x r is 2 omega)."""
    rx, ry = np.asarray(x, float) - centre[0], np.asarray(y, float) - centre[1]
    xl, yl = rotate(rx, ry, theta)
    ul, vl = rotate(np.asarray(u, float) - omega * ry, np.asarray(v, float) + omega * rx, theta)
    return xl + centre[0], yl + centre[1], ul, vl


def to_rotating(x, y, u, v, theta, omega, centre=(0.0, 0.0)):
    """The inverse of to_lab: a lab state seen from the frame turned by theta with angular velocity omega."""
    rx, ry = rotate(np.asarray(x, float) - centre[0], np.asarray(y, float) - centre[1], -theta)
    ur, vr = rotate(np.asarray(u, float), np.asarray(v, float), -theta)
    return rx + centre[0], ry + centre[1], ur + omega * ry, vr - omega * rx


class SpinningFrame:
    """The body-acceleration slot of a SceneSetup for a frame oscillating as (6.6.1) about `centre`.

    Interface of the slot (solver/simulation.py): `name` (the ledger's diagnostics are NAME_power and
    NAME_energy), evaluate(n, x, y, u, v, kind, t, ax, ay) writes the acceleration of the first n particles,
    diagnostics(t) gives per-row values, attrs() global attributes. It has no state beyond the time."""

    name = "frame"

    def __init__(self, amplitude, frequency, centre=(0.0, 0.0)):
        self.A = float(amplitude)
        self.f = float(frequency)
        self.centre = (float(centre[0]), float(centre[1]))

    def omega(self, t):
        return float(spin_omega(t, self.A, self.f))

    def omega_dot(self, t):
        return float(spin_omega_dot(t, self.A, self.f))

    def angle(self, t):
        return float(spin_angle(t, self.A, self.f))

    def evaluate(self, n, x, y, u, v, kind, t, ax, ay):
        frame_acceleration(n, kind, x, y, u, v, self.centre[0], self.centre[1], self.omega(t), self.omega_dot(t),
                           ax, ay)

    def diagnostics(self, t):
        return {"frame_angle": self.angle(t), "frame_omega": self.omega(t)}

    def describe(self):
        return (f"rotating frame: Omega(t) = {self.A:g} sin({self.f:g} t) about ({self.centre[0]:g}, "
                f"{self.centre[1]:g}); Coriolis, centrifugal and Euler accelerations on the fluid")

