"""Hostile input from Python: every bad argument gets a clear exception of the
documented type (TypeError for what is not numbers, ValueError for shapes and
values, IndexError for indices, OverflowError and MemoryError for sizes) or
the documented conservative answer; the interpreter survives all of it."""
import mmap
import re

import numpy as np
import pytest

import corpus as cp
import glint

TRIS = cp.random_triangles(np.random.default_rng(11), 40)
N = len(TRIS)


def normals_takers():
    """Every entry point that takes normals, called with `normals`."""
    return {
        "detect": lambda normals: glint.detect("safe", normals, [0, 0, 1]),
        "detect per-triangle h": lambda normals: glint.detect("exact", normals, np.ones((N, 3))),
        "place": lambda normals: glint.place(normals, [0, 0, 1], 64.0),
        "prepare": lambda normals: glint.prepare("cone", normals),
        "NormalIndex.build": lambda normals: glint.NormalIndex.build("safe", normals),
    }


BAD_NORMALS = [
    (None, TypeError, "normals is None"),
    ("abc", TypeError, "must hold real numbers"),
    ({"a": 1}, TypeError, "must hold real numbers"),
    (object(), TypeError, "must hold real numbers"),
    (TRIS.astype(np.complex64), TypeError, "dtype complex64"),
    (TRIS > 0, TypeError, "dtype bool"),
    (TRIS.astype(object), TypeError, "dtype object"),
    (np.zeros((N, 3, 3), dtype="datetime64[s]"), TypeError, "datetime64"),
    (np.zeros((N, 3, 3), dtype=[("x", "f4")]), TypeError, "must hold real numbers"),
    (5.0, ValueError, r"shape \(n, 3, 3\).*not \(\)"),
    (TRIS[0], ValueError, r"not \(3, 3\)"),
    (TRIS[:, 0], ValueError, r"not \(40, 3\)"),
    (TRIS.reshape(N, 9), ValueError, r"not \(40, 9\)"),
    (np.zeros((N, 3, 4), np.float32), ValueError, r"not \(40, 3, 4\)"),
    (np.zeros((N, 4, 3), np.float32), ValueError, r"not \(40, 4, 3\)"),
    (TRIS[..., None], ValueError, r"not \(40, 3, 3, 1\)"),
    (TRIS.transpose(1, 2, 0), ValueError, r"not \(3, 3, 40\)"),       # SoA rows are read through a transpose
    ([[[0, 0, 1], [0, 1, 0], [1, 0, 0]], [[0, 0, 1], [0, 1]]], ValueError, ""),  # ragged: numpy's own message
    ([TRIS[:, 0], TRIS[:, 1], TRIS[:, 2]], ValueError, "ambiguous"),
    ([TRIS[:3, 0], TRIS[:3, 1], TRIS[:3, 2]], ValueError, "ambiguous"),  # n = 3: would read as 3 triangles
    ((TRIS[:, 0], TRIS[:, 1]), ValueError, "three corners"),
    ((TRIS[:, 0], TRIS[:, 1], TRIS[:-1, 2]), ValueError, "40, 40 and 39 rows"),
    ((TRIS[:, 0], None, TRIS[:, 2]), TypeError, "corner b is None"),
    ((TRIS[:, 0], TRIS[:, 1], TRIS[:, 2, :2]), ValueError, r"corner c must have shape \(n, 3\)"),
    ((TRIS[:, 0], TRIS[:, 1], TRIS[:, 2].astype(np.complex128)), TypeError, "corner c must hold real"),
]


@pytest.mark.parametrize("bad, error, message", BAD_NORMALS, ids=[str(i) for i in range(len(BAD_NORMALS))])
def test_bad_normals(bad, error, message):
    for name, call in normals_takers().items():
        with pytest.raises(error, match=message):
            call(bad)


BAD_H = [
    (None, TypeError, "h is None"),
    ("up", TypeError, "must hold real numbers"),
    ([0, 0, 1j], TypeError, "complex"),
    ([0, 1], ValueError, r"shape \(3,\).*not \(2,\)"),
    ([[0, 0, 1]] * 5, ValueError, "5 h vectors for 40 triangles"),   # the C++ check, its message
    (np.ones((N, 2)), ValueError, r"not \(40, 2\)"),
    (np.ones((N, 3, 1)), ValueError, r"not \(40, 3, 1\)"),
    (np.ones((3, N)), ValueError, r"not \(3, 40\)"),
    (7.0, ValueError, r"not \(\)"),
]


@pytest.mark.parametrize("bad, error, message", BAD_H, ids=[str(i) for i in range(len(BAD_H))])
def test_bad_h(bad, error, message):
    prepared = glint.prepare("safe", TRIS)
    for call in (lambda: glint.detect("safe", TRIS, bad), lambda: glint.place(TRIS, bad, 8.0), lambda: prepared.detect(bad)):
        with pytest.raises(error, match=message):
            call()


def test_index_queries_take_one_h():
    index = glint.NormalIndex.build("exact", TRIS)
    for bad, error in ((np.ones((N, 3)), ValueError), (None, TypeError), ([1, 2], ValueError), ("x", TypeError)):
        with pytest.raises(error):
            index.query(bad)
        with pytest.raises(error):
            index.query_spot(bad, 8.0)


@pytest.mark.parametrize("method, error", [("bogus", ValueError), ("SAFE", ValueError), (5, ValueError),
                                           (-1, ValueError), (2**70, ValueError), (True, TypeError),
                                           (np.bool_(True), TypeError), (2.0, TypeError), (None, TypeError),
                                           (glint.Isa.avx2, TypeError), (glint.Placement.inside, TypeError),
                                           ([2], TypeError)])
def test_bad_method(method, error):
    for call in (lambda: glint.detect(method, TRIS, [0, 0, 1]), lambda: glint.prepare(method, TRIS),
                 lambda: glint.NormalIndex.build(method, TRIS)):
        with pytest.raises(error, match="method"):
            call()


def test_method_forms_agree():
    want = glint.detect(glint.Method.exact, TRIS, [0, 0, 1])
    for form in ("exact", 3, np.int64(3), np.uint8(3)):
        assert np.array_equal(glint.detect(form, TRIS, [0, 0, 1]), want)
    with pytest.raises(ValueError, match="paper_xoy, paper, safe, exact, cone"):
        glint.detect("Exact", TRIS, [0, 0, 1])
    with pytest.raises(ValueError, match="serves Method::safe and Method::exact, not cone"):
        glint.NormalIndex.build("cone", TRIS)


@pytest.mark.parametrize("shininess, cutoff, error", [
    (-1.0, 0.5, ValueError), (0.0, 0.5, ValueError), (np.nan, 0.5, ValueError), (np.inf, 0.5, ValueError),
    (1e39, 0.5, ValueError),        # beyond float: +inf, refused like inf (no undefined cast)
    (-1e39, 0.5, ValueError), (64.0, 0.0, ValueError), (64.0, 1.0, ValueError), (64.0, -0.5, ValueError),
    (64.0, 1e-50, ValueError),      # rounds to 0 in float
    (64.0, np.nan, ValueError), ("64", 0.5, TypeError), (None, 0.5, TypeError), (64.0, "0.5", TypeError),
    (10**400, 0.5, TypeError)])
def test_bad_spot(shininess, cutoff, error):
    index = glint.NormalIndex.build("safe", TRIS)
    for call in (lambda: glint.place(TRIS, [0, 0, 1], shininess, cutoff), lambda: glint.spot_radius(shininess, cutoff),
                 lambda: index.query_spot([0, 0, 1], shininess, cutoff)):
        with pytest.raises(error):
            call()


def test_shininess_rounds_to_float_as_numpy_does():
    # FLT_MAX and what rounds to it are accepted; from the midpoint between
    # FLT_MAX and 2^128 on (ties to even), +inf, refused as C++ refuses inf.
    for shininess in (3.4028234663852886e38, 3.4028235677973362e38, 3.4028235677973366e38, 3.402823567797337e38):
        with np.errstate(over="ignore"):
            as_float = np.float32(shininess)
        if np.isfinite(as_float):
            assert glint.place(TRIS, [0, 0, 1], shininess).shape == (N,)
        else:
            with pytest.raises(ValueError, match="got inf"):
                glint.place(TRIS, [0, 0, 1], shininess)


@pytest.mark.parametrize("resolution, error, message", [
    (-1, ValueError, "negative"), (2**40, ValueError, "32 bits"), (4097, ValueError, "above 4096"),
    (1.5, TypeError, "integer"), (True, TypeError, "integer"), (None, TypeError, "integer"), ("8", TypeError, "integer")])
def test_bad_resolution(resolution, error, message):
    with pytest.raises(error, match=message):
        glint.NormalIndex.build("safe", TRIS, resolution)


@pytest.mark.parametrize("isa, error", [("avx1024", ValueError), (17, ValueError), (-3, ValueError),
                                        (None, TypeError), (1.0, TypeError), (glint.Method.safe, TypeError)])
def test_bad_isa(isa, error):
    with pytest.raises(error):
        glint.force_isa(isa)


def test_absent_isa_refused_with_the_cpp_message():
    absent = [isa for isa in glint.Isa if isa not in glint.supported_isas()]
    assert absent, "every ISA of both architectures supported?"
    for isa in absent:
        with pytest.raises(ValueError, match=f"glint::force_isa: {isa.name}"):
            glint.force_isa(isa)
    assert glint.active_isa() == glint.supported_isas()[0]


def test_hostile_values_give_the_conservative_answer():
    for bad in (np.nan, np.inf, -np.inf, 0.0):
        normals = np.full((N, 3, 3), bad, dtype=np.float32)
        assert glint.detect("safe", normals, [0, 0, 1]).all()
        assert (glint.place(normals, [0, 0, 1], 64.0) == glint.Placement.outside_crossing).all()
        assert np.array_equal(glint.NormalIndex.build("exact", normals).query([0, 0, 1]), np.arange(N))
        h = [bad, 0, 1] if bad != 0 else [0, 0, 0]
        assert glint.detect("exact", TRIS, h).all() and glint.prepare("paper", TRIS).detect(h).all()
        assert np.array_equal(glint.NormalIndex.build("safe", TRIS).query_spot(h, 8.0), np.arange(N))
        assert (glint.place(TRIS, np.full((N, 3), bad), 8.0) == glint.Placement.outside_crossing).all()
    assert glint.halfway([0, 0, 0], [0, 0, 1]).tolist() == [0, 0, 0]
    assert glint.halfway([0, 0, 1], [0, 0, -1]).tolist() == [0, 0, 0]
    assert glint.halfway_at_centroids(np.full((3, 3), np.nan), [0, 1, 2], [1, 2, 3], [3, 2, 1]).tolist() == [[0, 0, 0]]


def test_empty_inputs():
    empty = np.zeros((0, 3, 3), np.float32)
    for normals in (empty, np.asfortranarray(empty), [], (np.zeros((0, 3)),) * 3):
        if isinstance(normals, list):
            with pytest.raises(ValueError):  # [] is shape (0,), not (0, 3, 3)
                glint.detect("safe", normals, [0, 0, 1])
            continue
        assert glint.detect("safe", normals, [0, 0, 1]).shape == (0,)
        assert glint.detect("safe", normals, np.zeros((0, 3))).shape == (0,)
        assert glint.place(normals, [0, 0, 1], 8.0).shape == (0,)
        prepared = glint.prepare("exact", normals)
        assert len(prepared) == 0 and prepared.bytes_per_triangle == 0 and prepared.detect([0, 0, 1]).shape == (0,)
        index = glint.NormalIndex.build("safe", normals)
        assert len(index) == 0 and index.query([0, 0, 1]).size == 0 and index.query_spot([0, 0, 1], 8.0).size == 0
    assert glint.triangle_normals(np.eye(3), np.zeros((0, 3), np.int64)).shape == (0, 3, 3)
    assert glint.halfway_at_centroids(np.zeros((0, 3)), [], [1, 2, 3], [0, 0, 1]).shape == (0, 3)
    assert len(glint.Prepared()) == 0 and glint.Prepared().detect([0, 0, 1]).shape == (0,)
    assert len(glint.NormalIndex()) == 0 and glint.NormalIndex().query([0, 0, 1]).size == 0
    with pytest.raises(ValueError, match="1 h vectors for 0 triangles"):
        glint.Prepared().detect(np.zeros((1, 3)))


@pytest.mark.parametrize("bad, error, message", [
    (np.array([0.0, 1, 2]), TypeError, "integers"), (np.array([True, False, True]), TypeError, "integers"),
    (None, TypeError, "None"), (np.zeros((2, 4), int), ValueError, r"\(t, 3\)"), (np.zeros((1, 1, 3), int), ValueError, ""),
    (np.array([0, 1, -1]), IndexError, "index -1 at position 2 is negative"),
    (np.array([0, 2**40, 1]), IndexError, "index 1099511627776 at position 1 does not fit in 32 bits"),
    (np.array([0, 1, 2**32 - 1], np.uint64), IndexError, "4294967295 at position 2 is out of range"),  # C++'s check
    (np.array([0, 1, 3], np.int32), IndexError, "index 3 at position 2 is out of range"),
    (np.array([0, 1, 2, 0], np.uint32), ValueError, "index count 4 is not a multiple of 3"),
    # A masked array by all its values: its min and max skip masked entries,
    # and this one wrapped onto vertex 1.
    (np.ma.array(np.array([0, 1, 2**32 + 1], np.int64), mask=[0, 0, 1]), IndexError, "4294967297 at position 2 does not fit"),
    (np.ma.array(np.array([0, 1, -2], np.int64), mask=[0, 0, 1]), IndexError, "index -2 at position 2 is negative"),
    (["a", "b", "c"], TypeError, "integers")])
def test_bad_indices(bad, error, message):
    positions = np.eye(3, dtype=np.float32)
    for call in (lambda: glint.halfway_at_centroids(positions, bad, [1, 2, 3], [0, 0, 1]),
                 lambda: glint.triangle_normals(positions, bad)):
        with pytest.raises(error, match=message):
            call()


def test_bad_points_and_vectors():
    faces = np.array([[0, 1, 2]])
    for bad, error in ((None, TypeError), (np.eye(3)[:, :2], ValueError), (np.zeros(9), ValueError),
                       ("xyz", TypeError), (np.eye(3, dtype=complex), TypeError)):
        with pytest.raises(error):
            glint.halfway_at_centroids(bad, faces, [1, 2, 3], [0, 0, 1])
        with pytest.raises(error):
            glint.triangle_normals(bad, faces)
    for light, error in (([1, 2], ValueError), (None, TypeError), ([[1, 2, 3]], ValueError), ("abc", TypeError)):
        with pytest.raises(error):
            glint.halfway_at_centroids(np.eye(3), faces, light, [0, 0, 1])
        if light != [[1, 2, 3]]:  # one row of pairs is valid for halfway()
            with pytest.raises(error):
                glint.halfway(light, [0, 0, 1])
    with pytest.raises(ValueError, match="5 to_light rows but 4 to_eye rows"):
        glint.halfway(np.ones((5, 3)), np.ones((4, 3)))
    with pytest.raises(ValueError):
        glint.halfway(np.ones((5, 3, 1)), [0, 0, 1])


def test_huge_counts_are_refused_cleanly():
    # Broadcast views claim 2^40 triangles over 36 bytes: not readable in
    # place (stride 0), and their copy cannot be allocated.
    huge = np.broadcast_to(TRIS[:1], (2**40, 3, 3))
    for name, call in normals_takers().items():
        if name == "detect per-triangle h":
            continue
        with pytest.raises(MemoryError):
            call(huge)
    with pytest.raises(MemoryError):
        glint.detect("safe", TRIS, np.broadcast_to([0.0, 0, 1], (2**40, 3)))


def test_more_triangles_than_the_cpp_limit_is_an_overflow_error():
    # 2^32 triangles read in place: one float per triangle (strides (4, 0, 0))
    # over 16 GiB of address space reserved without memory (MAP_NORESERVE);
    # prepare() and build() refuse the count before reading anything.
    count = 2**32
    no_reserve = getattr(mmap, "MAP_NORESERVE", 0x4000)  # Linux's value on x86-64 and AArch64
    buffer = mmap.mmap(-1, 4 * count, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS | no_reserve)
    try:
        column = np.frombuffer(buffer, dtype=np.float32)
        normals = np.lib.stride_tricks.as_strided(column, shape=(count, 3, 3), strides=(4, 0, 0))
        with pytest.raises(OverflowError, match=re.escape("glint::prepare: more than 2^32 - 1 triangles")):
            glint.prepare("safe", normals)
        with pytest.raises(OverflowError, match=re.escape("glint::NormalIndex::build: more than 2^32 - 1 triangles")):
            glint.NormalIndex.build("safe", normals)
        del normals, column
    finally:
        buffer.close()


def test_still_working_afterwards():
    assert np.array_equal(glint.detect("safe", TRIS, [0, 0, 1]), glint.prepare("safe", TRIS).detect([0, 0, 1]))


def test_h_rows_that_disagree_with_strided_normals_fail_before_anything_is_read():
    """Strided normals and per-triangle h of another count: the C++
    contract's ValueError at once. It was one call on whole copies so that
    C++ could say it: 18 GiB gathered from 36 bytes of broadcast normals
    (2^29 triangles, 75 s); at 2^31 a MemoryError instead. (The 2 GB output
    is allocated first, never touched.)"""
    normals = np.broadcast_to(np.eye(3, dtype=np.float32), (2**31, 3, 3))
    h = np.ones((5, 3), np.float32)
    with pytest.raises(ValueError, match="glint::detect: 5 h vectors for 2147483648 triangles"):
        glint.detect("safe", normals, h)
    with pytest.raises(ValueError, match="glint::place: 5 h vectors for 2147483648 triangles"):
        glint.place(normals, h, 8.0)


@pytest.mark.parametrize("cls", [glint.Prepared, glint.NormalIndex, glint.Mesh])
def test_new_without_init_is_an_empty_object(cls):
    """cls.__new__(cls) without __init__ gave an object whose C++ value was
    allocated but never constructed: len() on it read garbage (UBSan) or
    crashed. Every instance is now born empty; __init__ after it changes
    nothing."""
    obj = cls.__new__(cls)
    assert type(obj) is cls and len(obj) == 0
    obj.__init__()
    assert len(obj) == 0 and obj.memory_bytes >= 0
    up = np.array([0, 0, 1], np.float32)
    if cls is glint.Prepared:
        assert obj.detect(up).shape == (0,)
    elif cls is glint.NormalIndex:
        assert obj.query(up).size == 0
    else:
        assert obj.specular_masks([glint.Light.point(up)], glint.Eye.at(2 * up), 8.0).shape == (0,)


@pytest.mark.parametrize("cls", [glint.Prepared, glint.NormalIndex, glint.Mesh])
def test_constructors_refuse_arguments_and_subclasses_construct_as_before(cls):
    """The empty constructor takes no arguments (a mistaken Mesh(pos, nrm,
    idx) must not be an empty mesh); a Python subclass is made by pybind11
    as before, its __init__ running the base's."""
    with pytest.raises(TypeError, match=r"takes no arguments \(.* makes one from data\)"):
        cls(1, x=2)
    with pytest.raises(TypeError, match="takes no arguments"):
        cls(np.zeros((3, 3), np.float32))

    class Sub(cls):
        def __init__(self, tag):
            super().__init__()
            self.tag = tag

    s = Sub("mine")
    assert type(s) is Sub and s.tag == "mine" and len(s) == 0

    class Forgets(cls):
        def __init__(self):
            pass

    with pytest.raises(TypeError, match=r"__init__\(\) must be called when overriding __init__"):
        Forgets()
