"""A warm interpreter: jobs of a local workflow run hand themselves to a server that has imported the heavy modules
once, and run in a child it forks (standard library only, so the Snakefile loads it without importing the solver).

Started as `python -m solver.warm SOCKET PARENT_PID MODULE ...`. A short job is mostly a fresh Python importing numpy, xarray, numba, scipy and matplotlib: a toy `sphmix run` took
1.7 s here, 1.05 s of it imports; a typical analysis or plotting job 2 s, 1.2-1.5 s of it imports. The Snakefile
starts two servers per local run (config `warm_scripts`): one for the workflow's Python scripts, one for `sphmix
run`, each with the environment its jobs have. A job's first statement (hand_over) connects to the socket its
environment names; the server forks a child that takes the job's standard streams, working directory, environment,
argv and sys.path, runs the job's own code (a script file with its globals, or a `module:function`) and sends back
its exit status, which the job exits with. Signals sent to the job (Snakemake stopping it, SIGTERM for a
checkpoint) are passed on to the child.

The job runs in its own Python, exactly as before, when there is no server (a cluster job, a command typed by hand,
`warm_scripts: false`, the first seconds of a run while the server imports), and when the server declines it: an
MPI rank, or an environment that differs from the server's in a variable read at import time (NUMBA_*, numba's
thread count among them, SPHMIX_JIT, the BLAS and OpenMP thread counts). The same code runs
either way, so the results are the same bits. A handed-over job's resources are the child's: Snakemake's benchmark
record of it has the right wall time but not its memory or CPU time, so a script's child ends its standard error
(the job's log) with one line, `warm: cpu S s, max RSS M MB`; `sphmix run`'s stderr stays its own (its last line is
what a failed run says, which the stability study reads; SPHMIX_WARM_REPORT=1 adds the line there too). A server
exits when the run ends (stop_server) or its starter is gone.
"""
import os
import pickle
import signal
import socket
import struct
import sys

SCRIPTS = "SPHMIX_WARM_SCRIPTS"   # the variable naming the socket of the workflow scripts' server
SOLVER = "SPHMIX_WARM_SOLVER"     # ... and of `sphmix run`'s
IMPORT_TIME_PREFIXES = ("NUMBA_", "SPHMIX_JIT", "OPENBLAS_", "OMP_", "MKL_", "GOMP_", "GOTO_", "VECLIB_", "NUMEXPR_")
MPI_MARKERS = ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS", "I_MPI_RANK")
REPORT_ENV = "SPHMIX_WARM_REPORT"   # set: a `module:function` job's stderr ends with the usage line too
_HEADER = struct.Struct("!Q")
_PID = struct.Struct("!q")
_STATUS = struct.Struct("!i")
DECLINED = 0
_in_child = False   # set in a server's child: the job it runs must not hand itself over again


def _recv_exact(sock, n):
    chunks, got = [], 0
    while got < n:
        chunk = sock.recv(min(n - got, 1 << 20))
        if not chunk:
            return None
        chunks.append(chunk)
        got += len(chunk)
    return b"".join(chunks)


def import_time_env(env):
    """The variables of `env` that modules read when imported (a server's and a job's must agree)."""
    return {k: v for k, v in env.items() if k.startswith(IMPORT_TIME_PREFIXES)}


# ------------------------------------------------------------------ the job's side
def hand_over(socket_env, target, init_globals=None):
    """Run this job in the warm server named by the environment variable `socket_env` and exit with its status.
    `target` is a script file (run as __main__ with init_globals) or "module:function" (called, its return value the
    status). Returns at once, and the job runs here, without a server, in the server's own child, or when declined."""
    path = os.environ.get(socket_env)
    if not path or _in_child or any(k in os.environ for k in MPI_MARKERS):
        return
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        sock.connect(path)
    except OSError:
        sock.close()
        return
    request = pickle.dumps({"target": target, "globals": init_globals or {}, "cwd": os.getcwd(),
                            "env": dict(os.environ), "argv": list(sys.argv), "path": list(sys.path)})
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        socket.send_fds(sock, [_HEADER.pack(len(request))], [0, 1, 2])
        sock.sendall(request)
        raw = _recv_exact(sock, _PID.size)
    except OSError:
        raw = None
    if raw is None or _PID.unpack(raw)[0] == DECLINED:   # declined or not started: run here
        sock.close()
        return
    child = _PID.unpack(raw)[0]

    def forward(signum, _frame):
        try:
            os.kill(child, signum)
        except ProcessLookupError:
            pass

    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, forward)
    raw = _recv_exact(sock, _STATUS.size)
    if raw is None:
        print(f"sphmix: the warm interpreter's child {child} died without an exit status", file=sys.stderr)
        sys.exit(1)
    sys.exit(_STATUS.unpack(raw)[0])


# ------------------------------------------------------------------ the server's side
def _preimport(modules):
    """Import `modules`; a name ending in ".*" also imports every module of that package. A module that cannot be
    imported (an optional extra) is skipped: the jobs that need it import it themselves."""
    import importlib
    import pkgutil

    for name in modules:
        package = name[:-2] if name.endswith(".*") else None
        try:
            module = importlib.import_module(package or name)
        except Exception:
            continue
        if package:
            for info in pkgutil.walk_packages(module.__path__, package + "."):
                try:
                    importlib.import_module(info.name)
                except Exception:
                    pass


def _exit_status(exc):
    code = exc.code
    if code is None:
        return 0
    if isinstance(code, int):
        return code & 0xFF
    print(code, file=sys.stderr)
    return 1


def _run_target(target, init_globals):
    """Run the job's code as its own Python would: its exit status."""
    import importlib
    import runpy
    import traceback

    try:
        if target.endswith(".py"):
            runpy.run_path(target, init_globals=init_globals, run_name="__main__")
            return 0
        module, function = target.split(":")
        status = getattr(importlib.import_module(module), function)()
        return 0 if status is None else int(status) & 0xFF
    except SystemExit as exc:
        return _exit_status(exc)
    except BaseException:
        traceback.print_exc()
        return 1


def _accepts(env):
    """Whether a job with environment `env` runs the same here as in its own Python (see the module doc)."""
    return import_time_env(env) == import_time_env(os.environ) and not any(k in env for k in MPI_MARKERS)


def _become(request, fds):
    """Take the job's streams, directory, environment, argv and sys.path."""
    global _in_child
    _in_child = True
    for target, fd in enumerate(fds):
        os.dup2(fd, target)
        os.close(fd)
    os.chdir(request["cwd"])
    os.environ.clear()
    os.environ.update(request["env"])
    sys.argv[:] = request["argv"]
    sys.path[:] = request["path"]
    import tempfile

    tempfile.tempdir = None   # the job's TMPDIR, not the one the server may have looked up


def _usage_line():
    import resource

    ru = resource.getrusage(resource.RUSAGE_SELF)
    return f"warm: cpu {ru.ru_utime + ru.ru_stime:.2f} s, max RSS {ru.ru_maxrss / 1024:.0f} MB"


def _serve_one(conn):
    """In the forked child: become the job, run it, report its status, exit."""
    status = 1
    try:
        for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGCHLD):
            signal.signal(sig, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        msg, fds, _flags, _addr = socket.recv_fds(conn, _HEADER.size, 3)
        ok = len(msg) == _HEADER.size and len(fds) == 3
        raw = _recv_exact(conn, _HEADER.unpack(msg)[0]) if ok else None
        request = pickle.loads(raw) if raw is not None else None
        if request is None or not _accepts(request["env"]):
            conn.sendall(_PID.pack(DECLINED))
            os._exit(0)
        _become(request, fds)
        conn.sendall(_PID.pack(os.getpid()))
        status = _run_target(request["target"], request["globals"])
        if request["target"].endswith(".py") or os.environ.get(REPORT_ENV):   # a script's stderr is its log
            print(_usage_line(), file=sys.stderr)
        for stream in (sys.stdout, sys.stderr, sys.__stdout__, sys.__stderr__):
            try:
                stream.flush()
            except (OSError, ValueError, AttributeError):
                pass
        conn.sendall(_STATUS.pack(status))
    except BaseException:
        pass
    os._exit(status)


def _reap():
    while True:
        try:
            pid, _ = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            return


def serve(path, parent, modules):
    """Import `modules`, then listen on `path` until the process `parent` is gone: a forked child per job."""
    _preimport(modules)
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    server.bind(path)
    server.listen(64)
    server.settimeout(1.0)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    try:
        while os.getppid() == parent:
            try:
                conn, _ = server.accept()
            except socket.timeout:
                _reap()
                continue
            conn.settimeout(None)
            if os.fork() == 0:
                server.close()
                _serve_one(conn)
            conn.close()
            _reap()
    finally:
        server.close()
        try:
            os.unlink(path)
        except OSError:
            pass


# ------------------------------------------------------------------ the starter's side
def start_server(socket_env, modules, env=None):
    """Start a server (its socket in a private temporary folder) whose jobs have the environment `env` (default:
    ours), and name it to the jobs in os.environ[socket_env]: the Popen handle, for stop_server."""
    import subprocess
    import tempfile

    folder = tempfile.mkdtemp(prefix="sphmix-warm-")
    path = os.path.join(folder, "socket")
    proc = subprocess.Popen([sys.executable, "-m", "solver.warm", path, str(os.getpid()), *modules],
                            env=dict(os.environ if env is None else env), stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.environ[socket_env] = path
    proc.sphmix_folder = folder
    proc.sphmix_socket_env = socket_env
    return proc


def stop_server(proc):
    """Stop a server start_server started and remove its folder."""
    import shutil

    os.environ.pop(proc.sphmix_socket_env, None)
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except Exception:
            proc.kill()
    shutil.rmtree(proc.sphmix_folder, ignore_errors=True)


if __name__ == "__main__":   # serve from the module `solver.warm` itself, whose _in_child the jobs then see
    from solver import warm

    warm.serve(sys.argv[1], int(sys.argv[2]), sys.argv[3:])
