"""Random-walk forcing of Section 6.1.1 (Lilly 1969, Molenaar et al. 2004).

Each integer wave vector k with kmin <= |k| <= kmax carries a complex vorticity amplitude a_k that follows
Lilly's random walk (6.1.1),

    a_k^n = A sqrt(1 - sigma^2) exp(i pi g_k) + sigma a_k^(n-1),    g_k ~ N(0, 1) drawn every step,

with sigma from the correlation time tau and the current step by (6.1.5), sigma = (1 - dt/2tau)/(1 + dt/2tau),
so the amplitudes decorrelate over tau whatever the step. The velocity forcing (6.1.7), (6.1.8), (6.1.10) is

    F(r) = sum_k B_k (k_y, -k_x) sin(pi k.r / L + phi_k),   B_k = |a_k| L / (pi |k|^2),   phi_k = arg a_k,

i.e. F = sum_k (L / (pi |k|^2)) (k_y, -k_x) Im(a_k e^{i pi k.r/L}): divergence-free, and its curl is
-Re sum_k a_k e^{i pi k.r/L}, which is -Q of (6.1.9) read as the real field (the sign is the convention of
(6.1.8); the statistics do not depend on it).

Mode sets (`modes`): `full` gives each of the integer vectors its own amplitude (108 for 7..9: the literal
sum); `half_plane` keeps one of each pair k, -k (54), which describe the same real mode, so it injects half the
power. The field is evaluated separably: e^{i pi k.r/L} = e^{i pi k_x x/L} e^{i pi k_y y/L}, the factors by
recurrence from one cosine and sine per direction (a
polynomial, so the loop vectorises), and the pair k, -k of the full set folded into one
amplitude a_k + conj(a_-k) (the k and -k terms of F are equal for that amplitude), so a particle costs 2 sincos
and about 12 flops per half-plane mode.

The phase law (`phase`): `gaussian` is (6.1.1) as printed, g ~ N(0, 1). Its phase factor has a non-zero mean, so
the walk is NOT independent of the step (as Section 6.3.1 takes it to be): each mode carries a steady real part
m ~ A c sqrt(4 tau / dt), a fixed pattern m sum_k cos(pi k.r/L) centred on the box (53 per unit time^2 at the box
centre at the thesis' dt, twice that at dt/4). `uniform` draws g uniformly on [-1, 1), a phase uniform on the
circle with mean zero: the same |a| statistics without the steady part, so the forcing then depends on the step
only through (6.1.5). The power bound below holds for the zero-mean part only.

Stationary statistics (used by the tests): |exp(i pi g)| = 1 and E[exp(i pi g)] = exp(-pi^2/2) = c (gaussian; 0 for
uniform), so the mean amplitude is m = A c sqrt((1 + sigma)/(1 - sigma)) (real) and
<|a|^2> = A^2 (1 + 2 sigma c^2/(1 - sigma)),
A^2 to 0.5 % at sigma = 0.98; the fluctuation a - m decorrelates as sigma^j = exp(-j dt/tau) to O((dt/tau)^3).
With stationary |a_k|^2 = A^2 the mean square force is <|F|^2> = sum_k f^2 A^2 L^2 / (2 pi^2 |k|^2) (f the
amplitude factor), and an Ornstein-Uhlenbeck force of correlation time tau can give a particle at most
<|F|^2> tau of power per unit mass (what a fluid at rest takes from it; advection and dissipation lower it):
`power_bound`, which with the gaussian law leaves out the steady part's work m^2 sum_k (...) on a flow it sets up.
"""
import json
import math

import numpy as np
from numba import prange

from .jit import njit

MODE_SETS = ("full", "half_plane")
PHASE_LAWS = ("gaussian", "uniform")  # the law of g in exp(i pi g): as printed (6.1.1), or uniform on [-1, 1)


def shell_vectors(kmin, kmax):
    """Every integer vector (k_x, k_y) with kmin <= |k| <= kmax, as two int arrays (lexicographic order)."""
    r = np.arange(-int(kmax), int(kmax) + 1)
    kx, ky = np.meshgrid(r, r, indexing="ij")
    k2 = kx * kx + ky * ky
    sel = (k2 >= kmin * kmin) & (k2 <= kmax * kmax)
    return kx[sel].astype(np.int64), ky[sel].astype(np.int64)


def in_half_plane(kx, ky):
    """The representative of each pair k, -k: k_x > 0, or k_x = 0 and k_y > 0."""
    return (kx > 0) | ((kx == 0) & (ky > 0))


def sigma_for(dt, tau):
    """(6.1.5)."""
    x = 0.5 * dt / tau
    return (1.0 - x) / (1.0 + x)


BLOCK = 64  # particles per parallel task of force_field: its inner loops run over a block (they vectorise)
TWOPI_HI = 6.283185307179586  # 2 pi in two parts (Cody-Waite reduction)
TWOPI_LO = 2.4492935982947064e-16
INV_TWOPI = 0.15915494309189535


@njit(inline="always")
def cos_sin(t):
    """(cos t, sin t) without library calls, so a loop of them vectorises: t reduced to r in [-pi, pi], the
    Taylor series of e^{i r/4} to r^17 (error < 1e-16 there), squared twice. Absolute error ~1e-15."""
    q = math.floor(t * INV_TWOPI + 0.5)
    r = ((t - q * TWOPI_HI) - q * TWOPI_LO) * 0.25
    z = r * r
    s = r * (1.0 + z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 + z * (
        -1.0 / 39916800 + z * (1.0 / 6227020800 + z * (-1.0 / 1307674368000 + z / 355687428096000))))))))
    c = 1.0 + z * (-0.5 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 + z * (-1.0 / 3628800 + z * (
        1.0 / 479001600 + z * (-1.0 / 87178291200 + z / 20922789888000)))))))
    c, s = c * c - s * s, 2.0 * s * c
    return c * c - s * s, 2.0 * s * c


@njit(cache=True, parallel=True, fastmath={"contract"})
def force_field(n, kind, x, y, scale, kmax, mkx, mky, br, bi, wx, wy, fx, fy):
    """fx, fy[i] = sum_m (wx_m, wy_m) Im(b_m e^{i scale (kx_m x + ky_m y)}) for fluid particles, 0 for walls.
    The modes have kx >= 0 and |ky| <= kmax; e^{i scale j x} (j = 0..kmax) and e^{i scale j y}
    (j = -kmax..kmax) come by recurrence from one cos_sin each. Blocks of particles, so every inner loop runs
    over a block; a particle's value does not depend on the thread count."""
    nm = mkx.shape[0]
    for c in prange((n + BLOCK - 1) // BLOCK):
        exr = np.empty((kmax + 1, BLOCK))
        exi = np.empty((kmax + 1, BLOCK))
        eyr = np.empty((2 * kmax + 1, BLOCK))
        eyi = np.empty((2 * kmax + 1, BLOCK))
        sx = np.zeros(BLOCK)
        sy = np.zeros(BLOCK)
        i0 = c * BLOCK
        nb = min(n, i0 + BLOCK) - i0
        for b in range(nb):
            exr[0, b], exi[0, b] = 1.0, 0.0
            eyr[kmax, b], eyi[kmax, b] = 1.0, 0.0
            exr[1, b], exi[1, b] = cos_sin(scale * x[i0 + b])
            eyr[kmax + 1, b], eyi[kmax + 1, b] = cos_sin(scale * y[i0 + b])
        for j in range(2, kmax + 1):
            for b in range(nb):
                exr[j, b] = exr[j - 1, b] * exr[1, b] - exi[j - 1, b] * exi[1, b]
                exi[j, b] = exr[j - 1, b] * exi[1, b] + exi[j - 1, b] * exr[1, b]
                eyr[kmax + j, b] = eyr[kmax + j - 1, b] * eyr[kmax + 1, b] - eyi[kmax + j - 1, b] * eyi[kmax + 1, b]
                eyi[kmax + j, b] = eyr[kmax + j - 1, b] * eyi[kmax + 1, b] + eyi[kmax + j - 1, b] * eyr[kmax + 1, b]
        for j in range(1, kmax + 1):
            for b in range(nb):
                eyr[kmax - j, b] = eyr[kmax + j, b]
                eyi[kmax - j, b] = -eyi[kmax + j, b]
        for m in range(nm):
            a = mkx[m]
            q = mky[m] + kmax
            brm, bim, wxm, wym = br[m], bi[m], wx[m], wy[m]
            for b in range(nb):
                er = exr[a, b] * eyr[q, b] - exi[a, b] * eyi[q, b]
                ei = exr[a, b] * eyi[q, b] + exi[a, b] * eyr[q, b]
                s = brm * ei + bim * er  # Im(b e)
                sx[b] += wxm * s
                sy[b] += wym * s
        for b in range(nb):
            fluid = kind[i0 + b] == 0
            fx[i0 + b] = sx[b] if fluid else 0.0
            fy[i0 + b] = sy[b] if fluid else 0.0


class LillyForcing:
    """The forcing of Section 6.1.1 as the solver uses it: advance(dt) once per step (on every rank, with the same
    seed, so every rank holds the same amplitudes), then evaluate(...) at the particles. state()/load_state() carry
    the amplitudes and the random generator through checkpoints."""

    def __init__(self, amplitude, tau, kmin=7, kmax=9, modes="full", factor=1.0, seed=0, half_length=1.0,
                 phase="gaussian", amplitude_length=None):
        if modes not in MODE_SETS:
            raise ValueError(f"modes must be one of {MODE_SETS}")
        if phase not in PHASE_LAWS:
            raise ValueError(f"phase must be one of {PHASE_LAWS}")
        self.phase = phase
        self.A = float(amplitude)
        self.tau = float(tau)
        self.kmin, self.kmax = int(kmin), int(kmax)
        self.modes = modes
        self.factor = float(factor)
        self.L = float(half_length)
        # the length in B_k = |a_k| L / (pi |k|^2) of (6.1.10): the half-width as printed, or a reading (the box
        # width 2L, the forced box's forcing_length); the wave numbers pi k / L keep the half-width
        self.La = self.L if amplitude_length is None else float(amplitude_length)
        kx, ky = shell_vectors(self.kmin, self.kmax)
        if modes == "half_plane":
            keep = in_half_plane(kx, ky)
            kx, ky = kx[keep], ky[keep]
        self.kx, self.ky = kx, ky  # one amplitude per listed vector
        self.rng = np.random.default_rng(seed)
        self.a = self.A * np.exp(1j * np.pi * self._draw(kx.shape[0]))  # |a| = A at t = 0
        # evaluation over the half plane: vector index of k and (full set) of -k
        half = in_half_plane(kx, ky)
        self.hkx, self.hky = kx[half], ky[half]
        index = {(int(a), int(b)): i for i, (a, b) in enumerate(zip(kx, ky))}
        self._plus = np.flatnonzero(half)
        self._minus = (np.array([index[(-int(a), -int(b))] for a, b in zip(self.hkx, self.hky)], np.int64)
                       if modes == "full" else None)
        c = self.factor * self.La / (np.pi * (self.hkx ** 2 + self.hky ** 2))  # (6.1.10)
        self.wx = c * self.hky  # (6.1.8)
        self.wy = -c * self.hkx
        self.scale = np.pi / self.L

    @property
    def n_modes(self):
        return self.kx.shape[0]

    def advance(self, dt):
        """One step of the random walk (6.1.1) with sigma from (6.1.5)."""
        s = sigma_for(dt, self.tau)
        g = self._draw(self.n_modes)
        self.a = self.A * math.sqrt(max(1.0 - s * s, 0.0)) * np.exp(1j * np.pi * g) + s * self.a

    def _draw(self, k):
        """k values of g of (6.1.1): standard normal as printed, or uniform on [-1, 1) (a zero-mean phase)."""
        if self.phase == "uniform":
            return self.rng.uniform(-1.0, 1.0, k)
        return self.rng.standard_normal(k)

    def folded(self):
        """The half-plane amplitudes b_k the field is evaluated with: a_k + conj(a_-k) (full set) or a_k."""
        b = self.a[self._plus]
        if self._minus is not None:
            b = b + np.conj(self.a[self._minus])
        return b

    def evaluate(self, n, x, y, kind, fx, fy):
        """F(r) of (6.1.7)-(6.1.10) at the first n particles into fx, fy (0 for walls)."""
        b = self.folded()
        force_field(n, kind, x, y, self.scale, self.kmax, self.hkx, self.hky, np.ascontiguousarray(b.real),
                    np.ascontiguousarray(b.imag), self.wx, self.wy, fx, fy)

    def vorticity(self, x, y):
        """Q(r) = Re sum_k a_k e^{i pi k.r/L} (6.1.9, real part), times the amplitude factor (and La/L with the
        width reading of (6.1.10)): curl F = -Q."""
        ph = self.scale * (np.outer(x, self.kx) + np.outer(y, self.ky))
        return self.factor * (self.La / self.L) * np.real(np.exp(1j * ph) @ self.a)

    def mean_square_force(self):
        """<|F|^2> per unit mass with every |a_k|^2 at its stationary A^2."""
        k2 = self.kx ** 2 + self.ky ** 2
        return float(np.sum(self.factor ** 2 * self.A ** 2 * self.La ** 2 / (2.0 * np.pi ** 2 * k2)))

    def power_bound(self):
        """<|F|^2> tau: the most power per unit mass this force can give (a fluid at rest, no dissipation)."""
        return self.mean_square_force() * self.tau

    def state(self):
        return {"forcing_a": self.a.copy(), "forcing_rng": np.array(json.dumps(self.rng.bit_generator.state))}

    def load_state(self, d):
        self.a = np.array(d["forcing_a"], dtype=np.complex128)
        self.rng.bit_generator.state = json.loads(str(d["forcing_rng"]))

    def describe(self):
        return (f"Lilly forcing: A = {self.A:g}, tau = {self.tau:g}, {self.kmin} <= |k| <= {self.kmax}, "
                f"{self.n_modes} modes ({self.modes}), {self.phase} phase, factor {self.factor:g}, length "
                f"{self.La:g} in (6.1.10): <|F|^2> = "
                f"{self.mean_square_force():.4g}, power bound <|F|^2> tau = {self.power_bound():.4g} per unit mass")
