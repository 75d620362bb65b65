"""Multi-query roadmaps from Python: build, save, load, query."""
import numpy as np
import pytest

import voxprm


@pytest.fixture(scope="module")
def built(easy):
    return voxprm.build_roadmap(easy, samples=300, seed=3, resolution=48)


def test_build_draws_whole_batches(built):
    # 300 samples are asked for; batches are 32 samples: 10 batches.
    assert built.samples_drawn == 320 and built.vertices <= 320
    assert built.build_stats["batches"] == 10
    s = built.build_stats
    assert s["roadmap_vertices"] == built.vertices and s["roadmap_edges"] == built.edges
    assert s["samples"] == built.samples_drawn and s["motion_checks"] > 0
    assert built.edge_list.shape == (built.edges, 2)
    assert np.all(built.edge_list[:, 0] < built.edge_list[:, 1])
    assert built.poses.shape == (built.vertices, 7)
    assert 1 <= built.components <= built.vertices
    assert built.options["sampler"] == "voxel" and built.options["seed"] == 3
    assert built.voxel_map is not None and max(built.voxel_map.dims) == 48


def test_save_load_round_trip_and_same_answers(easy, built, tmp_path):
    file = tmp_path / "easy.vxr"
    built.save(file)
    loaded = voxprm.load_roadmap(file, easy)
    np.testing.assert_array_equal(loaded.poses, built.poses)
    np.testing.assert_array_equal(loaded.edge_list, built.edge_list)
    assert loaded.components == built.components
    assert loaded.samples_drawn == built.samples_drawn
    # The stored voxel map comes back (no re-voxelization) with the same distances.
    np.testing.assert_array_equal(loaded.voxel_map.distance, built.voxel_map.distance)
    # Same roadmap, same query streams: the same path, from the start to the goal, valid.
    a = loaded.query(easy.start, easy.goal, grow=True, time_limit=30)
    b = voxprm.load_roadmap(file, easy).query(easy.start, easy.goal, grow=True, time_limit=30)
    assert a.shape[0] >= 2 and a.shape[1] == 7
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a[0], easy.start)
    np.testing.assert_array_equal(a[-1], easy.goal)
    assert voxprm.validate(easy, a, resolution_scale=0.1).valid


def test_query_stats_count_the_query(easy, built):
    r = built.query_result(easy.start, easy.goal, grow=True, time_limit=30)
    s = r.stats
    assert s["state_checks"] >= 2 and s["motion_checks"] >= s["connection_checks"]
    assert s["roadmap_vertices"] == built.vertices and s["roadmap_edges"] == built.edges
    assert s["path_states"] == r.path.shape[0] and s["path_length"] >= 0
    assert s["batches"] == s["batches_added"]


def test_queries_leave_the_roadmap_as_it_was(easy, built):
    before = (built.vertices, built.edges, built.components)
    r = built.query_result(built.poses[0], built.poses[-1])
    assert r.status in ("solved", "disconnected")
    if r.solved:
        # The query pose's quaternion is renormalized: equal up to rounding.
        np.testing.assert_allclose(r.path[0], built.poses[0], atol=1e-12)
        np.testing.assert_allclose(r.path[-1], built.poses[-1], atol=1e-12)
    else:
        assert r.path.shape == (0, 7)
    assert (built.vertices, built.edges, built.components) == before
    blocked = easy.start.copy()
    blocked[:3] = easy.bounds[1] + 1.0
    r = built.query_result(blocked, easy.goal)
    assert r.status == "invalid start" and r.message == "start pose is invalid: out of bounds"


def test_another_problems_roadmap_is_refused(built, cubicles, tmp_path):
    file = tmp_path / "easy.vxr"
    built.save(file)
    with pytest.raises(ValueError) as e:
        voxprm.load_roadmap(file, cubicles)
    assert str(e.value).startswith(f"{file}: built for a different world mesh (hash ")


def test_exact_messages(easy, built, tmp_path):
    def message(f):
        with pytest.raises(ValueError) as e:
            f()
        return str(e.value)

    assert message(lambda: voxprm.build_roadmap(easy)) == (
        "build_roadmap: give samples, time_limit or both")
    assert message(lambda: voxprm.build_roadmap(easy, samples=0)) == (
        "samples: must be in 1..4294967295, got 0")
    assert message(lambda: built.query(easy.start[:3], easy.goal)) == (
        "start: expected 7 numbers [x y z qx qy qz qw], got shape (3,)")
    missing = tmp_path / "none.vxr"
    assert message(lambda: voxprm.load_roadmap(missing, easy)).startswith("cannot read ")


def test_queries_from_several_python_threads_are_serialized(easy, built):
    import threading

    before = (built.vertices, built.edges)
    pairs = [(built.poses[i], built.poses[-1 - i]) for i in range(8)]
    results = [None] * len(pairs)

    def run(i):
        results[i] = built.query_result(*pairs[i])

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(pairs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for (a, b), r in zip(pairs, results):
        assert r.status in ("solved", "disconnected")
        if r.solved:
            np.testing.assert_allclose(r.path[0], a, atol=1e-12)
            np.testing.assert_allclose(r.path[-1], b, atol=1e-12)
            assert voxprm.validate(easy, r.path, resolution_scale=0.1).valid
    assert any(r.solved for r in results)
    # Start and goal never stay; an edge a query's fine re-check found invalid is removed
    # (RoadmapPlanner::query), so edges may only go.
    assert built.vertices == before[0]
    assert built.edges <= before[1]
