"""The per-particle arrays of a Simulation: which exist, which hold ghosts, which a particle carries.

Every name is an attribute of the Simulation holding a numpy array of the capacity (owned particles first, then
ghosts); Simulation._resize allocates them.
"""
REAL_FLOAT = ("u0", "v0", "ax", "ay", "drho", "xw0", "yw0",
              "xb", "yb",  # xb, yb: positions at the last rebuild (the neighbour-list schedule)
              "sdx", "sdy", "sdu", "sdv", "sdr",  # this step's shifting increments (carried through a rebuild)
              "sdq")  # and the shift's Taylor density step dr . grad rho (shift_density mean)
TEMP_FLOAT = ("avx", "avy", "acx", "acy", "wpp", "wpv")  # parts of one step's rates (not migrated)
FORCING_FLOAT = ("afx", "afy", "bax", "bay")  # the forcing and the body acceleration of this step
# the boundary-force particles' repulsion, viscous acceleration, wall viscous power and min N of this step (only
# allocated when the scene has them)
BFORCE_FLOAT = ("brx", "bry", "bvx", "bvy", "bpw", "bnm")
SHARED_FLOAT = ("x", "y", "u", "v", "rho", "m", "p", "pr2", "cs",  # arrays that also hold ghosts
                "hs", "omega")  # per-particle h (2.8.1) and Omega (6.3.10) of a variable-h run
INT_FIELDS = ("kind", "id", "group")
STATE_FIELDS = SHARED_FLOAT[:6] + REAL_FLOAT + INT_FIELDS  # what a particle carries when it migrates
SNAPSHOT_ACCELERATIONS = ("ax", "ay", "avx", "avy", "afx", "afy")  # optional snapshot fields
# the rate parts that must then follow their particle through a rebuild (sort and migration)
CARRIED_FOR_SNAPSHOTS = ("avx", "avy", "afx", "afy")
GHOST_INT = ("id", "kind_all", "bplane")  # integer fields the pair loops read for ghosts too


def capacity(n):
    """Array capacity for n particles (real + ghost): 10 % headroom plus a fixed slack, so that ghost counts and
    migration can grow between rebuilds without a resize every step (a resize copies every array, at a rebuild)."""
    return int(1.1 * n) + 1024
