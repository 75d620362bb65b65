#!/usr/bin/env python3
"""Runs `voxprm plan` on bundled problems for seeds and planners, 1 planning thread each, and
prints a Markdown table: solved, wall and CPU time, counters (medians), the load average.

Usage: scripts/plan_runs.py VOXPRM PROBLEM:FIRST-LAST:LIMIT [...] [--planners prm rrtconnect]
                            [--jobs 2] [--out DIR]
e.g.   scripts/plan_runs.py build/apps/voxprm/voxprm alpha-1.5:1-10:30 alpha-1.1:1-5:60

For each problem and seed every planner runs before the next seed (interleaved), `--jobs` runs
at a time. CPU time (user + system, /usr/bin/time) is given beside the wall time: on a shared
machine the wall time of a run measures the load as much as the planner.
"""
import argparse
import concurrent.futures
import json
import os
import pathlib
import statistics
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent.parent


def run(binary, out, problem, seed, planner, limit):
    tag = f"{problem}_{planner}_{seed}"
    cmd = ["/usr/bin/time", "-f", "%U %S", "-o", str(out / f"{tag}.time"), str(binary), "plan",
           str(HERE / "data" / "omplapp" / f"{problem}.cfg"), "--planner", planner,
           "--threads", "1", "--time-limit", str(limit), "--seed", str(seed), "--json", "-q"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"plan_runs: {' '.join(cmd)} exited {r.returncode}: {r.stderr}")
    j = json.loads(r.stdout)
    user, system = (out / f"{tag}.time").read_text().split()[-2:]
    j["cpu_s"] = float(user) + float(system)
    j["load1"] = os.getloadavg()[0]
    j["problem_file"] = problem
    (out / f"{tag}.json").write_text(json.dumps(j))
    print(f"{tag}: {j['status']}, {j['time_s']:.2f} s, CPU {j['cpu_s']:.2f} s, "
          f"load {j['load1']:.1f}", file=sys.stderr, flush=True)
    return j


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("voxprm")
    ap.add_argument("specs", nargs="+", help="PROBLEM:FIRST-LAST:LIMIT")
    ap.add_argument("--planners", nargs="+", default=["prm", "rrtconnect"])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="/tmp/voxprm-plan-runs")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    jobs, problems = [], []
    for spec in a.specs:
        problem, seeds, limit = spec.split(":")
        first, last = map(int, seeds.split("-"))
        problems.append(problem)
        for seed in range(first, last + 1):
            for planner in a.planners:
                jobs.append((problem, seed, planner, float(limit)))
    binary = pathlib.Path(a.voxprm).resolve()
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        results = list(ex.map(lambda job: run(binary, out, *job), jobs))
    print("| problem | planner | solved | wall median [min, max] (s) | CPU median (s) | targets or "
          "samples | vertices | motion checks | state checks | FCL calls | sampling / connect (s) "
          "| load (1 min) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for problem in problems:
        for planner in a.planners:
            r = [j for j in results if j["problem_file"] == problem and j["planner"] == planner]
            med = lambda k: statistics.median(j[k] for j in r)  # noqa: E731
            walls = [j["time_s"] for j in r]
            print(f"| {problem} | {planner} | {sum(j['solved'] for j in r)}/{len(r)} | "
                  f"{statistics.median(walls):.2f} [{min(walls):.2f}, {max(walls):.2f}] | "
                  f"{med('cpu_s'):.2f} | {med('samples'):.0f} | {med('roadmap_vertices'):.0f} | "
                  f"{med('motion_checks'):.0f} | {med('state_checks'):.0f} | "
                  f"{med('fcl_calls'):.0f} | {med('sampling_s'):.2f} / {med('connect_s'):.2f} | "
                  f"{min(j['load1'] for j in r):.1f}-{max(j['load1'] for j in r):.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
