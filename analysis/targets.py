"""The validation targets, defined once: which config target applies to which scene, on which run it is checked,
and the verdict (met, missed or stopped).

The numbers themselves are the profile's (config `targets:`); this module is the one place that maps a scene to
its target key and its resolution key and decides, from the validation error table, whether the target is met.
Every table, caption, figure and the report's at-a-glance table takes its verdict from `check_target`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

# numpy and pandas are imported inside the functions: the workflow imports this module at every start

# scene -> the key of config `targets:` that holds its tolerance
TARGET_KEY = {"taylor_green": "taylor_green_decay_rel", "couette": "profile_rel", "poiseuille": "profile_rel",
              "lid_driven_cavity": "cavity_rel"}
# scene -> the scene parameter that sets its resolution (run names are f"{key}{n}")
RESOLUTION_KEY = {"taylor_green": "nx", "couette": "ny", "poiseuille": "ny", "lid_driven_cavity": "nx",
                  "decaying_box": "n"}
TARGET_SCENES = ("taylor_green", "couette", "poiseuille", "lid_driven_cavity")
# which error column the verdict reads: the cavity must hold point by point (the largest deviation)
VERDICT_COLUMN = {"lid_driven_cavity": "max_error"}


def scene_tolerance(scene, targets):
    """The scene's tolerance from config `targets:` (None for a scene without a target)."""
    key = TARGET_KEY.get(scene)
    return None if key is None or targets.get(key) is None else float(targets[key])


def scene_targets(targets):
    """{scene: tolerance} for the scenes that have one."""
    return {s: scene_tolerance(s, targets) for s in TARGET_SCENES}


def resolution_key(scene):
    return RESOLUTION_KEY[scene]


def is_stopped(failure):
    """True when ``failure`` (a run's ``failure`` attribute / column) names why a guard stopped the run.

    Missing values (NaN, None, the empty string a finished run carries or a CSV round trip makes of it) are not."""
    if failure is None:
        return False
    if isinstance(failure, float) and math.isnan(failure):
        return False
    import pandas as pd

    try:
        if pd.isna(failure):
            return False
    except (TypeError, ValueError):
        pass
    return bool(str(failure).strip()) and str(failure).strip().lower() != "nan"


def stop_status(failure, stopped_at=None):
    """'stopped at t = T: cause' for a guard-stopped run (``failure`` is the cause), '' for a finished one.

    This text stands in every table and caption in place of a stopped run's number and verdict."""
    if not is_stopped(failure):
        return ""
    try:
        t = float(stopped_at)
    except (TypeError, ValueError):
        t = float("nan")
    when = f"{t:.4g}" if math.isfinite(t) else "?"
    return f"stopped at t = {when}: {str(failure).strip()}"


def row_status(row):
    """'stopped at t = T: cause' of a stopped run's error-table row, '' for a finished one."""
    status = row.get("status") if hasattr(row, "get") else None
    if isinstance(status, str) and status.startswith("stopped at"):
        return status
    failure = row.get("failure") if hasattr(row, "get") else None
    return stop_status(failure, row.get("stopped_at")) if is_stopped(failure) else ""


def verdict_value(row, scene):
    """The number the target is checked on: the error, or for the cavity the largest pointwise deviation."""
    import numpy as np
    import pandas as pd

    col = VERDICT_COLUMN.get(scene, "error")
    v = pd.to_numeric(pd.Series([row.get(col, np.nan)]), errors="coerce").iloc[0]
    if not np.isfinite(v):
        v = pd.to_numeric(pd.Series([row.get("error", np.nan)]), errors="coerce").iloc[0]
    return float(v)


@dataclass
class TargetCheck:
    """The verdict on one scene's target. ``met`` is True / False, or None when it could not be checked
    (``reason`` says why); ``status`` is 'stopped at t = T: cause' when the checked run was stopped (never met)."""
    scene: str
    tolerance: float | None
    value: float = float("nan")
    met: bool | None = None
    status: str = ""
    where: str = ""
    reason: str = ""
    row: dict = field(default_factory=dict)

    @property
    def path(self):
        return self.row.get("path")

    @property
    def verdict(self):
        """'met', 'missed', 'stopped' or 'not checked'."""
        if self.status:
            return "stopped"
        if self.met is None:
            return "not checked"
        return "met" if self.met else "missed"


def _checked_row(ref, scene, targets):
    """(row, where, reason) of the run a scene's target is checked on: Taylor-Green at the target nx and Re,
    the other scenes at the finest resolution."""
    import numpy as np
    import pandas as pd

    if scene == "taylor_green":
        n_t, re_t = int(targets["taylor_green_nx"]), float(targets["taylor_green_re"])
        hit = ref[(ref["resolution"].astype(int) == n_t)
                  & np.isclose(pd.to_numeric(ref.get("re", pd.Series(np.nan, index=ref.index)), errors="coerce"),
                               re_t)]
        if hit.empty:
            return None, "", f"target resolution nx = {n_t}, Re = {re_t:g} not run"
        return hit.iloc[0], f"nx = {n_t}", ""
    row = ref.sort_values("resolution").iloc[-1]
    return row, f"{RESOLUTION_KEY[scene]} = {int(row['resolution'])}", ""


def check_target(errors, scene, targets, reference):
    """The verdict on ``scene``'s target from the validation error table (analysis/validation_errors.csv),
    on the reference variant's run it applies to."""
    tol = scene_tolerance(scene, targets)
    ref = errors[(errors["scene"] == scene) & (errors["variant"].astype(str) == str(reference))]
    if tol is None:
        return TargetCheck(scene, None, reason="no target for this scene")
    if ref.empty:
        return TargetCheck(scene, tol, reason=f"the reference variant {reference} was not run")
    row, where, reason = _checked_row(ref, scene, targets)
    if row is None:
        return TargetCheck(scene, tol, where=reason, reason=reason)
    out = TargetCheck(scene, tol, where=where, row=row.to_dict())
    out.status = row_status(row)
    if out.status:
        out.met = False
        return out
    out.value = verdict_value(row, scene)
    out.met = meets(out.value, tol)
    if not math.isfinite(out.value):
        out.reason = "no finite error"
    return out


def meets(value, tolerance):
    """The one comparison: an error meets a tolerance when it is finite and not above it."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        return False
    return math.isfinite(v) and v <= float(tolerance)
