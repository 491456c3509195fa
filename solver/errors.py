"""Exceptions that the CLI turns into exit codes: InputError -> 2, NumericalFailure -> 3, OutputError -> 2 (found
before the run) or 3 (while writing), Interrupted -> 128 + signal number (130 SIGINT, 143 SIGTERM)."""
import signal


class InputError(Exception):
    """Bad user input or a refused (stiff) case: one line, exit code 2."""


class NumericalFailure(Exception):
    """A guard stopped the run: exit code 3. Carries the step and time where it happened."""

    def __init__(self, cause, step, time):
        super().__init__(f"numerical failure: {cause} at step {step}, t = {time:.6g}")
        self.cause = cause
        self.step = step
        self.time = time
        self.unwritten = None  # set when the last good state could not be written (an OutputError's text)


class OutputError(Exception):
    """A file could not be written: `cannot write PATH: <reason>`. exit_code 2 when found before the run
    (unwritable or impossible output directory), 3 when a write during or at the end of the run failed."""

    def __init__(self, path, reason, exit_code=3):
        super().__init__(f"cannot write {path}: {reason}")
        self.path = str(path)
        self.reason = reason
        self.exit_code = exit_code


def signal_name(signum):
    try:
        return signal.Signals(signum).name
    except ValueError:
        return f"signal {signum}"


class Interrupted(KeyboardInterrupt):
    """SIGTERM or SIGINT stopped the run at a step boundary. `checkpoint` is the checkpoint just written (None
    when a second signal stopped the run before it could be). Exit code 128 + signum."""

    def __init__(self, signum, step, time, checkpoint=None, kept=None):
        self.signum = int(signum)
        self.step = step
        self.time = time
        self.checkpoint = None if checkpoint is None else str(checkpoint)
        self.exit_code = 128 + self.signum
        name = signal_name(signum)
        if checkpoint is not None:
            text = (f"stopped by {name} at step {step}, t = {time:.6g}; checkpoint written to {checkpoint}; "
                    f"rerun the same command with --resume to continue")
        else:
            text = f"stopped by a second {name} at step {step}, t = {time:.6g}, without a new checkpoint; "
            text += (f"rerun the same command with --resume to continue from the last one ({kept})" if kept
                     else "no checkpoint exists, a rerun starts from t = 0")
        super().__init__(text)
