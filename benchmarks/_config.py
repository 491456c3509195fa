"""What the step benchmark measures against: the scene, the yardstick and the targets (the one place they are set).

The benchmarks/ folder is not a package: bench_step.py and its helpers import each other by module name, with
this folder on sys.path (it is when a script here is run; the tests add it).
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

# the yardstick, relative to the repository root: run as a subprocess, never imported or copied
DEFAULT_REF = "../shared/bench/reference_rates.py"
# the scene: the yardstick's kernel, smoothing length and periodicity
PARAMS = {"kernel": "wendland_c2", "h_over_dp": 1.95, "viscosity": "monaghan_signal", "shifting": 0}

# targets, both for the whole step at TARGET_N^2 particles
TARGET_N = 300
TARGET_STEP_RATIO = 0.35  # 1 thread: at most 0.35x the yardstick's ns per particle (1 thread)
TARGET_SPEEDUP = 1.85  # 2 threads at least 1.85x faster than 1
# cost against size (1 thread): flat within +-15 % of the TARGET_N^2 figure from 100^2 to 1000^2, 50^2 at most 1.5x
# the TARGET_N^2 figure, and 1000^2 in at most 1.5 GB (peak resident memory of the timing process)
TARGET_FLAT = 0.15
TARGET_FLAT_SIZES = (100, 1000)
TARGET_SMALL_N, TARGET_SMALL_RATIO = 50, 1.5
TARGET_MEMORY_N, TARGET_MEMORY_GB = 1000, 1.5


# the split of a step: category -> column label (benchmarks/_step_worker.py's _category assigns call paths)
SPLIT = {"full_rates_eval": "full rate eval", "density_rate_pass": "density-rate pass", "rebuild": "rebuild",
         "integrator": "integrator", "guards": "guards", "other": "other"}


def log(*a):
    print(*a, file=sys.stderr, flush=True)
