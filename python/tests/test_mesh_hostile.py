"""glint.Mesh, Light, Eye and Threads on hostile input from Python: a clear
exception of the documented type (the C++ message where the C++ contract
refuses it) or the documented conservative answer, never a crash; and what
outlives what."""
import gc
import mmap
import re

import numpy as np
import pytest

import corpus as cp
import glint

POSITIONS, NORMALS, FACES = cp.grid_mesh(np.random.default_rng(3), side=12)
MESH = glint.Mesh.build(POSITIONS, NORMALS, FACES)
LIGHT, EYE = glint.Light.point((0.2, 0.1, 1.5)), glint.Eye.at((0, 0, 3))
LIGHTS = [LIGHT, glint.Light.directional((0, 0.3, 1)), glint.Light.point((-0.5, 0.5, 0.4))]


def queries():
    """Every query, with its arguments as keywords, for swapping one out."""
    return {
        "place": lambda **kw: MESH.place(**{"light": LIGHT, "eye": EYE, "shininess": 32.0, **kw}),
        "specular_masks": lambda **kw: MESH.specular_masks(**{"lights": LIGHTS, "eye": EYE, "shininess": 32.0, **kw}),
        "cluster_masks": lambda **kw: MESH.cluster_masks(**{"lights": LIGHTS, "eye": EYE, "shininess": 32.0, **kw}),
    }


BAD_BUILD = [
    (dict(positions=None), TypeError, "positions is None"),
    (dict(positions="abc"), TypeError, "must hold real numbers"),
    (dict(normals=NORMALS.astype(np.complex64)), TypeError, "dtype complex64"),
    (dict(normals=NORMALS > 0), TypeError, "dtype bool"),
    (dict(positions=POSITIONS.astype(object)), TypeError, "dtype object"),
    (dict(positions=POSITIONS[:, :2]), ValueError, r"positions must have shape \(v, 3\)"),
    (dict(positions=POSITIONS[None]), ValueError, r"positions must have shape \(v, 3\)"),
    (dict(normals=NORMALS.reshape(-1)), ValueError, r"normals must have shape \(v, 3\)"),
    (dict(normals=NORMALS[:-1]), ValueError, re.escape(f"glint::Mesh::build: {len(NORMALS) - 1} normals for")),
    (dict(indices=None), TypeError, "indices is None"),
    (dict(indices=FACES.astype(np.float32)), TypeError, "indices must be integers"),
    (dict(indices=FACES[:, :2]), ValueError, r"indices must have shape \(t, 3\) or \(3t,\)"),
    (dict(indices=FACES.reshape(-1)[:-1]), ValueError, "is not a multiple of 3"),
    (dict(indices=-FACES.astype(np.int64) - 1), IndexError, "is negative"),
    (dict(indices=FACES.astype(np.int64) + 2**32), IndexError, "does not fit in 32 bits"),
    (dict(indices=np.full((2, 3), len(POSITIONS), np.uint32)), IndexError, "glint::Mesh::build: index"),
    (dict(indices=[[0, 1, 2], [0, 1]]), ValueError, ""),  # numpy: ragged
    (dict(threads="some"), ValueError, "'some' is not one of calling, all"),
    (dict(threads=2), ValueError, "is not a glint.Threads value"),
    (dict(threads=None), TypeError, "must be a glint.Threads"),
]


@pytest.mark.parametrize("change, error, message", BAD_BUILD, ids=[str(i) for i in range(len(BAD_BUILD))])
def test_build_refuses(change, error, message):
    args = {"positions": POSITIONS, "normals": NORMALS, "indices": FACES, **change}
    with pytest.raises(error, match=message):
        glint.Mesh.build(**args)


BAD_QUERY = [
    (dict(eye=None), TypeError, "eye must be a glint.Eye"),
    (dict(eye=(0, 0, 3)), TypeError, "eye must be a glint.Eye"),
    (dict(eye=LIGHT), TypeError, "not a Light"),
    (dict(eye=glint.Eye((0, 0, 3), w=0.5)), ValueError, "the eye has w = 0.5"),
    (dict(shininess=np.nan), ValueError, "glint::"),
    (dict(shininess=-1.0), ValueError, "glint::"),
    (dict(shininess=64.0, cutoff=1.0), ValueError, "glint::"),
    (dict(shininess=64.0, cutoff=0.0), ValueError, "glint::"),
    (dict(shininess=1e39), ValueError, "glint::"),  # rounds to +inf as a float
    (dict(threads="some"), ValueError, "'some' is not one of calling, all"),
    (dict(threads=2), ValueError, "is not a glint.Threads value"),
    (dict(threads=True), TypeError, "must be a glint.Threads"),
    (dict(threads=glint.Isa.scalar), TypeError, "must be a glint.Threads"),
    (dict(threads=None), TypeError, "must be a glint.Threads"),
]


@pytest.mark.parametrize("query", list(queries()))
@pytest.mark.parametrize("change, error, message", BAD_QUERY, ids=[str(i) for i in range(len(BAD_QUERY))])
def test_queries_refuse(query, change, error, message):
    with pytest.raises(error, match=message):
        queries()[query](**change)


BAD_LIGHTS = [
    (None, TypeError, "is None"),
    (LIGHT, TypeError, r"one light: \[light\]"),
    ([LIGHT, (1, 2, 3)], TypeError, r"lights\[1\] must be a glint.Light"),
    ([LIGHT, EYE], TypeError, r"lights\[1\] must be a glint.Light.*not a Eye"),
    ([EYE], TypeError, "must hold real numbers"),
    ("abc", TypeError, "must hold real numbers"),
    (np.zeros(3), ValueError, r"lights must have shape \(k, 3\) or \(k, 4\), not \(3,\)"),
    (np.zeros((2, 5)), ValueError, r"not \(2, 5\)"),
    (np.zeros((0, 5)), ValueError, r"not \(0, 5\)"),
    (np.zeros((2, 2, 3)), ValueError, r"not \(2, 2, 3\)"),
    (np.zeros((2, 3), dtype=np.complex128), TypeError, "dtype complex128"),
    (np.ones((65, 3)), ValueError, re.escape("65 lights (at most 64)")),
    ([LIGHT] * 65, ValueError, re.escape("65 lights (at most 64)")),
    (np.array([[0, 0, 1, 0.5]]), ValueError, "light 0 has w = 0.5"),
    ([LIGHT, glint.Light((1, 2, 3), w=-1)], ValueError, "light 1 has w = -1"),
]


@pytest.mark.parametrize("query", ["specular_masks", "cluster_masks"])
@pytest.mark.parametrize("lights, error, message", BAD_LIGHTS, ids=[str(i) for i in range(len(BAD_LIGHTS))])
def test_masks_refuse_lights(query, lights, error, message):
    with pytest.raises(error, match=message):
        queries()[query](lights=lights)


@pytest.mark.parametrize("query", ["specular_masks", "cluster_masks"])
def test_masks_refuse_spots(query):
    call = queries()[query]
    with pytest.raises(ValueError, match=re.escape("2 spots for 3 lights (want 1, or one per light)")):
        call(shininess=[8.0, 16.0])
    with pytest.raises(ValueError, match=re.escape("0 spots for 3 lights")):
        call(shininess=[])
    with pytest.raises(ValueError, match="3 shininess values but 2 cutoffs"):
        call(shininess=[8.0, 16.0, 32.0], cutoff=[0.1, 0.2])
    with pytest.raises(ValueError, match=r"shininess must be a number or a 1-D array, not shape \(3, 1\)"):
        call(shininess=np.ones((3, 1)))
    with pytest.raises(ValueError, match="glint::"):
        call(shininess=[8.0, 16.0, 32.0], cutoff=[0.1, 0.2, 1.5])
    with pytest.raises(TypeError, match="shininess is None"):
        call(shininess=None)
    with pytest.raises(TypeError, match="dtype bool"):
        call(cutoff=np.array([True, False, True]))
    # An unused invalid spot is still refused (the C++ checks every one).
    with pytest.raises(ValueError, match="glint::"):
        MESH.specular_masks([], EYE, [np.nan])


def test_threads_is_keyword_only():
    with pytest.raises(TypeError):
        glint.Mesh.build(POSITIONS, NORMALS, FACES, glint.Threads.all)
    with pytest.raises(TypeError):
        MESH.place(LIGHT, EYE, 32.0, 1 / 255, glint.Threads.all)
    with pytest.raises(TypeError):
        MESH.specular_masks(LIGHTS, EYE, 32.0, 1 / 255, "all")


def test_light_and_eye_constructors():
    assert glint.Light.point([1, 2, 3]).w == 1.0 and glint.Light.directional((0, 0, 2)).w == 0.0
    assert glint.Eye.at((1, 2, 3)).xyz == (1.0, 2.0, 3.0) and glint.Eye.distant((0, 0, 1)).w == 0.0
    assert glint.Light().xyz == (0.0, 0.0, 0.0) and glint.Light().w == 1.0
    assert glint.Light.point((0.1, 0, 0)).xyz[0] == float(np.float32(0.1))  # held as float32
    assert repr(glint.Light.directional((0, 0, 1))) == "glint.Light.directional((0.0, 0.0, 1.0))"
    assert repr(glint.Eye((1, 2, 3), w=0.5)) == "glint.Eye((1.0, 2.0, 3.0), w=0.5)"
    for bad, error in ((None, TypeError), ((1, 2), ValueError), (np.zeros((1, 3)), ValueError), ("xyz", TypeError)):
        for make in (glint.Light.point, glint.Light.directional, glint.Eye.at, glint.Eye.distant, glint.Light):
            with pytest.raises(error):
                make(bad)
    assert glint.max_lights == 64
    assert [t.name for t in glint.Threads] == ["calling", "all"] and glint.Threads.all == 1


def all_bits(k):
    return np.uint64((1 << k) - 1)


def test_hostile_values_get_the_conservative_answer():
    """Non-finite and zero normals, non-finite and huge positions: their
    triangles keep every light's bit and get outside_crossing; a non-finite
    light or eye, or a light opposite a distant eye, keeps every bit."""
    positions, normals = POSITIONS.copy(), NORMALS.copy()
    hostile = {0: ("normal", np.nan), 5: ("normal", np.inf), 9: ("normal", 0.0), 14: ("position", np.nan),
               20: ("position", -np.inf), 30: ("position", 2.0**61)}
    for t, (what, value) in hostile.items():
        v = FACES[t, 1]
        (normals if what == "normal" else positions)[v] = value
    mesh = glint.Mesh.build(positions, normals, FACES)
    touched = np.flatnonzero(np.isin(FACES, [FACES[t, 1] for t in hostile]).any(axis=1))
    for threads in glint.Threads:
        bits = mesh.specular_masks(LIGHTS, EYE, 32.0, threads=threads)
        assert (bits[touched] == all_bits(3)).all()
        assert (bits < np.uint64(8)).all()  # bits at and above k are 0
        codes = mesh.place(LIGHT, EYE, 32.0, threads=threads)
        assert (codes[touched] == glint.Placement.outside_crossing).all()
    for light in (glint.Light.point((np.nan, 0, 1)), glint.Light.point((np.inf, 0, 1)),
                  glint.Light.directional((0, 0, 0))):
        assert (MESH.specular_masks([light], EYE, 32.0) == 1).all()
        assert (MESH.place(light, EYE, 32.0) == glint.Placement.outside_crossing).all()
    assert (MESH.specular_masks(LIGHTS, glint.Eye.at((np.nan, 0, 0)), 32.0) == all_bits(3)).all()
    opposite = MESH.specular_masks([glint.Light.directional((0, 0, -1))], glint.Eye.distant((0, 0, 1)), 32.0)
    assert (opposite == 1).all()
    assert (MESH.cluster_masks([glint.Light.point((np.nan, 0, 1))], EYE, 32.0) == 1).all()


def test_empty_inputs():
    empty = glint.Mesh.build(np.zeros((0, 3)), np.zeros((0, 3), np.float32), [])
    for mesh in (empty, glint.Mesh(), glint.Mesh.build(POSITIONS, NORMALS, np.zeros((0, 3), np.int64))):
        assert len(mesh) == 0 and mesh.cluster_count == 0
        assert mesh.clusters.shape == (0, 2) and mesh.cluster_order.shape == (0,)
        assert mesh.place(LIGHT, EYE, 8.0).shape == (0,)
        assert mesh.specular_masks(LIGHTS, EYE, 8.0).dtype == np.uint64
        assert mesh.cluster_masks([], EYE, 8.0).shape == (0,)
        with pytest.raises(ValueError, match="shininess must be finite and > 0"):
            mesh.place(LIGHT, EYE, -8.0)  # arguments are checked even with nothing to classify
    assert (MESH.specular_masks([], EYE, 8.0) == 0).all()
    assert (MESH.specular_masks(np.zeros((0, 4)), EYE, 8.0) == 0).all()
    assert (MESH.cluster_masks((), EYE, 8.0) == 0).all()


def test_views_are_read_only_and_keep_the_mesh_alive():
    mesh = glint.Mesh.build(POSITIONS, NORMALS, FACES)
    clusters, order = mesh.clusters, mesh.cluster_order
    want = clusters.copy(), order.copy()
    with pytest.raises(ValueError, match="read-only"):
        order[0] = 1
    with pytest.raises(ValueError, match="read-only"):
        clusters[0, 1] = 0
    del mesh
    gc.collect()
    glint.Mesh.build(POSITIONS * 2, NORMALS, FACES[::-1])  # reuse the freed memory, if it were freed
    assert np.array_equal(clusters, want[0]) and np.array_equal(order, want[1])
    assert clusters.base is not None and order.base is not None


def test_build_copies_its_inputs():
    positions, normals, faces = POSITIONS.copy(), NORMALS.copy(), FACES.copy()
    mesh = glint.Mesh.build(positions, normals, faces)
    want = mesh.specular_masks(LIGHTS, EYE, 32.0)
    positions[:] = np.nan
    normals[:] = 0
    faces[:] = 0
    del positions, normals, faces
    gc.collect()
    assert np.array_equal(mesh.specular_masks(LIGHTS, EYE, 32.0), want)


def test_too_many_vertices_is_an_overflow_error():
    """2^32 - 1 vertices over 48 GiB of address space reserved without memory
    (MAP_NORESERVE): Mesh::build refuses the count before reading anything."""
    count = 2**32 - 1
    no_reserve = getattr(mmap, "MAP_NORESERVE", 0x4000)  # Linux's value on x86-64 and AArch64
    buffer = mmap.mmap(-1, 12 * count, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS | no_reserve)
    try:
        points = np.frombuffer(buffer, dtype=np.float32).reshape(count, 3)
        with pytest.raises(OverflowError, match=re.escape("glint::Mesh::build: 2^32 - 1 or more vertices or triangles")):
            glint.Mesh.build(points, points, [])
        del points
    finally:
        buffer.close()


def test_shininess_as_a_python_int_past_64_bits():
    """A Python int is a number, as for glint.place: 2**64 as 2.0**64 (it
    was numpy's object array, a TypeError); past a double, OverflowError."""
    m = glint.Mesh.build(np.eye(3, dtype=np.float32), np.eye(3, dtype=np.float32), np.array([0, 1, 2], np.uint32))
    lights, eye = [glint.Light.point([5, 5, 5])], glint.Eye.at([0, 0, 9])
    np.testing.assert_array_equal(m.specular_masks(lights, eye, 2**64), m.specular_masks(lights, eye, 2.0**64))
    np.testing.assert_array_equal(m.specular_masks(lights, eye, 64), m.specular_masks(lights, eye, 64.0))
    with pytest.raises(OverflowError):
        m.specular_masks(lights, eye, 10**400)
