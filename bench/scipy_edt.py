#!/usr/bin/env python3
"""Reference timing for voxprm's distance transform.

Times scipy.ndimage.distance_transform_edt on an occupancy grid written by voxprm (.npy, shape
(nz, ny, nx), 1 = occupied, 0 = free): the distance from every free voxel centre to the nearest
occupied voxel centre, in voxel units. With a second .npy of voxprm's distances (voxel units,
float32), checks that they agree. Prints one JSON object:
  {"shape": [...], "runs": R, "times_s": [...], "median_s": ..., "max_abs_diff": ..., "agree": ...}

  /usr/bin/python3 bench/scipy_edt.py occupancy.npy [voxprm_distance.npy] [--runs 3]
"""
import argparse
import json
import time

import numpy as np
from scipy import ndimage


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("occupancy")
    parser.add_argument("distance", nargs="?")
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()

    occupied = np.load(args.occupancy)
    free = occupied == 0  # scipy measures the distance of non-zero elements to the nearest zero
    times = []
    result = None
    for _ in range(args.runs):
        start = time.perf_counter()
        result = ndimage.distance_transform_edt(free)
        times.append(time.perf_counter() - start)
    out = {"shape": list(occupied.shape), "runs": args.runs, "times_s": times,
           "median_s": float(np.median(times))}
    if args.distance:
        ours = np.load(args.distance).astype(np.float64)
        if ours.shape != result.shape:
            raise SystemExit(f"shape mismatch: {ours.shape} vs {result.shape}")
        diff = float(np.abs(ours - result).max())
        out["max_abs_diff"] = diff
        # float32 square roots of exact integers: within a few ulp of the float64 result.
        out["agree"] = bool(diff <= 1e-6 * max(1.0, float(result.max())))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
