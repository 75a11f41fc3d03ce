"""Shared set-up: the module under test must be the one this build made
(GLINT_PY_MODULE, set by CTest), not another `glint` on sys.path; every test
leaves the ISA choice as it found it."""
import os
import pathlib

import pytest

import glint


def pytest_configure(config):
    expected = os.environ.get("GLINT_PY_MODULE")
    if not expected:
        raise pytest.UsageError("GLINT_PY_MODULE is not set: run the suite through ctest -L python "
                                "(it sets PYTHONPATH and the paths the tests need)")
    if pathlib.Path(glint.__file__).resolve() != pathlib.Path(expected).resolve():
        raise pytest.UsageError(f"imported {glint.__file__}, not the module under test {expected}")


@pytest.fixture(autouse=True)
def automatic_isa():
    yield
    glint.reset_isa()


def env_path(name):
    value = os.environ.get(name)
    if not value:
        raise pytest.UsageError(f"{name} is not set: run the suite through ctest -L python")
    return pathlib.Path(value)
