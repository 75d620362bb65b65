"""Plan a bundled problem with voxprm and plot a slice of its distance field with the path.

Usage: PYTHONPATH=build/python python3 python/examples/plan_and_plot.py [problem.cfg] [out.png]
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # write a file, no window
import matplotlib.pyplot as plt  # noqa: E402

import voxprm  # noqa: E402

repo = pathlib.Path(__file__).resolve().parents[2]
cfg = sys.argv[1] if len(sys.argv) > 1 else repo / "data" / "omplapp" / "Easy.cfg"
out = sys.argv[2] if len(sys.argv) > 2 else "plan_and_plot.png"

problem = voxprm.load_problem(cfg)
result = voxprm.plan(problem, sampler="voxel", planner="prm", seed=1, threads=2)
check = voxprm.validate(problem, result.path, resolution_scale=0.1)
print(f"{problem.name}: {result.status}, {len(result.path)} states, "
      f"valid at 10x finer resolution: {check.valid}")

# The voxel sampler's own map; distance is an (nz, ny, nx) view of its buffer (no copy).
vmap = result.voxel_map
_, j, _ = vmap.index(problem.start[:3])  # the y slice through the start
(x0, _, z0), (x1, _, z1) = vmap.bounds
plt.figure(figsize=(6, 5))
plt.imshow(vmap.distance[:, j, :], origin="lower", extent=(x0, x1, z0, z1), cmap="magma")
plt.colorbar(label="distance to the nearest obstacle")
plt.plot(result.path[:, 0], result.path[:, 2], "c.-", label="path (projected)")
plt.plot(problem.start[0], problem.start[2], "go", label="start")
plt.plot(problem.goal[0], problem.goal[2], "bs", label="goal")
plt.xlabel("x")
plt.ylabel("z")
plt.title(f"{problem.name}: distance slice y = {vmap.centre(0, j, 0)[1]:.1f}")
plt.legend(loc="lower right")
plt.savefig(out, dpi=100)
print(f"wrote {out}")
