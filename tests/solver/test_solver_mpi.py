"""MPI domain decomposition (Section 2.12): the same answer on any rank count.

For a periodic Taylor-Green run and a walled (lid-driven cavity) run, 2 ranks give diagnostics equal to
1e-10 relative and particle positions equal to 1e-9 of the box size after 200 steps (the neighbour sums run
in an order that does not depend on the cut, so in practice the particle data agree bit for bit; only
global sums of the diagnostics may differ in the last bits). The same holds, after ~100 steps, for the channel
flows (a sliding belt across a cut, the body-force power), the decaying box, density by summation, the
Shepard re-initialisation, anti-clumping and shifting. Checkpoints written by 2 ranks resume on 1
and the other way round. The launcher is the venv's Open MPI (bash .ci/setup installs it)."""
import os
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from solver.parallel import Domain, SerialComm, choose_blocks, parse_decomposition
from solver.errors import InputError
from solver.runner import PROCESS_ATTRS, same_config
from solver.scenes import parse_set

from sph_helpers import mpiexec, run_cli, run_mpi, sphmix_cmd

HERE = Path(__file__).resolve().parent
# without mpiexec these tests skip, unless SPHMIX_REQUIRE_MPI is set (CI): then they run and fail (test_mpiexec_found)
needs_mpi = pytest.mark.skipif(mpiexec() is None and not os.environ.get("SPHMIX_REQUIRE_MPI"),
                               reason="no mpiexec: run bash .ci/setup (SPHMIX_REQUIRE_MPI=1 makes this a failure)")


@needs_mpi
def test_mpiexec_found():
    """With SPHMIX_REQUIRE_MPI set, a missing mpiexec is one clear failure here (the other tests fail too)."""
    assert mpiexec() is not None, "no mpiexec although SPHMIX_REQUIRE_MPI is set: run bash .ci/setup"

TG = ["--set", "nx=30", "--set", "jitter=0.3", "--set", "dt=0.002", "--set", "t_end=0.4",  # 200 steps
      "--set", "diag_every=10", "--set", "checkpoint_interval=0", "--quiet"]
CAVITY = ["--set", "nx=20", "--set", "dt=0.0036", "--set", "t_end=0.72",  # 200 steps
          "--set", "diag_every=10", "--set", "checkpoint_interval=0", "--quiet"]
RANK_ATTRS = set(PROCESS_ATTRS) | {"ranks", "decomposition", "threads"}


def _open(path):
    with xr.open_dataset(path) as ds:
        return ds.load()


def assert_same_run(a, b, diag_rel=1e-10, pos_rel=1e-9):
    """The rank-count invariance of the issue: positions to pos_rel of the box, diagnostics to diag_rel of
    their scale (the largest magnitude of the series; M U for momenta, which are near zero)."""
    assert a.attrs["n_steps"] == b.attrs["n_steps"]
    np.testing.assert_array_equal(a["particle"].values, b["particle"].values)
    np.testing.assert_array_equal(a["kind"].values, b["kind"].values)
    box = max(a.attrs["domain_xmax"] - a.attrs["domain_xmin"], a.attrs["domain_ymax"] - a.attrs["domain_ymin"])
    for k in ("x", "y"):
        assert float(np.abs(a[k] - b[k]).max()) <= pos_rel * box, k
    for k in ("u", "v"):
        assert float(np.abs(a[k] - b[k]).max()) <= pos_rel * a.attrs["velocity_scale"], k
    mass_u = float(a.attrs["rho_ref"]) * box ** 2 * a.attrs["velocity_scale"]
    for k in a.data_vars:
        if a[k].dims != ("time",):
            continue
        if k.startswith("momentum") or k == "angular_momentum":
            scale = mass_u
        elif k == "energy_residual" or k.endswith("_energy"):  # near-zero series: on the energy scale
            scale = max(float(np.abs(a[k]).max()), float(np.abs(a["kinetic_energy"]).max()))
        elif k.endswith("_power"):  # the pressure's share can be round-off: on the scale of every power
            scale = max(float(np.abs(a[j]).max()) for j in a.data_vars if j.endswith("_power"))
        else:
            scale = float(np.abs(a[k]).max())
        diff = float(np.abs(a[k] - b[k]).max())
        assert diff <= diag_rel * max(scale, 1e-300), (k, diff, scale)
    for k, v in a.attrs.items():
        if k == "config":  # equal but for the block grid
            assert same_config(b.attrs[k], yaml.safe_load(v)), k
        elif k not in RANK_ATTRS and k != "git_commit":
            assert b.attrs[k] == v, k


# ------------------------------------------------------------------------------------- decomposition rules
def test_auto_decomposition_minimises_block_perimeter():
    assert choose_blocks(1, 1.0, 1.0) == (1, 1)
    assert choose_blocks(2, 1.0, 1.0) == (2, 1)
    assert choose_blocks(4, 1.0, 1.0) == (2, 2)
    assert choose_blocks(36, 1.0, 1.0) == (6, 6)
    assert choose_blocks(4, 4.0, 1.0) == (4, 1)  # a long channel is cut across its length
    assert choose_blocks(2, 0.2, 1.0) == (1, 2)
    assert choose_blocks(7, 1.0, 1.0) in ((7, 1), (1, 7))


def test_decomposition_key_is_checked():
    assert parse_decomposition("auto", 4) is None
    assert parse_decomposition("4x1", 4) == (4, 1)
    for bad in ("3x1", "2by2", "0x4", "x"):
        with pytest.raises(InputError):
            parse_decomposition(bad, 4)


class _Rank:
    def __init__(self, rank):
        self.rank = rank


def test_blocks_narrower_than_the_ghost_margin_are_refused():
    with pytest.raises(InputError, match="narrower than the ghost margin"):
        Domain(_Rank(0), (8, 1), (0.0, 1.0, 0.0, 1.0), (True, True), 0.2)
    Domain(_Rank(0), (4, 1), (0.0, 1.0, 0.0, 1.0), (True, True), 0.2)  # 0.25 wide: fine


def test_neighbours_of_a_periodic_two_by_one_grid():
    """Rank 0 of 2x1 periodic: both x neighbours are rank 1 (one across the periodic edge, shifted by a
    period), the y neighbours are itself (shifted), the walled variant has no y neighbours."""
    d = Domain(_Rank(0), (2, 1), (0.0, 2.0, 0.0, 1.0), (True, True), 0.1)
    links = dict(zip([(-1, 0), (1, 0), (0, -1), (0, 1)], [d.links[i] for i in (3, 4, 1, 6)]))
    assert links[(1, 0)] == (1, 0.0, 0.0)
    assert links[(-1, 0)] == (1, 2.0, 0.0)
    assert links[(0, 1)] == (0, 0.0, -1.0) and links[(0, -1)] == (0, 0.0, 1.0)
    w = Domain(_Rank(0), (2, 1), (0.0, 2.0, 0.0, 1.0), (True, False), 0.1)
    assert w.links[1] is None and w.links[6] is None


def test_serial_run_does_not_import_mpi4py(tmp_path):
    import os
    import subprocess

    code = ("import sys, solver; s = solver.build('taylor_green', {'nx': 12}); s.advance(2); "
            "print('mpi4py' in sys.modules, s.comm.size)")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMI", "PMIX"))}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["False", "1"]


# ------------------------------------------------------------------------------------- rank-count invariance
@needs_mpi
@pytest.mark.parametrize("ranks,grid,threads", [(2, "2x1", 1), (4, "2x2", 1), (2, "2x1", 2)])
def test_taylor_green_p_ranks_equal_one(tmp_path, ranks, grid, threads):
    """4 ranks, or 2 ranks of 2 numba threads, oversubscribe the 2 cores: slower, but the answer must not
    change."""
    r1 = run_cli(["run", "taylor_green", *TG, "--out", "one.nc"], tmp_path)
    assert r1.returncode == 0, r1.stderr
    r2 = run_mpi(ranks, sphmix_cmd() + ["run", "taylor_green", *TG, "--out", "two.nc"], tmp_path,
                 threads=threads)
    assert r2.returncode == 0, r2.stderr
    a, b = _open(tmp_path / "one.nc"), _open(tmp_path / "two.nc")
    assert a.attrs["n_steps"] == 200
    assert b.attrs["ranks"] == ranks and b.attrs["decomposition"] == grid and b.attrs["threads"] == threads
    assert b.attrs["comm_bytes_per_rank_per_step"] > 0 and a.attrs["comm_bytes_per_rank_per_step"] == 0
    assert_same_run(a, b)


@needs_mpi
@pytest.mark.parametrize("decomposition", ["2x1", "1x2", "2x2"])
def test_walled_cavity_p_ranks_equal_one(tmp_path, decomposition):
    """Walls with first-order extrapolation, a sliding lid and corners, cut across either axis."""
    r1 = run_cli(["run", "lid_driven_cavity", *CAVITY, "--out", "one.nc"], tmp_path)
    assert r1.returncode == 0, r1.stderr
    ranks = int(decomposition[0]) * int(decomposition[2])
    r2 = run_mpi(ranks, sphmix_cmd() + ["run", "lid_driven_cavity", *CAVITY, "--set",
                                    f"decomposition={decomposition}", "--out", "two.nc"], tmp_path)
    assert r2.returncode == 0, r2.stderr
    a, b = _open(tmp_path / "one.nc"), _open(tmp_path / "two.nc")
    assert a.attrs["n_steps"] == 200 and b.attrs["decomposition"] == decomposition
    assert_same_run(a, b)


# the other scenes and options, ~100 steps each on small lattices: (scene, --set keys of both runs, block grid of
# the 2-rank run, a diagnostic that must be non-zero to show the option acted in this run, or None)
CHANNEL = ["ny=10", "dt=0.001", "t_end=0.1"]  # 100 steps (+2 that land on snapshot times), 12 columns of 0.1 mm
SMALL_TG = ["nx=20", "jitter=0.3", "dt=0.002", "t_end=0.2"]  # 100 steps
SMALL_CAVITY = ["nx=16", "dt=0.0045", "t_end=0.45"]  # 100 steps
OPTIONS = {
    # the sliding upper wall is cut across its length: its particles migrate between the ranks
    "couette_belt_across_cut": ("couette", CHANNEL, "2x1", "wall_energy"),
    # the body-force power (external_energy) is a sum over the ranks
    "poiseuille_body_force": ("poiseuille", CHANNEL, "2x1", "external_energy"),
    "decaying_box": ("decaying_box", ["n=20", "t_end=0.27"], "2x1", None),  # 102 adaptive steps
    # the density sum (2.5.3) over fluid and wall ghosts, the cut between the lid and the bottom wall
    "density_summation": ("lid_driven_cavity", SMALL_CAVITY + ["density=summation"], "1x2", None),
    # the Shepard re-initialisation (6.3.4) every 5 steps, the cut across the lid
    "reinit_every": ("lid_driven_cavity", SMALL_CAVITY + ["reinit_every=5"], "2x1", "smoothing_energy"),
    "anticlump_thesis": ("taylor_green", SMALL_TG + ["method=thesis", "kernel=cubic_spline", "anticlump=0.01"],
                         "2x1", "anticlump_energy"),
    # 20 is also the scene's default (so the TG runs above shift too); set here so that this case keeps it
    "shifting": ("taylor_green", SMALL_TG + ["shifting=20"], "1x2", "shifting_energy"),
    # the mean-density constraint: global sums of mass and volume of the fluid and of the walls over the ranks
    "mean_density_fixed": ("decaying_box", ["n=20", "t_end=0.27", "shifting=20", "mean_density=fixed"], "2x1",
                           "smoothing_energy"),
    # the random walk is drawn on every rank from the same seed; the forcing power is a sum over the ranks
    "forced_box_walls": ("forced_box", ["n=20", "t_end=0.39"], "2x1", "forcing_energy"),  # 100 fixed steps
    "forced_box_periodic": ("forced_box", ["n=20", "t_end=0.39", "boundary=periodic"], "1x2", "forcing_energy"),
    # a 3h kernel: the ghost margin 3h (1 + skin) across the cut, 6 wall layers from the unset wall_layers
    "quintic_spline_3h": ("forced_box", ["n=20", "t_end=0.39", "kernel=quintic_spline"], "2x1", "forcing_energy"),
    # the frame acceleration's power is a sum over the ranks; in the lab frame the turning walls cross the cut
    "spinning_box_rotating": ("spinning_box", ["n=20", "t_end=0.5"], "2x1", "frame_energy"),  # ~100 steps
    "spinning_box_lab": ("spinning_box", ["n=20", "t_end=0.5", "frame=lab", "wall_order=0"], "1x2", "wall_energy"),
}


@needs_mpi
@pytest.mark.parametrize("case", list(OPTIONS))
def test_scenes_and_options_p_ranks_equal_one(tmp_path, case):
    """Each scene and option that has its own parallel path (ghosts of walls and belts, global sums,
    re-initialisation, pair forces of anti-clumping, the shifting gradient): 2 ranks equal 1 to the tolerances
    above, and the option did act (its energy account is non-zero)."""
    scene, sets, decomposition, acted = OPTIONS[case]
    args = ["run", scene, *[a for kv in sets + ["diag_every=10", "checkpoint_interval=0"] for a in ("--set", kv)],
            "--quiet"]
    r1 = run_cli(args + ["--out", "one.nc"], tmp_path)
    assert r1.returncode == 0, r1.stderr
    r2 = run_mpi(2, sphmix_cmd() + args + ["--set", f"decomposition={decomposition}", "--out", "two.nc"], tmp_path)
    assert r2.returncode == 0, r2.stderr
    a, b = _open(tmp_path / "one.nc"), _open(tmp_path / "two.nc")
    assert a.attrs["n_steps"] >= 100 and b.attrs["ranks"] == 2 and b.attrs["decomposition"] == decomposition
    config = yaml.safe_load(a.attrs["config"])
    for k, v in parse_set(sets).items():
        assert config[k] == v, k
    if acted is not None:
        assert float(np.abs(a[acted]).max()) > 0 and float(np.abs(b[acted]).max()) > 0, acted
    assert_same_run(a, b)


@needs_mpi
@pytest.mark.parametrize("writer,reader", [(2, 1), (1, 2)])
def test_checkpoint_of_p_ranks_resumes_on_q(tmp_path, writer, reader):
    """Stopped after its 3rd checkpoint on `writer` ranks, resumed on `reader` ranks: the file equals an
    uninterrupted 1-rank run."""
    sets = ["nx=16", "jitter=0.2", "dt=0.002", "t_end=0.1", "diag_every=5", "checkpoint_interval=1e-9",
            "n_snapshots=3"]
    driver = [sys.executable, str(HERE / "mpi_interrupt.py"), "taylor_green", "cut.nc", "3", *sets]
    cut = run_mpi(writer, driver, tmp_path) if writer > 1 else run_cli_python(driver, tmp_path)
    assert cut.returncode == 0, cut.stderr
    assert (tmp_path / "cut.nc.ckpt.npz").exists() and not (tmp_path / "cut.nc").exists()
    assert (tmp_path / "cut.nc.ckpt.snaps").exists()  # rank 0's spool of the frames
    args = ["run", "taylor_green", *[a for s in sets for a in ("--set", s)], "--quiet"]
    res = run_mpi(reader, sphmix_cmd() + args + ["--resume", "--out", "cut.nc"], tmp_path) if reader > 1 \
        else run_cli(args + ["--resume", "--out", "cut.nc"], tmp_path)
    assert res.returncode == 0, res.stderr
    ref = run_cli(args + ["--out", "ref.nc"], tmp_path)
    assert ref.returncode == 0, ref.stderr
    assert_same_run(_open(tmp_path / "ref.nc"), _open(tmp_path / "cut.nc"))
    assert not (tmp_path / "cut.nc.ckpt.npz").exists() and not (tmp_path / "cut.nc.ckpt.snaps").exists()


def run_cli_python(cmd, cwd):
    import subprocess

    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=300)


@needs_mpi
def test_bad_decomposition_under_mpiexec_is_one_line_and_exit_2(tmp_path):
    (tmp_path / "keep.nc").write_text("precious")
    r = run_mpi(2, sphmix_cmd() + ["run", "taylor_green", "--set", "nx=16", "--set", "decomposition=3x1",
                                   "--out", "keep.nc"], tmp_path)
    assert r.returncode == 2
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("sphmix:")]
    assert lines == ["sphmix: decomposition: 3x1 needs 3 ranks, but the run has 2"]
    assert (tmp_path / "keep.nc").read_text() == "precious"


@needs_mpi
def test_guard_stops_every_rank_and_rank_0_writes_the_last_good_state(tmp_path):
    r = run_mpi(2, sphmix_cmd() + ["run", "taylor_green", "--set", "nx=16", "--set", "density_bound=1e-6",
                                   "--set", "t_end=0.05", "--quiet", "--out", "blow.nc"], tmp_path)
    assert r.returncode == 3, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("sphmix:")]
    assert len(lines) == 1 and "density_bound" in lines[0]
    assert not (tmp_path / "blow.nc").exists()
    ds = _open(tmp_path / "blow.failed.nc")
    assert "density_bound" in ds.attrs["failure"] and ds.attrs["ranks"] == 2
    assert ds.sizes["particle"] == 16 * 16 and np.all(np.isfinite(ds["x"].values))
