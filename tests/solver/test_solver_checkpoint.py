"""Checkpoint / resume: an interrupted run resumed from its checkpoint gives the same dataset as an
uninterrupted run (bit for bit, apart from the wall-clock attributes)."""
import numpy as np
import pytest

import solver
from solver.runner import PROCESS_ATTRS, Runner
from sph_helpers import load_run, stop_after_checkpoints

CFG = {"nx": 12, "t_end": 0.1, "n_snapshots": 3, "diag_every": 3, "checkpoint_interval": 1e-9, "jitter": 0.2}
CLOCK_ATTRS = set(PROCESS_ATTRS)


def _interrupted_run(out, after_checkpoints):
    """Run until `after_checkpoints` checkpoints were written, then raise KeyboardInterrupt (like Ctrl-C)."""
    sim = solver.build("taylor_green", CFG)
    stop_after_checkpoints(Runner(sim, out, quiet=True), after_checkpoints)
    return sim


_load = load_run


def _assert_same(a, b):
    assert set(a.data_vars) == set(b.data_vars)
    assert set(a.coords) == set(b.coords)
    for name in list(a.data_vars) + list(a.coords):
        assert a[name].dims == b[name].dims, name
        assert np.array_equal(a[name].values, b[name].values), name
    for k in set(a.attrs) | set(b.attrs):
        if k not in CLOCK_ATTRS:
            assert a.attrs.get(k) == b.attrs.get(k), k


@pytest.mark.parametrize("stop_after", [2, 7])
def test_resume_reproduces_uninterrupted_run(tmp_path, stop_after):
    ref_path = tmp_path / "ref" / "run.nc"
    ref_path.parent.mkdir()
    sim_ref = solver.build("taylor_green", CFG)
    Runner(sim_ref, ref_path, quiet=True).run()
    ref = _load(ref_path)
    assert sim_ref.n_steps > stop_after + 3

    out = tmp_path / "run.nc"
    sim1 = _interrupted_run(out, stop_after)
    ckpt, spool = tmp_path / "run.nc.ckpt.npz", tmp_path / "run.nc.ckpt.snaps"
    assert ckpt.exists() and spool.exists()  # the checkpoint and the spool of the frames it records
    assert not out.exists()
    assert 0 < sim1.n_steps < sim_ref.n_steps

    sim2 = solver.build("taylor_green", CFG)  # a fresh process would do the same
    Runner(sim2, out, quiet=True).run(resume=True)
    assert sim2.n_steps == sim_ref.n_steps
    assert not ckpt.exists() and not spool.exists()  # removed after the final write
    _assert_same(_load(out), ref)


def test_resume_without_checkpoint_starts_from_scratch(tmp_path):
    cfg = dict(CFG, checkpoint_interval=0.0)
    a = tmp_path / "a.nc"
    b = tmp_path / "b.nc"
    Runner(solver.build("taylor_green", cfg), a, quiet=True).run()
    Runner(solver.build("taylor_green", cfg), b, quiet=True).run(resume=True)
    _assert_same(_load(a), _load(b))


def test_resume_refuses_a_checkpoint_of_another_configuration(tmp_path):
    out = tmp_path / "run.nc"
    _interrupted_run(out, 2)
    other = solver.build("taylor_green", dict(CFG, t_end=0.2))
    with pytest.raises(solver.InputError, match="different configuration"):
        Runner(other, out, quiet=True).run(resume=True)
    assert not out.exists()


def test_cli_resume_after_interrupt(tmp_path, cli):
    """The CLI picks up the checkpoint written by the interrupted API run beside --out."""
    out = tmp_path / "run.nc"
    _interrupted_run(out, 4)
    sets = []
    for k, v in CFG.items():
        sets += ["--set", f"{k}={v!r}"]
    r = cli("run", "taylor_green", *sets, "--out", "run.nc", "--resume")
    assert r.returncode == 0, r.stderr
    assert "resumed" in r.stderr
    ref_path = tmp_path / "ref.nc"
    Runner(solver.build("taylor_green", CFG), ref_path, quiet=True).run()
    a, b = _load(out), _load(ref_path)
    # the CLI process may run with another thread count; everything else must agree exactly
    for name in list(b.data_vars) + list(b.coords):
        assert np.array_equal(a[name].values, b[name].values), name
