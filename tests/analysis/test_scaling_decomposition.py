"""The scaling analysis' block grid (analysis.scaling) is the solver's (solver.parallel) on the square domain the
scaling runs use, and a recorded grid is read back as recorded."""
import pytest

from analysis.scaling import decomposition_of_record, square_blocks
from solver.parallel import choose_blocks, parse_decomposition


@pytest.mark.parametrize("ranks", range(1, 37))
def test_square_blocks_is_the_solvers_choice_on_a_square(ranks):
    assert square_blocks(ranks) == choose_blocks(ranks, 1.0, 1.0)


def test_a_recorded_grid_reads_back_as_the_solver_parses_it():
    for text, ranks in (("2x1", 2), ("1x2", 2), ("3x2", 6)):
        assert decomposition_of_record(text, ranks) == parse_decomposition(text, ranks)
    assert decomposition_of_record("", 4) == (2, 2)  # nothing recorded: the solver's auto choice
    assert decomposition_of_record("3x1", 2) == (2, 1)  # inconsistent record: the auto choice, no exception
