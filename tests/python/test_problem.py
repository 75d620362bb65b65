"""voxprm.load_problem: fields against the bundled cfg, and InputError as ValueError."""
import numpy as np
import pytest

import voxprm
from conftest import DATA


def test_easy_fields_match_the_cfg(easy):
    assert easy.name == "Easy"
    assert easy.cfg_path == str(DATA / "Easy.cfg")
    # Easy.cfg: start (270, 160, -200), goal (270, 160, -400), both theta 0.
    np.testing.assert_array_equal(easy.start, [270, 160, -200, 0, 0, 0, 1])
    np.testing.assert_array_equal(easy.goal, [270, 160, -400, 0, 0, 0, 1])
    assert easy.start.dtype == np.float64 and easy.start.shape == (7,)
    lo, hi = easy.bounds
    np.testing.assert_allclose(lo, [14.46, -24.25, -504.85], atol=0.01)
    np.testing.assert_allclose(hi, [457.96, 321.25, -72.85], atol=0.01)
    assert easy.time_limit == 20.0
    # Easy_env.dae has 176 triangles of which 2 are degenerate and dropped.
    assert easy.world_triangles == 174
    vertices, triangles = easy.world_mesh()
    assert vertices.shape == (easy.world_vertices, 3) and triangles.shape == (174, 3)
    assert triangles.max() < len(vertices)
    rv, rt = easy.robot_mesh()
    assert rt.shape == (easy.robot_triangles, 3)
    # The robot frame's origin is the vertex mean (OMPL.app's reference point).
    np.testing.assert_allclose(rv.mean(axis=0), 0.0, atol=1e-3)


def test_missing_cfg_is_a_value_error_with_the_library_message():
    with pytest.raises(ValueError) as e:
        voxprm.load_problem("/nonexistent/x.cfg")
    assert str(e.value) == "cannot read problem file '/nonexistent/x.cfg': no such file"
    assert isinstance(e.value, voxprm.InputError)


def test_bad_cfg_names_file_and_key(tmp_path):
    cfg = tmp_path / "bad.cfg"
    text = (DATA / "Easy.cfg").read_text().replace("start.x", "start.q")
    # Meshes are resolved relative to the cfg's folder: point them at the bundled ones.
    text = text.replace("Easy_robot.dae", str(DATA / "Easy_robot.dae"))
    text = text.replace("Easy_env.dae", str(DATA / "Easy_env.dae"))
    cfg.write_text(text)
    with pytest.raises(ValueError) as e:
        voxprm.load_problem(cfg)
    assert str(e.value) == f"{cfg}: missing required key 'start.x' in [problem]"
