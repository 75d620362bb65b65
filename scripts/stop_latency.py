#!/usr/bin/env python3
"""Measures how fast a run stops: for each long-running command of the CLI (the same commands as
tests/cli/signals_test.cpp) and each long call of the Python module (tests/python/
test_interrupt.py), starts it, sends SIGINT or SIGTERM at a random moment between 0.3 and 1.3 s
(seeded), and times the signal to the process's end (CLI) or to the KeyboardInterrupt (Python).
Prints a markdown table of the median and the maximum over --runs runs per command and signal,
and checks what the tests check: the exit status and that no temporary file is left.

Usage: scripts/stop_latency.py [--voxprm build/apps/voxprm/voxprm] [--python-path build/python]
                               [--runs 5] [--seed 1]
"""
import argparse
import os
import pathlib
import random
import signal
import statistics
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent.parent
DATA = HERE / "data" / "omplapp"
BUG_START = ["17.18", "0.89", "-4.62", "0", "0", "0", "1"]
BUG_GOAL = ["45.18", "0.89", "-4.62", "0", "0", "0", "1"]

# name: (fixture command or None, the command; both relative to a scratch folder)
CLI_CASES = {
    "plan": (None, ["plan", str(DATA / "bugtrap.cfg"), "--sampler", "uniform", "--threads", "1",
                    "--time-limit", "600", "--out", "p.path"]),
    "roadmap build": (["roadmap", "build", str(DATA / "Easy.cfg"), "--samples", "100", "--out",
                       "old.vxr", "-q"],
                      ["roadmap", "build", str(DATA / "Easy.cfg"), "--time-limit", "600",
                       "--out", "old.vxr"]),
    "query --grow": (["roadmap", "build", str(DATA / "bugtrap.cfg"), "--sampler", "uniform",
                      "--samples", "200", "--out", "old.vxr", "-q"],
                     ["query", "old.vxr", "--start", *BUG_START, "--goal", *BUG_GOAL, "--grow",
                      "--time-limit", "600", "--out", "q.path"]),
    "bench": (None, ["bench", str(DATA / "Easy.cfg"), "--no-ompl", "--runs", "1000",
                     "--out-dir", "bench"]),
    "voxelize": (None, ["voxelize", str(DATA / "Apartment.cfg"), "--resolution", "800",
                        "--medial-distance", "--threads", "1", "--out-dir", "vox"]),
}

PY_CHILD = r"""
import os, signal, sys, threading, time
import voxprm
pb = voxprm.load_problem(sys.argv[1])
call, delay = sys.argv[2], float(sys.argv[3])
rm = None
if call == "query":
    rm = voxprm.build_roadmap(pb, samples=200, sampler="uniform", threads=1)
sent = []
def send():
    sent.append(time.monotonic())
    os.kill(os.getpid(), signal.SIGINT)
threading.Timer(delay, send).start()
try:
    if call == "plan":
        voxprm.plan(pb, sampler="uniform", threads=1, time_limit=600)
    elif call == "build_roadmap":
        voxprm.build_roadmap(pb, time_limit=600, sampler="uniform", threads=1)
    else:
        rm.query_result(pb.start, pb.goal, time_limit=600, grow=True)
    print("returned")
except KeyboardInterrupt:
    print("%.6f" % (time.monotonic() - sent[0]))
"""


def cli_stop(voxprm, case, sig, delay):
    fixture, args = CLI_CASES[case]
    with tempfile.TemporaryDirectory() as d:
        if fixture:
            subprocess.run([voxprm, *fixture], cwd=d, check=True, capture_output=True)
        p = subprocess.Popen([voxprm, *args], cwd=d, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        time.sleep(delay)
        if p.poll() is not None:
            sys.exit(f"stop_latency: {case} ended before the signal")
        t0 = time.monotonic()
        p.send_signal(sig)
        status = p.wait(timeout=120)
        latency = time.monotonic() - t0
        if status != 128 + sig:
            sys.exit(f"stop_latency: {case} exited {status}, expected {128 + sig}")
        left = [str(f) for f in pathlib.Path(d).rglob("*.tmp.*")]
        if left:
            sys.exit(f"stop_latency: {case} left {left}")
        return latency


def python_stop(python_path, call, delay):
    env = dict(os.environ, PYTHONPATH=python_path)
    out = subprocess.run(["/usr/bin/python3", "-c", PY_CHILD, str(DATA / "bugtrap.cfg"), call,
                          str(delay)], env=env, capture_output=True, text=True, timeout=120)
    if out.returncode != 0 or out.stdout.startswith("returned"):
        sys.exit(f"stop_latency: python {call}: {out.stdout} {out.stderr}")
    return float(out.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--voxprm", default=str(HERE / "build" / "apps" / "voxprm" / "voxprm"))
    ap.add_argument("--python-path", default=str(HERE / "build" / "python"))
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    print("| Run stopped | Signal | Median (ms) | Max (ms) |")
    print("|---|---|---|---|")
    for case in CLI_CASES:
        for sig in (signal.SIGINT, signal.SIGTERM):
            t = [cli_stop(a.voxprm, case, sig, rng.uniform(0.3, 1.3)) for _ in range(a.runs)]
            print(f"| `voxprm {case}` | {sig.name} | {1e3 * statistics.median(t):.1f} | "
                  f"{1e3 * max(t):.1f} |", flush=True)
    for call in ("plan", "build_roadmap", "query"):
        t = [python_stop(a.python_path, call, rng.uniform(0.3, 1.3)) for _ in range(a.runs)]
        name = "query_result(grow=True)" if call == "query" else call
        print(f"| Python `{name}` | SIGINT (KeyboardInterrupt) | "
              f"{1e3 * statistics.median(t):.1f} | {1e3 * max(t):.1f} |", flush=True)


if __name__ == "__main__":
    main()
