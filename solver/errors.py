"""Exceptions that the CLI turns into exit codes: InputError -> 2, NumericalFailure -> 3."""


class InputError(Exception):
    """Bad user input or a refused (stiff) case: one line, exit code 2."""


class NumericalFailure(Exception):
    """A guard stopped the run: exit code 3. Carries the step and time where it happened."""

    def __init__(self, cause, step, time):
        super().__init__(f"numerical failure: {cause} at step {step}, t = {time:.6g}")
        self.cause = cause
        self.step = step
        self.time = time
