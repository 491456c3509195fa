"""sphmix solver: 2D weakly-compressible SPH (Robinson 2009, chapter 2), numba-compiled."""
__version__ = "0.1.0"

from .errors import InputError, NumericalFailure  # noqa: E402


def build(scene, overrides=None):
    """A ready-to-step Simulation from a built-in scene name or YAML file and key overrides."""
    from .scenes import load_scene
    from .simulation import Simulation

    sc, params = load_scene(scene, dict(overrides or {}))
    return Simulation(sc.build(params), params)


__all__ = ["build", "InputError", "NumericalFailure", "__version__"]
