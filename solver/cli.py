"""Command line: `sphmix scenes [NAME]`, `sphmix run SCENE [--set k=v ...] --out FILE.nc [--quiet] [--progress-every S] [--resume]`,
`sphmix field {thesis,quiet} --out F.nc [--n N] [--modes M] [--seed S] [--projection taper|neumann] [--degree D]`.

`sphmix field` writes a velocity field file for decaying_box's `initial_field` (solver/scenes/fields.py): thesis
is the scene's own random field of Section 5.2 on its n x n lattice plus the walls (defaults n 400, modes 65,
seed 0, projection taper), quiet an analytic divergence-free field with no-slip walls on a uniform n x n grid
(defaults n 201, degree 4, seed 0). Then `sphmix run decaying_box --set initial_field=F.nc ...` starts from it.

Exit codes: 0 done; 2 bad input or an output that cannot be written, found before the run (one line, nothing
on disk touched); 3 numerical failure, or a write of the output or a checkpoint failed (one line
`sphmix: cannot write PATH: reason`, no partial file); 130 / 143 stopped by SIGINT / SIGTERM (a checkpoint
beside the output, no file at --out; `--resume` continues).
"""
import argparse
import os
import sys


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        print(f"sphmix: {message}", file=sys.stderr)
        raise SystemExit(2)


def _positive_seconds(text):
    """argparse type: a number of seconds above 0 (argparse turns the error into its one-line exit 2)."""
    import argparse
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not v > 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds above 0")
    return v


def _parser():
    ap = _Parser(prog="sphmix", description="2D weakly-compressible SPH solver of the sphmix pipeline")
    sub = ap.add_subparsers(dest="cmd", required=True)
    sc = sub.add_parser("scenes", help="list scenes, or one scene's parameters")
    sc.add_argument("name", nargs="?")
    r = sub.add_parser("run", help="run a scene to t_end and write a netCDF file")
    r.add_argument("scene", help="built-in scene name or YAML file")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a scene key")
    r.add_argument("--out", required=True, help="output netCDF file")
    r.add_argument("--quiet", action="store_true", help="no progress on stderr")
    r.add_argument("--progress-every", type=_positive_seconds, default=2.0, metavar="SECONDS",
                   help="wall seconds between progress lines on stderr (2)")
    r.add_argument("--resume", action="store_true", help="continue from the checkpoint beside --out")
    f = sub.add_parser("field", help="write a velocity field file (decaying_box's initial_field)")
    f.add_argument("kind", choices=("thesis", "quiet"), help="thesis: Section 5.2's random field; quiet: analytic")
    f.add_argument("--out", required=True, help="output netCDF file")
    f.add_argument("--n", type=int, help="thesis: lattice n (grid n + 2 with the walls; 400); quiet: grid n (201)")
    f.add_argument("--modes", type=int, help="thesis: highest Chebyshev order of (5.2.1) (65)")
    f.add_argument("--seed", type=int, help="seed of the random coefficients (0)")
    f.add_argument("--projection", choices=("taper", "neumann"), help="thesis: taper (default) or neumann")
    f.add_argument("--degree", type=int, help="quiet: highest Legendre order of the stream function (4)")
    s = sub.add_parser("spectral", help="run the spectral reference solver (no-slip square) from a field file")
    s.add_argument("--field", required=True, help="initial velocity file (the layout of `sphmix field`)")
    s.add_argument("--out", required=True, help="output netCDF file")
    s.add_argument("--re", type=float, default=1500.0, help="Reynolds number, nu = 1/re (1500)")
    s.add_argument("--modes", type=int, default=96, help="Legendre modes per direction (96)")
    s.add_argument("--t-end", type=float, default=4.0, help="end time (4)")
    s.add_argument("--dt", type=float, default=0.0, help="fixed step; 0 = cfl / (modes max|u(0)|) (0)")
    s.add_argument("--cfl", type=float, default=0.5, help="step factor of the automatic dt (0.5; 1 was stable)")
    s.add_argument("--snapshot-times", type=float, nargs="*", default=[0.5, 1.0, 2.0, 4.0],
                   help="vorticity snapshots (t = 0 and t_end always)")
    s.add_argument("--grid", type=int, default=129, help="snapshot grid points per side, walls included (129)")
    s.add_argument("--quiet", action="store_true", help="no progress on stderr")
    for p in (ap, sc, r, f, s):
        p.error = _Parser.error.__get__(p)
    return ap


def _scenes(name):
    from .scenes import SCENES, load_scene, specs_for

    if not name:
        w = max(len(n) for n in SCENES)
        for n, s in SCENES.items():
            print(f"{n:<{w}}  {s.doc}")
        return 0
    if name not in SCENES:
        print(f"sphmix: unknown scene '{name}'; built-in scenes: {', '.join(SCENES)}", file=sys.stderr)
        return 2
    s = SCENES[name]
    print(f"{name}: {s.doc}\n")
    print("default = with method sphmix; [thesis: ...] where method thesis sets another value\n")
    ours = load_scene(name, {})[1]
    theirs = load_scene(name, {"method": "thesis"})[1]
    print(f"{'key':<22} {'default':<28} {'units':<16} description")
    for p in specs_for(s.params):
        d = str(ours[p.name])
        if theirs[p.name] != ours[p.name]:
            d += f" [thesis: {theirs[p.name]}]"
        print(f"{p.name:<22} {d:<28} {p.units:<16} {p.doc}")
    return 0


def _bad_out(out, what):
    """True (after one line on stderr) when --out is not a .nc path or cannot be written, judged without touching
    the disk."""
    from .output import output_problem

    if not out.endswith(".nc"):
        print(f"sphmix: --out {out}: {what} must be a .nc file", file=sys.stderr)
        return True
    problem = output_problem(out)
    if problem is not None:
        print(f"sphmix: cannot write {out}: {problem}", file=sys.stderr)
        return True
    return False


def _run(a):
    from .errors import InputError, Interrupted, NumericalFailure, OutputError

    out = a.out
    if _bad_out(out, "the output"):  # without touching the disk; the runner probes the folder before the run
        return 2
    root = True
    try:
        from . import build, parallel
        from .runner import Runner
        from .scenes import parse_set

        comm = parallel.world()
        root = comm.is_root  # under mpiexec only rank 0 speaks
        if comm.size > 1:
            _share_cores()
        else:
            _free_cores(a.quiet)
        sim = build(a.scene, parse_set(a.set))
        runner = Runner(sim, out, quiet=a.quiet, progress_every=a.progress_every)
        runner.run(resume=a.resume)
    except InputError as e:
        if root:
            print(f"sphmix: {e}", file=sys.stderr)
        return 2
    except NumericalFailure as e:
        if root:
            if e.unwritten:
                print(f"sphmix: {e}; the last good state was not saved: {e.unwritten}", file=sys.stderr)
            else:
                print(f"sphmix: {e}; last good state written to {os.path.splitext(out)[0]}.failed.nc",
                      file=sys.stderr)
        return 3
    except OutputError as e:
        if root:
            print(f"sphmix: {e}", file=sys.stderr)
        return e.exit_code
    except Interrupted as e:
        if root:
            print(f"sphmix: {e}", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:  # SIGINT before the run started (while building the scene): nothing written
        if root:
            print("sphmix: interrupted by SIGINT before the run started; nothing was written", file=sys.stderr)
        return 130
    if not a.quiet and root:
        print(f"wrote {out}: {sim.n_steps} steps, t = {sim.time:.6g}, loop {runner.loop_time:.1f} s",
              file=sys.stderr)
    return 0


def _field(a):
    from .output import check_writable
    from .scenes import fields

    out = a.out
    if _bad_out(out, "the field file"):
        return 2

    def work():
        options = fields.field_options(a.kind, n=a.n, modes=a.modes, seed=a.seed, projection=a.projection,
                                       degree=a.degree)
        check_writable(out)  # before the work: an unwritable folder is exit 2
        x, y, u, v, attrs = fields.make_field(a.kind, **options)
        fields.write_field(out, x, y, u, v, attrs)
        return x, y

    rc, result = _one_line_errors(work)
    if rc:
        return rc
    x, y = result
    print(f"wrote {out}: {a.kind} field on {x.size} x {y.size} points", file=sys.stderr)
    return 0


def _one_line_errors(work):
    """(0, work()) or (exit code, None) after one stderr line: bad input 2, a write failure its code, a blow-up 3."""
    from .errors import InputError, OutputError

    try:
        return 0, work()
    except InputError as e:
        print(f"sphmix: {e}", file=sys.stderr)
        return 2, None
    except FloatingPointError as e:
        print(f"sphmix: {e}; nothing was written", file=sys.stderr)
        return 3, None
    except OutputError as e:
        print(f"sphmix: {e}", file=sys.stderr)
        return e.exit_code, None


def _spectral(a):
    from .output import check_writable, output_problem

    out = a.out
    problem = None if out.endswith(".nc") else "the output must be a .nc file"
    problem = problem or output_problem(out)
    checks = [(a.re > 0, "--re must be > 0"), (a.modes >= 8, "--modes must be >= 8"),
              (a.t_end > 0, "--t-end must be > 0"), (a.dt >= 0, "--dt must be >= 0"), (a.cfl > 0, "--cfl must be > 0"),
              (a.grid >= 2, "--grid must be >= 2")]
    bad = next((msg for ok, msg in checks if not ok), None)
    if problem or bad:
        print(f"sphmix: {bad}" if bad else f"sphmix: cannot write {out}: {problem}", file=sys.stderr)
        return 2
    def work():
        from . import spectral
        from .output import write_atomic
        from .scenes import fields

        x, y, u, v = fields.read_field(a.field)
        check_writable(out)
        ds = spectral.run_field(x, y, u, v, re=a.re, n_modes=a.modes, t_end=a.t_end, dt=a.dt, cfl=a.cfl,
                                snapshot_times=a.snapshot_times, grid_points=a.grid,
                                progress=None if a.quiet else spectral.print_progress)
        ds.attrs.update(fields.provenance())
        ds.attrs.update(initial_field=str(a.field), initial_field_sha256=fields.file_digest(a.field))
        write_atomic(ds, out)
        return ds

    rc, ds = _one_line_errors(work)
    if rc:
        return rc
    if not a.quiet:
        print(f"wrote {out}: {ds.attrs['steps']} steps of dt = {ds.attrs['dt']:.3g}, N = {a.modes}, "
              f"{ds.attrs['wall_seconds']:.1f} s", file=sys.stderr)
    return 0


def _share_cores():
    """Under MPI without NUMBA_NUM_THREADS, split the node's cores between its ranks (no oversubscription)."""
    if "NUMBA_NUM_THREADS" in os.environ:
        return
    import numba

    per_task = os.environ.get("SLURM_CPUS_PER_TASK", "")
    local = next((int(os.environ[k]) for k in ("OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS")
                  if os.environ.get(k, "").isdigit()), 1)
    n = int(per_task) if per_task.isdigit() else max(1, (os.cpu_count() or 1) // local)
    numba.set_num_threads(max(1, min(n, numba.config.NUMBA_NUM_THREADS)))


def _free_cores(quiet):
    """Without NUMBA_NUM_THREADS, run on the cores other processes leave free (solver/cores.py)."""
    if "NUMBA_NUM_THREADS" in os.environ:
        return
    import numba

    from .cores import busy_cores, free_thread_count

    limit = numba.config.NUMBA_NUM_THREADS
    busy = busy_cores()
    n = free_thread_count(limit, os.cpu_count() or 1, busy)
    numba.set_num_threads(n)
    if n < limit and not quiet:
        print(f"sphmix: other processes keep {busy:.1f} of {os.cpu_count()} cores busy: running on {n} thread(s)"
              f" of {limit} (NUMBA_NUM_THREADS sets the count)", file=sys.stderr)


def main(argv=None):
    if argv is None:   # a command: run it in the workflow's warm interpreter when there is one (solver/warm.py)
        from .warm import SOLVER, hand_over

        hand_over(SOLVER, "solver.cli:main")
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    a = _parser().parse_args(argv)
    if a.cmd == "scenes":
        return _scenes(a.name)
    if a.cmd == "field":
        return _field(a)
    if a.cmd == "spectral":
        return _spectral(a)
    return _run(a)


if __name__ == "__main__":
    sys.exit(main())
