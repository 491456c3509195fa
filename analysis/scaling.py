"""Parallel scaling of sphmix runs (thesis Sec. 2.12, Fig. 2.5): speed-up, efficiency and a cost model.

Pure functions: run attributes (docs/interfaces.md: ranks, threads, decomposition, step_time_median_s,
ghost_time_s, ghost_fraction, comm_bytes_per_rank_per_step, comm_messages_per_rank_per_step, n_fluid,
n_steps, loop_time_s, wall_time_s) in, pandas / dicts out.

Cost model of one step of an nx^2 periodic lattice on P ranks in px x py blocks (1 thread per rank):

    T(P) = C (nx / nx0)^2 / (e P)  +  s G(P)  +  alpha m k(P)  +  b R(P) / beta   (e = 1, or calibrated for P > 1)

C     compute time per step of the nx0 lattice on one core: T(1) (1 - ghost fraction of the 1-rank run)
s G   building ghosts: G = ghost particles per rank (a band of L = ceil(2 h/dp) layers along the 4 block
      edges, periodic or remote, ~ block perimeter), s = ghost time per step of the 1-rank run / G(1)
alpha latency, beta bandwidth (ping-pong); k(P) = neighbour ranks of a block (2 per direction split, +4 corners
      if both are split), m = messages per neighbour per step; R(P) = remote ghosts per rank (edges shared with
      other ranks), b = bytes per remote ghost per step. m and b come from the measured multi-rank run with the
      most ranks (per-rank volume scaled by the block perimeter); without one they are assumed.
e     compute efficiency of multi-rank runs: 1 in the plain model; in the calibrated variant the value that makes
      the model reproduce that run's measured time (load imbalance, ranks sharing memory bandwidth, a busy
      machine), kept for every P > 1, so the calibrated model reproduces both T(1) and T(P_m).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

__all__ = [
    "run_record",
    "square_blocks",
    "decomposition_of_record",
    "ghost_counts",
    "scaling_table",
    "fit_model",
    "model_step_time",
    "model_table",
    "scaling_targets",
    "cores_used",
]

# without a multi-rank run: 8 float64 fields per ghost, sent twice a step (two rate evaluations), and
# 3 messages per neighbour per step (two ghost exchanges, one migration)
ASSUMED_BYTES_PER_GHOST = 2 * 8 * 8
ASSUMED_MESSAGES_PER_NEIGHBOUR = 3.0


def _num(attrs, key, default=math.nan):
    try:
        v = attrs.get(key, default)
        return default if v is None else float(v)
    except (TypeError, ValueError):
        return default


def run_record(attrs, nx=None):
    """One run's scaling numbers from its netCDF global attributes (a dict-like).

    step_time_s is the median step time (step_time_median_s); runs written before it existed fall back to
    loop_time_s / n_steps (step_time_source says which).
    """
    ranks = int(_num(attrs, "ranks", 1))
    threads = int(_num(attrs, "threads", 1))
    n_steps = int(_num(attrs, "n_steps", 0))
    loop = _num(attrs, "loop_time_s")
    median = _num(attrs, "step_time_median_s")
    if np.isfinite(median) and median > 0:
        step, source = median, "median"
    else:
        step, source = (loop / n_steps if n_steps else math.nan), "loop mean"
    n_fluid = int(_num(attrs, "n_fluid", 0))
    comm_default = 0.0 if ranks == 1 else math.nan
    fraction = _num(attrs, "ghost_fraction")
    if not np.isfinite(fraction) and np.isfinite(_num(attrs, "ghost_time_s")) and loop > 0:
        fraction = _num(attrs, "ghost_time_s") / loop
    return {
        "ranks": ranks,
        "threads": threads,
        "cores": ranks * threads,
        "decomposition": str(attrs.get("decomposition", "1x1" if ranks == 1 else "")),
        "nx": int(nx) if nx is not None else int(round(math.sqrt(n_fluid))),
        "particles": n_fluid,
        "n_steps": n_steps,
        "step_time_s": step,
        "step_time_source": source,
        "ghost_time_s": _num(attrs, "ghost_time_s"),
        "ghost_fraction": fraction,
        "comm_bytes_per_rank_per_step": _num(attrs, "comm_bytes_per_rank_per_step", comm_default),
        "comm_messages_per_rank_per_step": _num(attrs, "comm_messages_per_rank_per_step", comm_default),
        "loop_time_s": loop,
        "wall_time_s": _num(attrs, "wall_time_s"),
    }


def cores_used(benchmark_tsv):
    """cpu_time / wall seconds of a Snakemake benchmark record: the cores a job really got (nan if unknown)."""
    try:
        df = pd.read_csv(benchmark_tsv, sep="\t")
        cpu, wall = float(df["cpu_time"].iloc[-1]), float(df["s"].iloc[-1])
    except (OSError, KeyError, IndexError, ValueError, pd.errors.EmptyDataError):
        return math.nan
    return cpu / wall if wall > 0 else math.nan


def square_blocks(ranks):
    """The most nearly square px x py = ranks (px >= py): the grid the solver chooses on a square domain
    (solver.parallel.choose_blocks(ranks, 1, 1); tests/analysis/test_scaling_decomposition.py checks they agree)."""
    ranks = int(ranks)
    py = max(d for d in range(1, int(math.isqrt(ranks)) + 1) if ranks % d == 0)
    return ranks // py, py


def decomposition_of_record(text, ranks=None):
    """The block grid a scaling run recorded ('2x1' -> (2, 1)); when it recorded none, or one inconsistent with
    its rank count, the grid the solver would have chosen, square_blocks(ranks) (None without ranks). Unlike
    solver.parallel.parse_decomposition, which validates user input, this reads records and never raises."""
    try:
        px, py = (int(v) for v in str(text).lower().split("x"))
        if px >= 1 and py >= 1 and (ranks is None or px * py == int(ranks)):
            return px, py
    except ValueError:
        pass
    return square_blocks(ranks) if ranks is not None else None


def ghost_counts(nx, px, py, layers):
    """(ghosts per rank, remote ghosts per rank, neighbour ranks) of an nx^2 periodic lattice in px x py blocks.

    A block of (nx/px) x (nx/py) particles has a band of `layers` ghost layers along each edge plus 4 corner
    squares; an edge is remote (exchanged with another rank) when its direction is split.
    """
    bx, by, L = nx / px, nx / py, float(layers)
    ghosts = 2 * L * (bx + by) + 4 * L * L
    split_x, split_y = px > 1, py > 1
    remote = (2 * L * by if split_x else 0.0) + (2 * L * bx if split_y else 0.0) \
        + (4 * L * L if split_x and split_y else 0.0)
    neighbours = (2 if split_x else 0) + (2 if split_y else 0) + (4 if split_x and split_y else 0)
    return ghosts, remote, neighbours


def scaling_table(records, strong_nx, weak_n1, weak_threads=1):
    """One row per (study, run): strong runs at strong_nx, weak runs at nx = round(weak_n1 sqrt(P)).

    strong: speedup = T(1 rank, 1 thread) / T, efficiency = speedup / cores.
    weak:   efficiency = T(1) / T at fixed particles per rank; speedup = ranks x efficiency (scaled speed-up).
    """
    df = pd.DataFrame(list(records))
    cols = ["study", "ranks", "threads", "cores", "decomposition", "nx", "particles", "particles_per_rank",
            "n_steps", "step_time_s", "core_ns_per_particle_step", "speedup", "efficiency", "ghost_fraction",
            "comm_bytes_per_rank_per_step", "comm_messages_per_rank_per_step", "cpu_cores_used", "step_time_source",
            "loop_time_s", "wall_time_s"]
    if df.empty:
        return pd.DataFrame(columns=cols)
    df["particles_per_rank"] = df["particles"] / df["ranks"]
    if "cpu_cores_used" not in df.columns:
        df["cpu_cores_used"] = math.nan
    df["core_ns_per_particle_step"] = 1e9 * df["step_time_s"] * df["cores"] / df["particles"].where(df["particles"] > 0)
    out = []
    # which study a run belongs to: its `studies` list if given (the workflow's), else its nx
    member = (lambda st: df["studies"].map(lambda v: st in v)) if "studies" in df.columns else None
    strong = df[member("strong") if member else df["nx"] == int(strong_nx)].copy()
    base = strong[(strong["ranks"] == 1) & (strong["threads"] == 1)]
    t1 = float(base["step_time_s"].iloc[0]) if len(base) else math.nan
    strong["speedup"] = t1 / strong["step_time_s"]
    strong["efficiency"] = strong["speedup"] / strong["cores"]
    strong["study"] = "strong"
    out.append(strong.sort_values(["cores", "ranks"]))
    weak_nx = {p: int(round(weak_n1 * math.sqrt(p))) for p in df["ranks"].unique()}
    weak = df[member("weak") if member else
              (df["threads"] == int(weak_threads)) & (df["nx"] == df["ranks"].map(weak_nx))].copy()
    wbase = weak[weak["ranks"] == 1]
    tw = float(wbase["step_time_s"].iloc[0]) if len(wbase) else math.nan
    weak["efficiency"] = tw / weak["step_time_s"]
    weak["speedup"] = weak["efficiency"] * weak["ranks"]
    weak["study"] = "weak"
    out.append(weak.sort_values("ranks"))
    table = pd.concat(out, ignore_index=True)
    return table[cols]


def fit_model(table, latency_s, bandwidth_bytes_per_s, h_over_dp=1.95):
    """Parameters of the cost model (module docstring) from the strong rows of scaling_table."""
    strong = table[table["study"] == "strong"]
    base = strong[(strong["ranks"] == 1) & (strong["threads"] == 1)]
    if base.empty:
        raise ValueError("the cost model needs the 1-rank, 1-thread strong-scaling run")
    b = base.iloc[0]
    nx0, t1 = int(b["nx"]), float(b["step_time_s"])
    f1 = float(b["ghost_fraction"]) if np.isfinite(b["ghost_fraction"]) else 0.0
    layers = int(math.ceil(2 * h_over_dp - 1e-9))
    g1, _, _ = ghost_counts(nx0, 1, 1, layers)
    params = {
        "nx0": nx0, "t1_s": t1, "ghost_fraction_1": f1, "compute_s": t1 * (1 - f1),
        "ghost_cost_s_per_particle": t1 * f1 / g1, "layers": layers,
        "latency_s": float(latency_s), "bandwidth_bytes_per_s": float(bandwidth_bytes_per_s),
        "bytes_per_remote_ghost": float(ASSUMED_BYTES_PER_GHOST),
        "messages_per_neighbour": ASSUMED_MESSAGES_PER_NEIGHBOUR,
        "comm_source": "assumed (no multi-rank run measured)",
        "calibrated_at_ranks": None, "calibrated_decomposition": None, "compute_efficiency": 1.0,
    }
    multi = strong[(strong["ranks"] > 1) & (strong["threads"] == 1)
                   & np.isfinite(strong["comm_bytes_per_rank_per_step"])]
    if len(multi):
        m = multi.sort_values("ranks").iloc[-1]
        px, py = decomposition_of_record(m["decomposition"], m["ranks"])
        _, remote, neighbours = ghost_counts(nx0, px, py, layers)
        if remote > 0 and neighbours > 0:
            params["bytes_per_remote_ghost"] = float(m["comm_bytes_per_rank_per_step"]) / remote
            params["messages_per_neighbour"] = float(m["comm_messages_per_rank_per_step"]) / neighbours
            params["comm_source"] = f"measured at {int(m['ranks'])} ranks ({px}x{py})"
        params["calibrated_at_ranks"] = int(m["ranks"])
        params["calibrated_decomposition"] = f"{px}x{py}"
        compute, local, wire = model_parts(params, m["ranks"], nx0, (px, py))
        left = float(m["step_time_s"]) - local - wire
        if left > 0:
            params["compute_efficiency"] = compute / left
    return params


def model_parts(params, ranks, nx, decomposition=None):
    """(compute, ghost building, wire) seconds per step of the model, without the calibration offset."""
    px, py = decomposition or square_blocks(ranks)
    ghosts, remote, neighbours = ghost_counts(nx, px, py, params["layers"])
    compute = params["compute_s"] * (nx / params["nx0"]) ** 2 / (px * py)
    local = params["ghost_cost_s_per_particle"] * ghosts
    wire = (params["latency_s"] * params["messages_per_neighbour"] * neighbours
            + params["bytes_per_remote_ghost"] * remote / params["bandwidth_bytes_per_s"])
    return compute, local, wire


def model_step_time(params, ranks, nx, decomposition=None, calibrated=True):
    """Model time per step of an nx^2 lattice on `ranks` ranks (1 thread each)."""
    compute, local, wire = model_parts(params, ranks, nx, decomposition)
    if calibrated and int(ranks) > 1:
        compute /= params["compute_efficiency"]
    return compute + local + wire


def model_table(params, table, extrapolate_ranks, weak_n1):
    """Model against measurement, and the extrapolation: rows per (study, ranks) for 1-thread runs."""
    rows = []
    for study in ("strong", "weak"):
        measured = table[(table["study"] == study) & (table["threads"] == 1)]
        ranks = sorted(set(int(r) for r in measured["ranks"]) | set(int(r) for r in extrapolate_ranks) | {1})
        nx_of = (lambda p: params["nx0"]) if study == "strong" else (lambda p: int(round(weak_n1 * math.sqrt(p))))
        base_model = model_step_time(params, 1, nx_of(1), calibrated=False)
        for p in ranks:
            nx = nx_of(p)
            hit = measured[measured["ranks"] == p]
            dec = decomposition_of_record(hit["decomposition"].iloc[0], p) if len(hit) else square_blocks(p)
            compute, local, wire = model_parts(params, p, nx, dec)
            t_model = compute + local + wire
            t_cal = model_step_time(params, p, nx, dec, calibrated=True)
            _, remote, neighbours = ghost_counts(nx, dec[0], dec[1], params["layers"])
            t_meas = float(hit["step_time_s"].iloc[0]) if len(hit) else math.nan
            row = {"study": study, "ranks": p, "nx": nx, "decomposition": f"{dec[0]}x{dec[1]}",
                   "particles_per_rank": nx * nx / p, "measured": bool(len(hit)),
                   "measured_step_time_s": t_meas, "model_step_time_s": t_model, "calibrated_step_time_s": t_cal,
                   "model_error": t_model / t_meas - 1 if np.isfinite(t_meas) else math.nan,
                   "ghost_fraction_model": (local + wire) / t_model,
                   "comm_bytes_per_rank_per_step": params["bytes_per_remote_ghost"] * remote,
                   "comm_messages_per_rank_per_step": params["messages_per_neighbour"] * neighbours}
            if study == "strong":
                row["speedup_model"] = params["t1_s"] / t_model
                row["speedup_calibrated"] = params["t1_s"] / t_cal
                row["efficiency_model"] = row["speedup_model"] / p
                row["efficiency_calibrated"] = row["speedup_calibrated"] / p
            else:
                row["efficiency_model"] = base_model / t_model
                row["efficiency_calibrated"] = base_model / t_cal
                row["speedup_model"] = row["efficiency_model"] * p
                row["speedup_calibrated"] = row["efficiency_calibrated"] * p
            rows.append(row)
    cols = ["study", "ranks", "nx", "decomposition", "particles_per_rank", "measured", "measured_step_time_s",
            "model_step_time_s", "calibrated_step_time_s", "model_error", "speedup_model", "speedup_calibrated",
            "efficiency_model", "efficiency_calibrated", "ghost_fraction_model", "comm_bytes_per_rank_per_step",
            "comm_messages_per_rank_per_step"]
    return pd.DataFrame(rows, columns=cols)


def scaling_targets(table, targets):
    """The two issue targets at nx = targets['scaling_nx']: 2-rank speed-up and 2-rank ghost fraction.

    Returns {'speedup': {...}, 'ghost_fraction': {...}}, each with value, target, met (None = not checked)
    and why (a short reason when not checked).
    """
    nx = int(targets.get("scaling_nx", 700))
    strong = table[(table["study"] == "strong") & (table["nx"] == nx)]
    two = strong[(strong["ranks"] == 2) & (strong["threads"] == 1)]
    one = strong[(strong["ranks"] == 1) & (strong["threads"] == 1)]
    sp_t, gf_t = float(targets.get("scaling_speedup_2ranks", 1.7)), float(targets.get("scaling_ghost_fraction", 0.15))
    out = {"nx": nx,
           "speedup": {"value": math.nan, "target": sp_t, "met": None, "why": ""},
           "ghost_fraction": {"value": math.nan, "target": gf_t, "met": None, "why": ""}}
    if one.empty or two.empty:
        why = f"no {'1-rank' if one.empty else '2-rank'} (1 thread) run at nx = {nx} in this profile"
        out["speedup"]["why"] = out["ghost_fraction"]["why"] = why
        return out
    sp = float(two["speedup"].iloc[0])
    out["speedup"].update(value=sp, met=bool(sp >= sp_t), t1=float(one["step_time_s"].iloc[0]),
                          t2=float(two["step_time_s"].iloc[0]))
    gf = float(two["ghost_fraction"].iloc[0])
    if np.isfinite(gf):
        out["ghost_fraction"].update(value=gf, met=bool(gf < gf_t))
    else:
        out["ghost_fraction"]["why"] = "the 2-rank run has no ghost_fraction attribute"
    return out
