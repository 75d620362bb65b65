"""Shared fixtures of the Python module's tests: the bundled problems, loaded once."""
import pathlib

import pytest

import voxprm

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = REPO / "data" / "omplapp"


@pytest.fixture(scope="session")
def easy():
    return voxprm.load_problem(DATA / "Easy.cfg")


@pytest.fixture(scope="session")
def cubicles():
    return voxprm.load_problem(DATA / "cubicles.cfg")
