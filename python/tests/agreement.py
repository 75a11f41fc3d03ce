"""What the agreement tests (test_agreement.py, test_mesh.py) share: the ISAs
compared, and the comparison of a module result or exception with the bytes
or the exception glint_py_reference wrote."""
import os

import numpy as np
import pytest

import glint

ERROR_TYPES = {"invalid_argument": ValueError, "out_of_range": IndexError, "length_error": OverflowError}


def agreement_isas():
    """Every ISA; under the sanitizers (GLINT_PY_SANITIZED, set by CTest
    there) the widest and scalar: the binding's code is the same for all, and
    the kernels' own sanitized runs are the C++ suite's."""
    isas = [isa.name for isa in glint.supported_isas()]
    if os.environ.get("GLINT_PY_SANITIZED"):
        return [isas[0], "scalar"] if isas[0] != "scalar" else ["scalar"]
    return isas


def same_bytes(got, path, order=None, what=""):
    got = np.asarray(got)
    if order is not None:
        got = got[order]
    want = np.fromfile(path, dtype=np.uint8)
    got_bytes = np.ascontiguousarray(got).view(np.uint8).reshape(-1)
    assert got_bytes.shape == want.shape, f"{what}: {got_bytes.size} bytes, C++ wrote {want.size} ({path.name})"
    if not np.array_equal(got_bytes, want):
        where = np.flatnonzero(got_bytes != want)
        raise AssertionError(f"{what}: {where.size} bytes differ from C++ ({path.name}), first at {where[:8]}")


def same_error(path, call, what=""):
    """`call` raises what C++ threw (NAME.error: type, message), same message."""
    kind, message = path.with_name(path.name + ".error").read_text().split("\n", 1)
    with pytest.raises(ERROR_TYPES[kind]) as raised:
        call()
    assert str(raised.value) == message, what
