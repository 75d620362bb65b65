#!/usr/bin/env python3
"""Checks that two voxprm binaries plan the same: for fixed seeds and sample counts, on every
bundled problem, `plan`, `roadmap build` and `query` must write byte-equal .path and .vxr files
and print equal JSON values apart from wall times (keys ending in _s or _ms).

Usage: scripts/same_results.py OLD_VOXPRM NEW_VOXPRM [--seeds 1 2] [--samples 500] [--out DIR]
Exit status 0 when everything matches, 1 with one line per difference otherwise.

Both binaries read the same data/omplapp/*.cfg (a .vxr stores its cfg's absolute path) and
write into folders of their own, with the same relative file names.
"""
import argparse
import filecmp
import json
import math
import pathlib
import shutil
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent.parent
PROBLEMS = ["Easy", "Twistycool", "cubicles", "bugtrap", "alpha-1.5", "Apartment", "alpha-1.1",
            "alpha-1.0"]
# Not planned here: the PRM solves neither within the plan's limit, and a timed-out run's
# counters depend on the clock (docs/design.md, "Determinism"). Their fixed-size roadmaps and
# queries are compared.
NO_PLAN = {"alpha-1.1", "alpha-1.0"}


def cfg_pose(cfg, which):
    """The cfg's start or goal as x y z qx qy qz qw (OMPL.app: axis and angle theta)."""
    v = {}
    for line in cfg.read_text().splitlines():
        if "=" in line:
            k, _, x = line.partition("=")
            v[k.strip()] = x.strip()
    p = [float(v[f"{which}.{a}"]) for a in "xyz"]
    theta = float(v.get(f"{which}.theta", 0))
    axis = [float(v.get(f"{which}.axis.{a}", 1 if a == "x" else 0)) for a in "xyz"]
    n = math.sqrt(sum(a * a for a in axis)) or 1.0
    s = math.sin(theta / 2)
    return p + [a / n * s for a in axis] + [math.cos(theta / 2)]


def run(binary, args, cwd):
    r = subprocess.run([str(binary)] + args, cwd=cwd, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"same_results: {binary} {' '.join(args)} exited {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def timeless(j):
    if isinstance(j, dict):
        return {k: timeless(v) for k, v in j.items() if not k.endswith(("_s", "_ms"))}
    if isinstance(j, list):
        return [timeless(v) for v in j]
    return j


def differing(old, new, where=""):
    """Keys of `old` whose values `new` does not repeat (keys only `new` has are new names)."""
    if isinstance(old, dict) and isinstance(new, dict):
        return [d for k in old for d in differing(old[k], new.get(k), f"{where}.{k}")]
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        return [d for i, (o, n) in enumerate(zip(old, new)) for d in differing(o, n, f"{where}[{i}]")]
    return [] if old == new else [f"{where.lstrip('.')}: {old} -> {new}"]


def jobs(seeds, samples):
    data = HERE / "data" / "omplapp"
    for name in PROBLEMS:
        cfg = str(data / f"{name}.cfg")
        start = [f"{x:.17g}" for x in cfg_pose(data / f"{name}.cfg", "start")]
        goal = [f"{x:.17g}" for x in cfg_pose(data / f"{name}.cfg", "goal")]
        for seed in seeds:
            tag = f"{name}_{seed}"
            if name not in NO_PLAN:
                yield tag + " plan", ["plan", cfg, "--seed", str(seed), "--threads", "2",
                                      "--json", "-q", "--time-limit", "120", "--out",
                                      f"{tag}.path"], [f"{tag}.path"]
            yield tag + " roadmap build", ["roadmap", "build", cfg, "--samples", str(samples),
                                           "--seed", str(seed), "--json", "-q", "--out",
                                           f"{tag}.vxr"], [f"{tag}.vxr"]
            yield tag + " query", ["query", f"{tag}.vxr", "--start", *start, "--goal", *goal,
                                   "--json", "-q", "--out", f"{tag}_query.path"], [f"{tag}_query.path"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--samples", type=int, default=500)
    ap.add_argument("--out", default="/tmp/voxprm-same-results")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    shutil.rmtree(out, ignore_errors=True)
    dirs = {k: out / k for k in ("old", "new")}
    for d in dirs.values():
        d.mkdir(parents=True)
    bins = {"old": pathlib.Path(a.old).resolve(), "new": pathlib.Path(a.new).resolve()}
    differences = 0
    checked = 0
    for label, args, files in jobs(a.seeds, a.samples):
        got = {k: timeless(run(bins[k], args, dirs[k])) for k in bins}
        checked += 1
        diff = differing(got["old"], got["new"])
        if diff:
            differences += 1
            print(f"{label}: JSON differs: {'; '.join(diff)}")
        for f in files:
            o, n = dirs["old"] / f, dirs["new"] / f
            if o.exists() != n.exists() or (o.exists() and not filecmp.cmp(o, n, shallow=False)):
                differences += 1
                print(f"{label}: {f} differs")
        print(f"{label}: {'DIFFERENT' if diff else 'same'}", flush=True)
    print(f"same_results: {checked} runs, {differences} differences")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
