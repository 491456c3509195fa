"""Shared pieces of the captions: percentages (pct, from reports.format, shared with the tables), the target
verdict, the method-preset sentences (wall treatment, kernel, anti-clumping, viscosity) that the validation and
chapter 5 captions both print, and the report-wide solver wall time."""
from __future__ import annotations

import math

import numpy as np

from analysis.targets import meets

from ..format import pct


def _verdict(value, target):
    if value is None or not np.isfinite(value):
        return "could not be evaluated (no finite error)"
    return (f"meets the {pct(target)} target" if meets(value, target)
            else f"FAILS the {pct(target)} target")


def isfinite(x):
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def runtime_total(benchmarks):
    if benchmarks is None or benchmarks.empty:
        return ""
    total = float(benchmarks["s"].sum())
    return (f"Wall time of every solver job as Snakemake measured it ({len(benchmarks)} jobs, "
            f"{total:.4g} s in total, {total / 60:.3g} min). A job that ran in the workflow's warm interpreter "
            "(solver/warm.py) has its memory measured on the process that handed it over, not on the job; a "
            "script's log ends with the job's own CPU time and peak memory.")


# ----------------------------------------------------------------------------------------------- method presets
def _num_text(v):
    try:
        return f"{float(v):g}"
    except (TypeError, ValueError):
        return str(v)


def wall_text(wall_order):
    try:
        order = int(float(wall_order))
    except (TypeError, ValueError):
        return f"walls {wall_order}"
    return ("zeroth-order walls (wall particles carry the wall velocity, Sec. 2.6)" if order == 0 else
            "first-order walls (Morris et al. 1997 extrapolation, β = min(β_max, 1 + d_wall/d_fluid))")


def anticlump_text(eps, form=None, tension=None, n=None):
    eps = float(eps or 0.0)
    tension = float(tension or 0.0) if form == "monaghan" else 0.0
    if eps <= 0 and tension <= 0:
        return "no anti-clumping"
    text = f"anti-clumping ε = {eps:g}" + (f", n = {_num_text(n)}" if n is not None else "")
    if form == "monaghan":
        return text + f", Monaghan (2000) tension form (R = {tension:g}|P|/ρ² for P < 0)"
    return text + " ((2.10.2) as printed)"


def preset_text(a, prefix="cfg_"):
    """The method settings of one preset in words, from a mapping with keys <prefix><key> (summary / ensemble
    attrs: cfg_method, cfg_wall_order, ...) or plain keys (prefix '')."""
    g = (lambda k, d=None: a.get(f"{prefix}{k}", d))
    visc = str(g("viscosity", "?"))
    extra = []
    if g("viscosity_calibration"):
        extra.append(f"{g('viscosity_calibration')} calibration of ν")
    if visc == "monaghan_signal" and g("signal_velocity"):
        extra.append("v_sig = 2(c + |w|)" if g("signal_velocity") == "thesis" else "linear v_sig = c_a + c_b")
    parts = [wall_text(g("wall_order")), f"kernel {g('kernel', '?')}",
             anticlump_text(g("anticlump"), g("anticlump_form"), g("anticlump_tension"), g("anticlump_n")),
             f"viscosity {visc}" + (f" ({', '.join(extra)})" if extra else "")]
    shift = g("shifting")
    if shift is not None and float(shift) > 0:
        parts.append(f"shifting A = {float(shift):g}")
    return "; ".join(parts)
