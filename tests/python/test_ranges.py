"""Every numeric keyword argument is range-checked: a value outside its range raises
voxprm.InputError (a ValueError) with the CLI's message for the same option; seeds take any
Python integer in 0..2^64 - 1, and a time limit too large for the clock is no limit."""
import os

import numpy as np
import pytest

import voxprm

HW = os.cpu_count() or 1  # std::thread::hardware_concurrency() reads the same count
MAX_THREADS = 8 * HW
THREADS = (f"must be in 1..{MAX_THREADS} (8 x the {HW} hardware "
           f"{'thread' if HW == 1 else 'threads'})")
SEED = "seed: must be a non-negative integer below 2^64"


def message(f):
    with pytest.raises(ValueError) as e:
        f()
    assert isinstance(e.value, voxprm.InputError)
    return str(e.value)


@pytest.fixture(scope="module")
def roadmap(easy):
    return voxprm.build_roadmap(easy, samples=64, sampler="uniform", seed=3)


def cases(easy, roadmap, tmp):
    return [
        # voxprm.plan
        (lambda: voxprm.plan(easy, seed=-5), f"{SEED}, got -5"),
        (lambda: voxprm.plan(easy, seed=2**64), f"{SEED}, got 18446744073709551616"),
        (lambda: voxprm.plan(easy, seed=-(2**70)), f"{SEED}, got -{2**70}"),
        (lambda: voxprm.plan(easy, threads=0), f"threads: {THREADS}, got 0"),
        (lambda: voxprm.plan(easy, threads=-1), f"threads: {THREADS}, got -1"),
        (lambda: voxprm.plan(easy, threads=MAX_THREADS + 1),
         f"threads: {THREADS}, got {MAX_THREADS + 1}"),
        (lambda: voxprm.plan(easy, threads=10**9), f"threads: {THREADS}, got 1000000000"),
        (lambda: voxprm.plan(easy, time_limit=float("nan")),
         "time_limit: must be a positive number of seconds, got nan"),
        (lambda: voxprm.plan(easy, time_limit=0),
         "time_limit: must be a positive number of seconds, got 0"),
        (lambda: voxprm.plan(easy, time_limit=-float("inf")),
         "time_limit: must be a positive number of seconds, got -inf"),
        (lambda: voxprm.plan(easy, resolution=2049), "resolution: must be in 2..2048, got 2049"),
        (lambda: voxprm.plan(easy, resolution=-3), "resolution: must be in 2..2048, got -3"),
        (lambda: voxprm.plan(easy, relaxation=27), "relaxation: must be in 0..26, got 27"),
        (lambda: voxprm.plan(easy, relaxation=-2), "relaxation: must be in 0..26, got -2"),
        (lambda: voxprm.plan(easy, sampler="voxel:band=4,band=5"),
         "voxel sampler setting 'band' is given twice: 'band=4' and 'band=5'"),
        # voxprm.build_roadmap
        (lambda: voxprm.build_roadmap(easy, samples=0), "samples: must be in 1..4294967295, got 0"),
        (lambda: voxprm.build_roadmap(easy, samples=-1),
         "samples: must be in 1..4294967295, got -1"),
        (lambda: voxprm.build_roadmap(easy, samples=2**32),
         "samples: must be in 1..4294967295, got 4294967296"),
        (lambda: voxprm.build_roadmap(easy, time_limit=float("nan")),
         "time_limit: must be a positive number of seconds, got nan"),
        (lambda: voxprm.build_roadmap(easy, samples=10, seed=-1), f"{SEED}, got -1"),
        (lambda: voxprm.build_roadmap(easy, samples=10, threads=0), f"threads: {THREADS}, got 0"),
        (lambda: voxprm.build_roadmap(easy, samples=10, resolution=1),
         "resolution: must be in 2..2048, got 1"),
        (lambda: voxprm.build_roadmap(easy, samples=10, relaxation=30),
         "relaxation: must be in 0..26, got 30"),
        # voxprm.load_roadmap, Roadmap.query / query_result
        (lambda: voxprm.load_roadmap(tmp / "none.vxr", easy, threads=10**9),
         f"threads: {THREADS}, got 1000000000"),
        (lambda: roadmap.query(easy.start, easy.goal, time_limit=0),
         "time_limit: must be a positive number of seconds, got 0"),
        (lambda: roadmap.query_result(easy.start, easy.goal, time_limit=float("nan")),
         "time_limit: must be a positive number of seconds, got nan"),
        # voxprm.voxelize (VoxelMap.centre: below)
        (lambda: voxprm.voxelize(easy, resolution=0), "resolution: must be in 1..4096, got 0"),
        (lambda: voxprm.voxelize(easy, resolution=4097),
         "resolution: must be in 1..4096, got 4097"),
        (lambda: voxprm.voxelize(easy, relaxation=-1), "relaxation: must be in 0..26, got -1"),
        (lambda: voxprm.voxelize(easy, threads=MAX_THREADS + 1),
         f"threads: {THREADS}, got {MAX_THREADS + 1}"),
        (lambda: voxprm.voxelize(easy, voxel_size=float("nan")),
         "voxel_size: must be a positive number of metres, got nan"),
        # voxprm.validate
        (lambda: voxprm.validate(easy, np.stack([easy.start]), resolution_scale=0),
         "resolution_scale: must be in (0, 1e6], got 0"),
        (lambda: voxprm.validate(easy, np.stack([easy.start]), resolution_scale=float("nan")),
         "resolution_scale: must be in (0, 1e6], got nan"),
    ]


def test_every_numeric_keyword_is_range_checked(easy, roadmap, tmp_path):
    for f, expected in cases(easy, roadmap, tmp_path):
        assert message(f) == expected


def test_centre_indices_must_be_inside_the_grid(easy):
    m = voxprm.voxelize(easy, resolution=8)
    nz, ny, nx = m.shape
    assert message(lambda: m.centre(nz, 0, 0)) == f"k: must be in 0..{nz - 1}, got {nz}"
    assert message(lambda: m.centre(0, -1, 0)) == f"j: must be in 0..{ny - 1}, got -1"
    assert message(lambda: m.centre(0, 0, nx)) == f"i: must be in 0..{nx - 1}, got {nx}"
    m.centre(nz - 1, ny - 1, nx - 1)


def test_seeds_take_any_python_integer_and_all_64_bits(easy):
    top = voxprm.plan(easy, seed=2**64 - 1, time_limit=30)
    assert top.solved and top.seed == 2**64 - 1
    assert voxprm.plan(easy, seed=np.uint64(2**64 - 1), time_limit=30).seed == 2**64 - 1
    np.testing.assert_array_equal(voxprm.plan(easy, seed=2**64 - 1, time_limit=30).path, top.path)
    # The same low 32 bits, another seed: another run.
    low = voxprm.plan(easy, seed=2**32 - 1, time_limit=30)
    assert low.solved and not np.array_equal(low.path, top.path)
    rm = voxprm.build_roadmap(easy, samples=32, sampler="uniform", seed=np.int64(7))
    assert rm.options["seed"] == 7


def test_a_non_integer_seed_is_a_type_error(easy):
    for bad in (1.5, "5", None):
        with pytest.raises(TypeError) as e:
            voxprm.plan(easy, seed=bad)
        assert str(e.value).startswith("seed: must be an integer, got ")


def test_a_time_limit_too_large_for_the_clock_is_no_limit(easy, roadmap):
    for limit in (1e308, float("inf")):
        r = voxprm.plan(easy, seed=1, time_limit=limit)
        assert r.status == "solved", (limit, r.status)
        assert r.stats["time_limit_s"] == limit
        assert roadmap.query_result(easy.start, easy.goal, time_limit=limit).status != "timeout"
    grown = voxprm.build_roadmap(easy, samples=32, time_limit=1e308, sampler="uniform")
    assert grown.samples_drawn >= 32


def test_poses_must_be_finite(easy, roadmap):
    start = easy.start.copy()
    start[1] = np.nan
    assert message(lambda: roadmap.query(start, easy.goal)) == (
        "start: must be 7 finite numbers [x y z qx qy qz qw], got nan")
    path = np.stack([easy.start, easy.goal])
    path[1, 0] = np.inf
    assert message(lambda: voxprm.validate(easy, path)) == (
        "path row 1: must be 7 finite numbers [x y z qx qy qz qw], got inf")
