"""The sphmix version (standard library only, nothing imported): the package face (solver.__version__) and the
modules that record it (run files, field files) read it from here, not from the package face."""
__version__ = "0.1.0"
