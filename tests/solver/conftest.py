"""Fixtures of the solver tests; plain helpers live in sph_helpers.py."""
import pytest

from sph_helpers import run_cli


@pytest.fixture
def cli(tmp_path):
    """cli(*args) runs sphmix in tmp_path."""
    return lambda *args, **kw: run_cli(list(args), tmp_path, **kw)
