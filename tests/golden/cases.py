"""The golden runs: one table of cases shared by tests/golden/regenerate.py (which writes NAME.npz here) and
tests/solver/test_golden_runs.py (which reruns each case and compares it with NAME.npz bit for bit), so the two
cannot drift; plus the run, the file layout and the comparison both use.

Each case is one scene at a tiny size under one method preset (thesis or sphmix), advanced a fixed number of
steps: enough that every term the preset uses there has acted on the stored state (walls with zeroth- or
first-order no-slip, the sliding lid and wall, the body force, Lilly's forcing, the rotating frame and rotating
walls, shifting, anti-clumping, boundary-force particles, variable h, the neighbour-list rebuilds).

A file holds the final particles sorted by id (x, y, u, v, rho, kind, and h with a variable h), every scalar of
Simulation.diagnostics() (the energy ledger: kinetic, elastic, viscous, external, smoothing, wall, anti-clumping,
shifting, forcing, body, boundary, total and residual; momenta, density error, powers, ...) as diag/NAME, the
clock as state/time, state/n_steps, state/last_dt, and `meta`: a JSON string with the case (scene, method,
overrides, steps) and the versions that made it (numpy, numba, python, platform, solver source hash, git HEAD).
"""
import json
import platform
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

GOLDEN_DIR = Path(__file__).resolve().parent
REPO = GOLDEN_DIR.parents[1]
REGENERATE = ".venv/bin/python tests/golden/regenerate.py"
COMMON = {"checkpoint_interval": 0}  # no wall-clock checkpoints: the run is advanced in memory only
STEPS = 40


@dataclass(frozen=True)
class Case:
    name: str
    scene: str
    method: str  # the method preset, thesis or sphmix
    overrides: dict = field(default_factory=dict)  # size keys and what else makes a tiny run sensible
    steps: int = STEPS

    def all_overrides(self):
        return {**COMMON, "method": self.method, **self.overrides}

    @property
    def path(self):
        return GOLDEN_DIR / f"{self.name}.npz"

    def describe(self):
        return {"name": self.name, "scene": self.scene, "method": self.method,
                "overrides": self.all_overrides(), "steps": self.steps}


def _both(scene, overrides, steps=STEPS):
    return [Case(f"{scene}-{m}", scene, m, dict(overrides), steps) for m in ("thesis", "sphmix")]


# sizes: a few hundred to ~1100 particles, walls included; the random initial fields of the boxes take few
# Chebyshev modes (the coarse lattice resolves no more). What each preset switches on is in the comments.
CASE_LIST = [
    # periodic; thesis: Monaghan's signal viscosity, no shifting; sphmix: Morris' viscosity, shifting 17
    *_both("taylor_green", {"nx": 20}),
    # the upper wall slides / a body force drives; thesis: wall_order 0; sphmix: wall_order 1, Morris
    *_both("couette", {"ny": 12}),
    *_both("poiseuille", {"ny": 12}),
    *_both("lid_driven_cavity", {"nx": 16}),  # the sliding lid and its corners
    # thesis: cubic spline with anti-clumping 0.01; sphmix: Wendland C2, Morris, shifting 17
    *_both("decaying_box", {"n": 20, "modes": 8}),
    # Lilly's forcing at the fixed dt; thesis: gaussian phase, rho0 0.995 rho; sphmix: uniform phase, shifting 17
    *_both("forced_box", {"n": 16}),
    # the rotating frame's body acceleration (no scene preset: the common ones)
    *_both("spinning_box", {"n": 16, "modes": 8}),
    # the lab frame: the walls rotate (zeroth order only)
    Case("spinning_box-thesis-lab", "spinning_box", "thesis", {"n": 16, "modes": 8, "frame": "lab"}),
    # fast cams; thesis: boundary-force particles, cubic spline, anti-clumping, variable h; sphmix: fixed-layer
    # walls turning with the cams, Wendland C2, constant h
    *_both("twin_cam", {"n_across": 40, "rpm": 6.0, "spin_up": 0.5}),
]
CASES = {c.name: c for c in CASE_LIST}
assert len(CASES) == len(CASE_LIST), "case names must be unique"


def run(case):
    """Build and advance the case; its result as the flat dict of arrays a golden file stores (without meta)."""
    import solver

    sim = solver.build(case.scene, case.all_overrides())
    sim.advance(case.steps)
    p = sim.particles()
    out = {k: np.asarray(p[k]) for k in ("x", "y", "u", "v", "rho", "kind", "h") if k in p}
    for k, val in sim.diagnostics().items():
        out[f"diag/{k}"] = np.asarray(val, dtype=np.float64)
    out["state/time"] = np.asarray(sim.time, dtype=np.float64)
    out["state/n_steps"] = np.asarray(sim.n_steps, dtype=np.int64)
    out["state/last_dt"] = np.asarray(sim.last_dt, dtype=np.float64)
    return out


def metadata(case, result):
    """The case and the versions a golden file was made with (JSON)."""
    import numba

    from solver.source_hash import solver_hash

    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True, text=True,
                              check=True).stdout.strip()
        dirty = bool(subprocess.run(["git", "status", "--porcelain", "--", "solver"], cwd=REPO,
                                    capture_output=True, text=True, check=True).stdout.strip())
    except (OSError, subprocess.CalledProcessError):
        head, dirty = "unknown", None
    return json.dumps(case.describe() | {
        "n_particles": int(result["x"].shape[0]), "n_fluid": int(np.count_nonzero(result["kind"] == 0)),
        "numpy": np.__version__, "numba": numba.__version__, "python": platform.python_version(),
        "platform": f"{platform.system()} {platform.machine()}", "solver_hash": solver_hash(),
        "git_head": head, "solver_dirty": dirty}, sort_keys=True)


def write(case, result):
    np.savez_compressed(case.path, meta=np.asarray(metadata(case, result)), **result)


def load(case):
    """The stored arrays of the case (meta parsed into a dict under 'meta')."""
    with np.load(case.path, allow_pickle=False) as z:
        ref = {k: z[k] for k in z.files}
    ref["meta"] = json.loads(str(ref["meta"]))
    return ref


def differences(ref, got):
    """One line per stored array that `got` does not reproduce bit for bit (np.array_equal, same dtype and shape):
    the largest absolute and relative difference and how many entries differ. Arrays only `got` has are not
    compared (a new diagnostic moves no old number)."""
    out = []
    for k in sorted(ref):
        if k == "meta":
            continue
        want = ref[k]
        if k not in got:
            out.append(f"{k}: missing from the run")
            continue
        have = np.asarray(got[k])
        if have.shape != want.shape or have.dtype != want.dtype:
            out.append(f"{k}: shape/dtype {have.shape} {have.dtype}, stored {want.shape} {want.dtype}")
            continue
        if np.array_equal(have, want):
            continue
        w = want.astype(np.float64)
        d = np.abs(have.astype(np.float64) - w)
        bad = d != 0  # also holds where either is nan (nan != 0 is True)
        scale = np.abs(w)
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.where(scale > 0, d / scale, np.inf)
        out.append(f"{k}: {int(np.count_nonzero(bad))}/{want.size} differ, max abs {np.nanmax(d):.3e}, "
                   f"max rel {np.nanmax(rel[bad]) if np.any(bad) else 0.0:.3e}")
    return out

