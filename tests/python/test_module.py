"""The package's surface: names, version, the error class."""
import voxprm


def test_names_and_version():
    assert voxprm.planners() == ["prm", "lazyprm", "prmstar", "rrtconnect", "portfolio"]
    assert "voxel" in voxprm.samplers() and "uniform" in voxprm.samplers()
    assert voxprm.__version__.count(".") == 2
    for name in ("load_problem", "voxelize", "plan", "validate", "build_roadmap", "load_roadmap",
                 "Problem", "VoxelMap", "PlanResult", "PathCheck", "Roadmap", "QueryResult"):
        assert name in voxprm.__all__, name
    assert issubclass(voxprm.InputError, ValueError)
