"""voxprm.voxelize: grids as NumPy views of the map's buffers, laid out (nz, ny, nx), and the
distance field against brute force and SciPy's exact EDT."""
import gc
import os

import numpy as np
import pytest
from scipy import ndimage

import voxprm

HW = os.cpu_count() or 1  # as std::thread::hardware_concurrency()


@pytest.fixture(scope="module")
def coarse(easy):
    return voxprm.voxelize(easy, resolution=12)


def centres(m):
    """World centres of every voxel, shape (nz, ny, nx, 3), from origin and voxel size alone."""
    nz, ny, nx = m.shape
    k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    return m.origin + (np.stack([i, j, k], axis=-1) + 0.5) * m.voxel_size


def test_layout_is_z_y_x(easy, coarse):
    m = coarse
    nx, ny, nz = m.dims
    assert m.shape == (nz, ny, nx) and max(m.dims) == 12
    for a in (m.flags, m.distance, m.occupancy, m.medial):
        assert a.shape == m.shape and a.flags.c_contiguous
    assert m.distance.dtype == np.float32 and m.flags.dtype == np.uint8
    assert m.occupancy.dtype == np.bool_ and m.medial.dtype == np.bool_
    np.testing.assert_array_equal(m.origin, easy.bounds[0])
    # Every world vertex lies in an occupied voxel (surface voxelization): this fails for any
    # other axis order, because Easy's vertices are not symmetric under swapping axes.
    vertices, _ = easy.world_mesh()
    lo, hi = m.bounds
    inside = np.all((vertices >= lo) & (vertices < hi), axis=1)
    assert inside.sum() > 50
    for v in vertices[inside]:
        k, j, i = m.index(v)
        assert m.occupancy[k, j, i], v
        c = m.centre(k, j, i)
        assert np.all(np.abs(c - v) <= 0.5 * m.voxel_size + 1e-9)
    np.testing.assert_allclose(centres(m)[3, 2, 1], m.centre(3, 2, 1))


def test_occupancy_and_medial_are_the_flag_bits(coarse):
    m = coarse
    np.testing.assert_array_equal(m.occupancy, (m.flags & 1) != 0)
    np.testing.assert_array_equal(m.medial, (m.flags & 2) != 0)
    assert m.occupancy.sum() == m.stats["occupied_voxels"]
    assert m.medial.sum() == m.stats["medial_voxels"]


def test_distance_equals_brute_force(coarse):
    m = coarse
    c = centres(m).reshape(-1, 3)
    occupied = c[m.occupancy.reshape(-1)]
    assert 0 < len(occupied) < len(c)
    brute = np.sqrt(((c[:, None, :] - occupied[None, :, :]) ** 2).sum(-1)).min(axis=1)
    np.testing.assert_allclose(m.distance.reshape(-1), brute, rtol=1e-6, atol=1e-4)
    assert np.all(m.distance[m.occupancy] == 0)


def test_distance_equals_scipy_edt(easy):
    m = voxprm.voxelize(easy, resolution=40, relaxation=4)
    edt = ndimage.distance_transform_edt(~m.occupancy) * m.voxel_size
    np.testing.assert_allclose(m.distance, edt, rtol=1e-6, atol=1e-3)
    assert m.relaxation == 4


def test_grids_are_read_only_views_owned_by_the_map(easy):
    m = voxprm.voxelize(easy, resolution=16, medial_distance=True)
    for name in ("flags", "distance", "medial_distance", "occupancy", "medial"):
        a, b = getattr(m, name), getattr(m, name)
        assert a.base is m, name  # the VoxelMap keeps the buffer alive
        assert not a.flags.owndata and not a.flags.writeable, name
        assert np.shares_memory(a, b), name  # the same memory each time: no copy
        with pytest.raises(ValueError):
            a[0, 0, 0] = 1
    assert m.medial_distance.dtype == np.float32
    assert voxprm.voxelize(easy, resolution=16).medial_distance is None


def test_a_view_keeps_its_map_alive(easy):
    m = voxprm.voxelize(easy, resolution=16)
    d = m.distance
    expected = d.copy()
    del m
    gc.collect()
    # The array holds the map: its base is still a live VoxelMap over the same memory.
    assert isinstance(d.base, voxprm.VoxelMap)
    assert np.shares_memory(d, d.base.distance)
    np.testing.assert_array_equal(d, expected)


def test_voxel_size_and_errors(easy):
    m = voxprm.voxelize(easy, voxel_size=50.0)
    assert m.voxel_size == 50.0
    np.testing.assert_array_equal(m.dims, np.ceil((easy.bounds[1] - easy.bounds[0]) / 50.0))
    cases = [
        (dict(resolution=0), "resolution: must be in 1..4096, got 0"),
        (dict(relaxation=27), "relaxation: must be in 0..26, got 27"),
        (dict(voxel_size=-1.0), "voxel_size: must be a positive number of metres, got -1"),
        (dict(threads=0), f"threads: must be in 1..{8 * HW} (8 x the {HW} hardware "
                          f"thread{'' if HW == 1 else 's'}), got 0"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError) as e:
            voxprm.voxelize(easy, **kwargs)
        assert str(e.value) == message
