"""Scene parameters: each key has a type, a default, units and a one-line description.

Every scene takes the COMMON keys (physics, time control, outputs) plus its own. Values from the command
line (`--set key=value`) and from YAML files are checked here; a bad key or value raises InputError with
one line naming the key and what is allowed.
"""
from dataclasses import dataclass

import yaml

from ..errors import InputError
from ..kernels import KERNEL_SUPPORT, equal_width_h_over_dp
from .base import default_wall_layers


@dataclass(frozen=True)
class Param:
    name: str
    default: object
    units: str
    doc: str
    kind: type = float  # float, int, bool, str, list
    choices: tuple = ()
    minimum: float = None
    exclusive_minimum: bool = False
    maximum: float = None
    nullable: bool = False

    def check(self, value):
        """Coerce and validate one value; raise InputError naming the key."""
        if value is None:
            if self.nullable:
                return None
            raise InputError(f"{self.name}: a value is required")
        v = value
        try:
            if self.kind is bool:
                if isinstance(v, str) and v.lower() in ("true", "false", "yes", "no", "1", "0"):
                    v = v.lower() in ("true", "yes", "1")
                elif not isinstance(v, bool):
                    raise ValueError
            elif self.kind is int:
                if isinstance(v, str):
                    v = float(v)
                if isinstance(v, bool) or (isinstance(v, float) and not v.is_integer()):
                    raise ValueError
                v = int(v)
            elif self.kind is float:
                if isinstance(v, bool):
                    raise ValueError
                v = float(v)
                if v != v or v in (float("inf"), float("-inf")):
                    raise ValueError
            elif self.kind is str:
                if not isinstance(v, str):
                    raise ValueError
            elif self.kind is list:
                if isinstance(v, (int, float)) and not isinstance(v, bool):
                    v = [v]
                if not isinstance(v, (list, tuple)):
                    raise ValueError
                v = [float(t) for t in v]
        except (TypeError, ValueError):
            raise InputError(f"{self.name}: expected {self.kind.__name__}, got {value!r}") from None
        if self.choices and v not in self.choices:
            raise InputError(f"{self.name}: {v!r} is not one of {', '.join(map(str, self.choices))}")
        if self.minimum is not None and self.kind in (int, float):
            if v < self.minimum or (self.exclusive_minimum and v == self.minimum):
                op = ">" if self.exclusive_minimum else ">="
                raise InputError(f"{self.name}: must be {op} {self.minimum}, got {v}")
        if self.maximum is not None and self.kind in (int, float) and v > self.maximum:
            raise InputError(f"{self.name}: must be <= {self.maximum}, got {v}")
        if self.kind is list and self.minimum is not None and any(t < self.minimum for t in v):
            raise InputError(f"{self.name}: every entry must be >= {self.minimum}")
        return v


def _p(*args, **kw):
    return Param(*args, **kw)


METHODS = ("sphmix", "thesis")

COMMON = [
    _p("method", "sphmix", "-", "method preset: thesis (what the thesis did: zeroth-order walls, anti-clumping "
       "(2.10.2) with the cubic spline, no shifting, continuity density, continuum viscosity mapping, the signal velocity of 2.5.18) "
       "or sphmix (our method: the scene's defaults with first-order walls and the lattice viscosity calibration); "
       "keys given explicitly override the preset", str, METHODS),
    _p("kernel", "wendland_c2", "-", "SPH kernel: cubic_spline (2.4.5), wendland_c2 (2.4.6), "
       "generalised_cubic (7.2.2, spline point q0); beyond the thesis wendland_c4, wendland_c6 (Sec. 7.3's higher "
       "Wendland orders, support 2h) and quintic_spline (support 3h: 2.25 times the neighbours)", str,
       ("cubic_spline", "wendland_c2", "generalised_cubic", "wendland_c4", "wendland_c6", "quintic_spline")),
    _p("q0", 1.0, "-", "spline point of generalised_cubic (q = r/h), in (0, 2]: beyond 2 the kernel (7.2.2) is "
       "discontinuous at its support and not normalised", float, minimum=0.0, exclusive_minimum=True, maximum=2.0),
    _p("generalised_cubic_beta", "exact", "-", "beta of generalised_cubic (7.2.2): exact, 5/(pi (16 - 2 q0^2)), "
       "which normalises it; printed, the thesis' 10/(pi (32 + 4 q0^3)), whose kernel integrates to 0.78 at q0 = 1 "
       "and 0.51 at q0 = 1.5 (every SPH sum and gradient scaled by that; the viscosity mapping keeps the exact "
       "kernel)", str, ("exact", "printed")),
    _p("h_over_dp", 1.95, "-", "smoothing length over particle spacing; unset, the kernels beyond the thesis take the "
       "h/dp of Wendland C2's width (second moment) at the scene's default: wendland_c4 x 1.145 (2.23 for 1.95), "
       "wendland_c6 x 1.273 (2.48), quintic_spline x 0.758 (1.48), so every kernel resolves the same scales "
       "(Taylor-Green Re 100, nx 40: decay-rate errors -0.9 % for C2, C4 and C6, -0.6 % quintic)", float, minimum=0.5),
    _p("viscosity", "monaghan_signal", "-", "viscosity form: monaghan_signal (2.5.18), monaghan_gingold "
       "(2.5.14), cleary (2.5.17, C = 19.8 with nu_c = 16 nu / C so it hits nu), cleary_literal (2.5.17 with "
       "nu_c = nu as printed: 1.24 times too viscous), morris (2.5.19), none", str,
       ("monaghan_signal", "monaghan_gingold", "cleary", "cleary_literal", "morris", "none")),
    _p("signal_velocity", "thesis", "-", "signal velocity of monaghan_signal: thesis, v_sig = 2(c + |w|) as (2.5.18) "
       "prints it (the |w| part adds a viscosity ~ |grad v| h / c that no mapping includes), or linear (beyond the "
       "thesis), v_sig = c_a + c_b, a linear viscosity that the mapping to nu describes", str, ("thesis", "linear")),
    _p("viscosity_calibration", "continuum", "-", "how nu sets an artificial form's parameter: continuum (the "
       "integral limit of the pair sum, solver/viscosity.py) or lattice (beyond the thesis: the same moment summed "
       "over the square lattice at this h_over_dp, so the form hits nu on the lattice)", str,
       ("continuum", "lattice")),
    _p("sound_speed", 10.0, "velocity scale", "sound speed c0 in units of the scene's velocity scale",
       float, minimum=0.0, exclusive_minimum=True),
    _p("density", "continuity", "-", "density from the continuity equation (2.5.5) or by summation (2.5.3)",
       str, ("continuity", "summation")),
    _p("smoothing_length", "constant", "-", "constant: h = h_over_dp dp everywhere; variable: h_a = h_over_dp "
       "(m_a/rho_a)^(1/2) (2.8.1, 6.3.5), updated after every density update, pair kernels of h_ab = (h_a + h_b)/2 "
       "(2.8.3); not with density summation", str, ("constant", "variable")),
    _p("omega_correction", False, "-", "with smoothing_length variable: the Omega_a of (6.3.10) in continuity "
       "(6.3.9) and momentum (6.3.11, read with P_a/(Omega_a rho_a^2) + P_b/(Omega_b rho_b^2))", bool),
    _p("reinit_every", 0, "steps", "re-initialise density by the Shepard-corrected sum (6.3.4) every N steps "
       "(0 = never)", int, minimum=0),
    _p("mean_density", "free", "-", "free: the continuity density evolves as it will; fixed (beyond the thesis, closed "
       "boxes): after every step the fluid's (and each wall kind's) mean density sum m / sum(m/rho) is scaled back to "
       "its initial value, removing a uniform drift (measured under the Taylor shift of 40f5b76 in the decaying box: "
       "+1.5 % by t = 4 at n = 120; the shift's density now keeps the mean, so no preset needs it); the "
       "elastic-energy change is booked in smoothing_energy", str, ("free", "fixed")),
    _p("rho0_ratio", 1.0, "-", "EOS reference density over fluid density (< 1 adds a background pressure)",
       float, minimum=0.0, exclusive_minimum=True),
    _p("anticlump", 0.0, "-", "anti-clumping strength eps of (2.10.2); thesis 0.01 with the cubic spline; "
       "0 = off", float, minimum=0.0),
    _p("anticlump_form", "thesis", "-", "thesis: (2.10.2) as printed, f_ab = eps (P_a/rho_a^2 + P_b/rho_b^2) "
       "(W/W(dp))^n (it strengthens the attraction under tension); monaghan: Monaghan (2000), f_ab = R_ab (W/W(dp))^n "
       "with R_a = anticlump_tension |P_a|/rho_a^2 for P_a < 0, and eps (P_a/rho_a^2 + P_b/rho_b^2) when both "
       "pressures are positive", str, ("thesis", "monaghan")),
    _p("anticlump_tension", 0.2, "-", "Monaghan (2000)'s strength under tension (anticlump_form monaghan)", float,
       minimum=0.0),
    _p("shifting", 0.0, "-", "particle shifting strength A (beyond the thesis): each step dr = -D grad C with "
       "D = A h U dt (U the scene's velocity scale), so kappa = A U dt / h per step, capped at 0.9 x the kernel's "
       "stability bound 2/peak (0.707 for Wendland C2); rho moves as shift_density says, v as shift_velocity says, and "
       "the energy change is booked (shifting_energy); 0 = off", float, minimum=0.0),
    _p("shift_density", "mean", "-", "how a shifted particle's density moves: mean, by dr . grad rho (the field "
       "carried along) plus the fluid's mean change of the kernel sums the displacement makes (continuity with dr for "
       "v dt), so the mean of rho_cont - rho_sum and the volume sum m/rho stay put; kernel_sum, by that change itself "
       "particle by particle (rho_cont - rho_sum stays put per particle, but a disordered start's offsets become "
       "density noise and Taylor-Green then decays 11-51 % too slowly)", str, ("mean", "kernel_sum")),
    _p("shift_velocity", "keep", "-", "what a shifted particle's velocity does: taylor, v + dr . grad v (first "
       "order, changes momentum and kinetic energy); keep, v unchanged (momentum and kinetic energy untouched)",
       str, ("taylor", "keep")),
    _p("anticlump_n", 4, "-", "exponent n of (2.10.2)", int, minimum=1),
    _p("t_end", 1.0, "time", "end time", float, minimum=0.0, exclusive_minimum=True),
    _p("seed", 0, "-", "seed of every random draw", int, minimum=0),
    _p("dt", 0.0, "time", "fixed time step (0 = adaptive from 2.7.12, 2.7.13 and the force condition)",
       float, minimum=0.0),
    _p("cfl", 0.8, "-", "Courant factor of (2.7.12): dt1 = cfl h / (c_a + c_b)", float, minimum=0.0,
       exclusive_minimum=True),
    _p("visc_factor", 0.125, "-", "viscous factor of (2.7.13): dt2 = visc_factor h^2 / nu", float,
       minimum=0.0, exclusive_minimum=True),
    _p("force_factor", 0.25, "-", "force condition: dt3 = force_factor sqrt(h / max|a|)", float,
       minimum=0.0, exclusive_minimum=True),
    _p("n_snapshots", 4, "-", "snapshots evenly spaced in time after t = 0 (the initial state is always "
       "stored and the final state is always the last)", int, minimum=1),
    _p("snapshot_times", None, "time", "explicit snapshot times (overrides n_snapshots)", list, minimum=0.0,
       nullable=True),
    _p("snapshot_accelerations", False, "-", "also store in every snapshot the accelerations of the last step's "
       "rate evaluation (its half step): total ax, ay, viscous avx, avy and forcing afx, afy (for power spectra)",
       bool),
    _p("tracks_every", 0, "steps", "store the positions of tracked fluid particles every N steps between tracks_start "
       "and tracks_end (pair dispersion, Section 6.2.7); 0 = no tracks", int, minimum=0),
    _p("tracks_start", 0.0, "time", "start of the tracks window", float, minimum=0.0),
    _p("tracks_end", None, "time", "end of the tracks window (null = t_end)", float, minimum=0.0, nullable=True),
    _p("tracks_particles", 0, "-", "how many fluid particles to track, a sample drawn with the run's seed; 0 = "
       "every fluid particle", int, minimum=0),
    _p("diag_every", 10, "steps", "steps between diagnostics", int, minimum=1),
    _p("checkpoint_interval", 600.0, "s (wall clock)", "wall-clock seconds between checkpoints (0 = never)",
       float, minimum=0.0),
    _p("max_steps", 1_000_000, "steps", "step budget: a run whose estimated step count exceeds it is refused "
       "as stiff unless allow_stiff", int, minimum=1),
    _p("allow_stiff", False, "-", "run even if the estimated step count exceeds max_steps", bool),
    _p("density_bound", 0.1, "-", "guard: stop when max |rho/rho_fluid - 1| exceeds this", float, minimum=0.0,
       exclusive_minimum=True),
    _p("wall_order", 1, "-", "no-slip order of plane walls: 1 = Morris et al. (1997) extrapolation of the wall "
       "velocity in the viscous term (Section 2.6), 0 = wall particles carry the wall velocity", int, (0, 1)),
    _p("wall_beta_max", 3.0, "-", "cap of the extrapolation factor beta = 1 + d_wall/d_fluid of wall_order 1 "
       "(Morris et al. use 1.5; 8 would leave a lattice's four layers uncapped but makes the cavity's lid "
       "corners unstable)", float, minimum=1.0),
    _p("decomposition", "auto", "-", "MPI block grid PXxPY (e.g. 2x1; px * py = ranks) or auto (the grid with the "
       "shortest block perimeter); the answer does not depend on it", str),
    _p("wall_layers", None, "-", "layers of fixed SPH particles in each no-slip wall; null (the default): enough "
       "for the kernel support, max(4, ceil(support h_over_dp)) with support 2h (3h for quintic_spline), so 4 for "
       "the 2h kernels up to h_over_dp 2 and 6 for quintic_spline at 1.95; fewer than the support needs is an error",
       int, minimum=1, nullable=True),
    # boundary-force particles (Section 2.6): every scene takes these keys, they act only on scenes with them
    _p("boundary_beta", 0.02, "-", "strength of the boundary-force particles (2.6.4), whose beta the thesis leaves "
       "undefined: Monaghan & Kos's beta = boundary_beta c0^2 / N (PySPH's 0.02); acts only on scenes with "
       "boundary-force particles", float, minimum=0.0),
    _p("boundary_dt_factor", 10.0, "-", "time step of the boundary-force particles (2.7.14): dt = boundary_dt_factor "
       "min N / c0 over the repelling pairs; 10 is the printed N / (0.1 c_s); acts only on scenes with boundary-force "
       "particles", float, minimum=0.0, exclusive_minimum=True),
]


def resolve(scene_name, scene_params, overrides, scene_presets=None):
    """Merge defaults and overrides; every key must be known. Returns a flat dict with key `scene`.

    ``scene_presets`` (a scene's PRESETS: method -> keys) are the scene's own choices of a method preset, applied
    to the keys not given explicitly before the common preset (which may depend on the kernel they choose)."""
    specs = {p.name: p for p in COMMON}
    for p in scene_params:
        specs[p.name] = p  # a scene may change a common default (e.g. t_end)
    out = {"scene": scene_name}
    for name, p in specs.items():
        out[name] = p.default
    for key, value in overrides.items():
        if key == "scene":
            continue
        if key not in specs:
            raise InputError(f"unknown key '{key}' for scene {scene_name} (see `sphmix scenes {scene_name}`)")
        out[key] = specs[key].check(value)
    for name, p in specs.items():
        if name not in overrides:
            out[name] = p.check(p.default) if p.default is not None else None
    for key, value in (scene_presets or {}).get(out["method"], {}).items():
        if key not in overrides and key in specs:
            out[key] = specs[key].check(value)
    for key, value in preset(out["method"], out["kernel"]).items():
        if key not in overrides and key in specs:
            out[key] = value
    if "h_over_dp" not in overrides:  # unset: the kernels beyond the thesis at Wendland C2's width
        out["h_over_dp"] = equal_width_h_over_dp(out["kernel"], out["h_over_dp"])
    if "wall_layers" in out and out["wall_layers"] is None:  # unset: follows the kernel support
        out["wall_layers"] = default_wall_layers(KERNEL_SUPPORT[out["kernel"]], out["h_over_dp"])
    return out


def preset(method, kernel):
    """The keys a method preset sets (explicit keys override them). sphmix is the scenes' own defaults plus
    first-order walls and the lattice calibration of the viscosity; thesis is Sections 2.5-2.10 and 5.1 as the thesis ran them."""
    if method == "thesis":
        return {
            "wall_order": 0,  # stationary wall particles carrying the wall velocity (Sections 2.6, 5.1, 8.1.2)
            "anticlump": 0.01 if kernel == "cubic_spline" else 0.0,  # (2.10.2), every cubic-spline run
            "anticlump_n": 4,
            "anticlump_form": "thesis",
            "shifting": 0.0,
            "density": "continuity",  # (2.5.5)
            "viscosity_calibration": "continuum",
            "signal_velocity": "thesis",
        }
    return {"wall_order": 1, "viscosity_calibration": "lattice"}


def parse_set(items):
    """['key=value', ...] -> dict, values parsed as YAML scalars (so 1e-3, true, [0.1, 0.2] work)."""
    out = {}
    for item in items or []:
        if "=" not in item:
            raise InputError(f"--set {item!r}: expected key=value")
        k, v = item.split("=", 1)
        k = k.strip()
        if not k:
            raise InputError(f"--set {item!r}: empty key")
        try:
            val = yaml.safe_load(v) if v.strip() else None
        except yaml.YAMLError:
            val = v
        if isinstance(val, str):  # YAML 1.1 reads 1e-5 (no dot) as a string
            try:
                val = float(val)
            except ValueError:
                pass
        out[k] = val
    return out


def specs_for(scene_params):
    specs = {p.name: p for p in COMMON}
    for p in scene_params:
        specs[p.name] = p
    return list(specs.values())
