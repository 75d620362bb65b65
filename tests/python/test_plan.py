"""voxprm.plan and voxprm.validate on the bundled Easy problem."""
import numpy as np
import pytest

import voxprm
from conftest import DATA


@pytest.fixture(scope="module")
def solved(easy):
    return voxprm.plan(easy, sampler="voxel", planner="prm", seed=1, threads=2, time_limit=30)


def test_path_runs_from_start_to_goal_and_is_valid(easy, solved):
    r = solved
    assert r.status == "solved" and r.solved and r.message == ""
    assert r.path.dtype == np.float64 and r.path.ndim == 2 and r.path.shape[1] == 7
    np.testing.assert_array_equal(r.path[0], easy.start)
    np.testing.assert_array_equal(r.path[-1], easy.goal)
    np.testing.assert_allclose(np.linalg.norm(r.path[:, 3:], axis=1), 1.0, atol=1e-12)
    check = voxprm.validate(easy, r.path, resolution_scale=0.1)  # 10x finer than OMPL's
    assert check.valid and bool(check) and check.first_collision is None
    assert check.states == len(r.path) and check.motions == len(r.path) - 1
    assert check.start_distance == 0 and check.goal_distance == 0


def test_stats_report_the_run(solved):
    s = solved.stats
    assert s["path_states"] == len(solved.path)
    assert s["roadmap_vertices"] >= 2 and s["roadmap_edges"] >= 1
    # The voxel sampler's certificate answers some checks without FCL.
    assert s["certified_states"] > 0 and s["medial_voxels"] > 0
    # Certified states, triangle verdicts and FCL calls each answer an in-bounds check.
    assert s["triangle_checks"] > 0
    assert s["state_checks"] >= (
        s["certified_states"] + s["triangle_checks"] + s["fcl_calls"])
    assert s["collision_checks"] == s["state_checks"]  # the old name, for one release
    # The whole run's checks include the samplers' own.
    assert s["state_checks"] >= s["sampler_validity_checks"] and s["motion_checks"] > 0
    assert s["samples"] == s["sampler_calls"] and s["samples_failed"] == 0
    assert 0 < s["preprocess_s"] <= s["time_s"]
    assert s["path_length"] > 0
    assert solved.voxel_map is not None and solved.voxel_map.stats["medial_voxels"] > 0


def test_same_seed_same_path_for_any_thread_count(easy, solved):
    again = voxprm.plan(easy, planner="prm", seed=1, threads=2, time_limit=30)
    one = voxprm.plan(easy, planner="prm", seed=1, threads=1, time_limit=30)
    np.testing.assert_array_equal(again.path, solved.path)
    np.testing.assert_array_equal(one.path, solved.path)
    # The default planner, the portfolio, too.
    two = voxprm.plan(easy, seed=1, threads=2, time_limit=30)
    single = voxprm.plan(easy, seed=1, threads=1, time_limit=30)
    assert two.planner == "portfolio"
    np.testing.assert_array_equal(two.path, single.path)


@pytest.mark.parametrize(
    "sampler, planner",
    [("voxel", "lazyprm"), ("voxel", "prmstar"), ("uniform", "prm"), ("gaussian", "prm"),
     ("medial-band", "prm")])
def test_planners_and_samplers_solve_easy(easy, sampler, planner):
    r = voxprm.plan(easy, sampler=sampler, planner=planner, seed=2, time_limit=30)
    assert r.solved, (sampler, planner, r.status)
    assert r.planner == planner and r.sampler == sampler
    assert voxprm.validate(easy, r.path, resolution_scale=0.1).valid
    assert (r.voxel_map is None) == (sampler in ("uniform", "gaussian"))


def test_validate_finds_the_wall_between_start_and_goal(easy):
    check = voxprm.validate(easy, np.stack([easy.start, easy.goal]))
    assert not check.valid and not check
    assert check.invalid_states == 0 and check.invalid_motions == 1
    first = check.first_collision
    assert first["segment"] == 0 and 0 < first["t"] < 1 and first["state"] is None
    assert first["reason"] == "in contact" and first["pose"].shape == (7,)


def test_validate_accepts_the_bundled_solution(easy):
    path = np.loadtxt(DATA / "Easy.path")
    assert voxprm.validate(easy, path).valid


def test_time_out_is_a_status(easy):
    r = voxprm.plan(easy, time_limit=1e-9)
    assert r.status == "timeout" and not r.solved and r.path.shape == (0, 7)


def message(f):
    with pytest.raises(ValueError) as e:
        f()
    return str(e.value)


def test_exact_messages(easy):
    samplers = ", ".join(voxprm.samplers())
    assert message(lambda: voxprm.plan(easy, sampler="magic")) == (
        f"unknown sampler 'magic' (valid: {samplers})")
    assert message(lambda: voxprm.plan(easy, planner="rrt")) == (
        "unknown planner 'rrt' (valid: prm, lazyprm, prmstar, rrtconnect, portfolio)")
    assert message(lambda: voxprm.plan(easy, time_limit=-1)) == (
        "time_limit: must be a positive number of seconds, got -1")
    assert message(lambda: voxprm.plan(easy, resolution=1)) == (
        "resolution: must be in 2..2048, got 1")
    assert message(lambda: voxprm.plan(easy, sampler="voxel:colour=3")).startswith(
        "unknown voxel sampler setting 'colour'")
    assert message(lambda: voxprm.validate(easy, np.zeros((2, 3)))) == (
        "path: expected an (N, 7) array of [x y z qx qy qz qw] rows, got shape (2, 3)")
    bad = np.stack([easy.start, easy.goal])
    bad[1, 3:] = [0, 0, 0, 2]
    assert message(lambda: voxprm.validate(easy, bad)) == "path row 1: quaternion norm 2 is not 1"
