"""Driver for the checkpoint tests: run a scene on however many ranks mpiexec gives and stop (on every rank)
right after the K-th checkpoint, as a killed job would. Usage: mpi_interrupt.py SCENE OUT K key=value ..."""
import sys

import solver
from solver.runner import Runner
from solver.scenes import parse_set


class Stop(Exception):
    pass


def main():
    scene, out, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
    calls = []
    save = Runner.save_checkpoint

    def save_then_stop(self):
        save(self)
        calls.append(1)
        if len(calls) >= k:
            raise Stop

    Runner.save_checkpoint = save_then_stop
    try:
        Runner(solver.build(scene, parse_set(sys.argv[4:])), out, quiet=True).run()
    except Stop:
        return 0
    return 1  # the run ended before the K-th checkpoint


if __name__ == "__main__":
    sys.exit(main())
