"""voxprm: voxel-guided PRM planning for rigid bodies (OMPL.app problems).

    import voxprm
    pb = voxprm.load_problem("data/omplapp/Easy.cfg")
    m = voxprm.voxelize(pb, resolution=64)       # m.distance: (nz, ny, nx) float32, no copy
    r = voxprm.plan(pb, sampler="voxel", planner="prm", seed=1)
    r.path                                       # (N, 7) float64 rows [x y z qx qy qz qw]
    voxprm.validate(pb, r.path, resolution_scale=0.1).valid

Bad input raises voxprm.InputError, a ValueError with the library's message.
`python3 -m voxprm.plot runs.csv --out t.png` draws a `voxprm bench` (voxprm/plot.py, matplotlib).
"""
from ._voxprm import *  # noqa: F401,F403
from ._voxprm import __version__  # noqa: F401

__all__ = [name for name in dir() if not name.startswith("_")]

InputError.__module__ = "voxprm"  # noqa: F405
