"""Ctrl-C and Python threads during long calls: plan, build_roadmap and a growing query release
the GIL while they work and check for signals every 50 ms (python/src/interrupt.h). A SIGINT
sent at a random moment raises KeyboardInterrupt from the call; other threads run meanwhile.
The interrupt tests run in a child interpreter, so that the KeyboardInterrupt cannot reach
pytest; the guard against a hang is the child's generous timeout, not a timing assertion."""
import random
import subprocess
import sys
import threading
import time

import pytest

import voxprm
from conftest import DATA

# Uniform samples do not solve bugtrap's narrow exit in minutes, so each call below would run
# for its whole 600 s time limit unless it is stopped.
CHILD = r"""
import os, signal, sys, threading, time
import voxprm
pb = voxprm.load_problem(sys.argv[1])
call, delay = sys.argv[2], float(sys.argv[3])
rm = None
if call == "query":
    rm = voxprm.build_roadmap(pb, samples=200, sampler="uniform", threads=1)
threading.Timer(delay, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
t0 = time.monotonic()
try:
    if call == "plan":
        voxprm.plan(pb, sampler="uniform", threads=1, time_limit=600)
    elif call == "build_roadmap":
        voxprm.build_roadmap(pb, time_limit=600, sampler="uniform", threads=1)
    else:
        rm.query_result(pb.start, pb.goal, time_limit=600, grow=True)
    print("returned")
except KeyboardInterrupt:
    print("interrupted %.3f" % (time.monotonic() - t0 - delay))
"""


@pytest.mark.parametrize("call", ["plan", "build_roadmap", "query"])
def test_ctrl_c_raises_keyboard_interrupt(call):
    delay = random.Random(call).uniform(0.3, 1.3)
    child = subprocess.run(
        [sys.executable, "-c", CHILD, str(DATA / "bugtrap.cfg"), call, str(delay)],
        capture_output=True, text=True, timeout=120)
    assert child.returncode == 0, child.stderr
    assert child.stdout.startswith("interrupted "), (child.stdout, child.stderr)


def test_python_threads_run_while_planning():
    pb = voxprm.load_problem(DATA / "bugtrap.cfg")
    ticks, stop = [], threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        t0 = time.monotonic()
        r = voxprm.plan(pb, sampler="uniform", threads=1, time_limit=1.0)
        t1 = time.monotonic()
    finally:
        stop.set()
        ticker.join()
    assert r.status == "timeout"
    # Held for the whole second, the GIL would let the ticker run only before and after the
    # call; released, it ticks every few milliseconds throughout (about 200 times).
    during = [t for t in ticks if t0 + 0.1 < t < t1 - 0.1]
    assert len(during) > 20, len(during)
