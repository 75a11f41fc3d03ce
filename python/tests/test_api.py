"""The module's surface: version, enums, ISA control (in this process and
through GLINT_ISA in a fresh one), object properties and docstrings."""
import enum
import os
import subprocess
import sys

import numpy as np
import pytest

import glint


def test_version_is_the_cpp_projects():
    assert glint.__version__ == os.environ["GLINT_VERSION"]


def test_enums_are_int_enums_with_the_cpp_names_and_values():
    expected = {
        glint.Method: ["paper_xoy", "paper", "safe", "exact", "cone"],
        glint.Placement: ["outside", "outside_crossing", "inside", "inside_crossing", "covering"],
        glint.Isa: ["scalar", "sse4_1", "avx2", "avx512", "neon"],
    }
    for cls, names in expected.items():
        assert issubclass(cls, enum.IntEnum) and cls.__module__ == "glint" and cls.__doc__
        assert [m.name for m in cls] == names and [int(m) for m in cls] == list(range(len(names)))
    codes = glint.place(np.array([[[0, 0, 1], [0, 1, 1], [1, 0, 1]]], np.float32), [0, 0, 1], 1.0, 0.001)
    assert glint.Placement(codes[0]) is glint.Placement.covering


def test_isa_control():
    supported = glint.supported_isas()
    assert supported[-1] is glint.Isa.scalar and all(isinstance(i, glint.Isa) for i in supported)
    assert glint.active_isa() is supported[0]
    for isa in supported:
        for form in (isa, isa.name, int(isa)):
            glint.force_isa(form)
            assert glint.active_isa() is isa
    glint.reset_isa()
    assert glint.active_isa() is supported[0]


def run_fresh(code, **env):
    """`code` in a new interpreter with the module under test and `env`."""
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={**os.environ, **env}, timeout=120)


def test_glint_isa_environment_variable():
    for isa in glint.supported_isas():
        result = run_fresh("import glint; print(glint.active_isa().name)", GLINT_ISA=isa.name)
        assert result.returncode == 0 and result.stdout.strip() == isa.name, result.stderr
    # A bad value: import works, the first call raises RuntimeError naming the choices.
    code = ("import glint\n"
            "try:\n    glint.detect('safe', [[[0, 0, 1]] * 3], [0, 0, 1])\n"
            "except RuntimeError as e:\n    print('RuntimeError', e)\n")
    result = run_fresh(code, GLINT_ISA="avx1024")
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("RuntimeError") and "avx1024" in result.stdout and "scalar" in result.stdout


def test_objects_describe_themselves():
    tris = np.array([[[0, 0, 1], [0, 1, 1], [1, 0, 1]]] * 10, np.float32)
    prepared = glint.prepare("paper", tris)
    assert len(prepared) == 10 and prepared.method is glint.Method.paper and prepared.bytes_per_triangle > 0
    assert prepared.memory_bytes >= 10 * prepared.bytes_per_triangle - 10
    assert repr(prepared).startswith("<glint.Prepared paper, 10 triangles")
    index = glint.NormalIndex.build(glint.Method.exact, tris, resolution=3)
    assert len(index) == 10 and index.resolution == 3 and index.method is glint.Method.exact
    assert index.memory_bytes > 0 and index.largest_cell >= 1 and index.filed_entries >= 10 - index.overflow_count
    assert repr(index) == "<glint.NormalIndex exact, 10 triangles, resolution 3>"
    with pytest.raises(AttributeError):
        prepared.method = glint.Method.safe


def test_every_function_is_documented():
    for name in ("detect", "place", "prepare", "spot_radius", "halfway", "halfway_at_centroids", "triangle_normals",
                 "active_isa", "supported_isas", "force_isa", "reset_isa"):
        assert len(getattr(glint, name).__doc__) > 60, name
    assert "asfortranarray" in glint.__doc__ and "GIL" in glint.__doc__
    assert glint.Prepared.__doc__ and glint.NormalIndex.__doc__ and glint.NormalIndex.build.__doc__


def test_index_plans_answer_as_the_scan():
    import corpus as cp
    rng = np.random.default_rng(5)
    tris = np.asfortranarray(cp.random_triangles(rng, 4000))
    hs = cp.random_units(rng, 24).astype(np.float32)
    expected = {m: [np.flatnonzero(glint.detect(m, tris, h)) for h in hs] for m in ("safe", "exact")}
    for plan, strategy in (("automatic", None), ("cells", "cells"), ("culled_scan", "scan"), ("plain_scan", "scan")):
        for m in ("safe", "exact"):
            index = glint.NormalIndex.build(m, tris, plan=plan)
            if strategy:
                assert index.strategy == strategy, (plan, m)
            assert (index.scan_blocks > 0) == (plan == "culled_scan" or (plan == "automatic" and index.scan_blocks > 0))
            if plan == "culled_scan":
                assert "culled scan" in repr(index) and index.resolution == 0 and index.levels == 0
            if plan == "plain_scan":
                assert repr(index).endswith("plain scan>") and index.scan_blocks == 0
            for h, want in zip(hs, expected[m]):
                np.testing.assert_array_equal(index.query(h), want)
    with pytest.raises(ValueError, match="plan 'bogus'"):
        glint.NormalIndex.build("safe", tris, plan="bogus")
    with pytest.raises(TypeError, match="plan must be a str"):
        glint.NormalIndex.build("safe", tris, plan=3)
    with pytest.raises(ValueError, match="explicit resolution"):
        glint.NormalIndex.build("safe", tris, resolution=3, plan="culled_scan")


def test_index_build_on_threads_is_the_same_index():
    """NormalIndex.build(..., threads=Threads.all): IndexOptions::threads, the
    same index entry for entry; keyword only, and refused when bad."""
    import corpus as cp
    rng = np.random.default_rng(6)
    tris = np.asfortranarray(cp.random_triangles(rng, 70000))  # (past the build's one-piece sizes)
    hs = cp.random_units(rng, 16).astype(np.float32)
    for m in ("safe", "exact"):
        for plan in ("automatic", "cells", "culled_scan"):
            one = glint.NormalIndex.build(m, tris, plan=plan)
            two = glint.NormalIndex.build(m, tris, plan=plan, threads=glint.Threads.all)
            three = glint.NormalIndex.build(m, tris, plan=plan, threads="all")
            assert repr(one) == repr(two) == repr(three) and one.memory_bytes == two.memory_bytes
            for h in hs:
                np.testing.assert_array_equal(one.query(h), two.query(h))
                np.testing.assert_array_equal(one.query_spot(h, 32.0), three.query_spot(h, 32.0))
    with pytest.raises(ValueError, match="'some' is not one of calling, all"):
        glint.NormalIndex.build("safe", tris, threads="some")
    with pytest.raises(TypeError, match="must be a glint.Threads"):
        glint.NormalIndex.build("safe", tris, threads=None)
    with pytest.raises(TypeError):
        glint.NormalIndex.build("safe", tris, 0, "automatic", "all")  # keyword only
