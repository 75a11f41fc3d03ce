"""Which layouts are read in place and which are copied (docs/python.md §3),
measured with tracemalloc (numpy reports its buffers to it): a call on a
layout read in place allocates its output and nothing in proportion to the
input; a copied layout allocates the copy. Also: what outlives what, and that
objects built from arrays hold their own copies."""
import gc
import tracemalloc

import numpy as np
import pytest

import corpus as cp
import glint

N = 1 << 16
SLACK = 16 << 10  # bookkeeping allocations of a call, far below one byte per triangle


@pytest.fixture(scope="module")
def tris():
    return cp.random_triangles(np.random.default_rng(3), N)


@pytest.fixture(scope="module")
def normals_layouts(tris):
    return {name: arg for name, arg, _ in cp.layouts(tris)}


@pytest.fixture(scope="module")
def h_layouts():
    return {name: arg for name, arg, _ in cp.layouts(cp.random_units(np.random.default_rng(5), N).astype(np.float32))}


def peak_allocation(call):
    call()  # first use: imports, ISA choice
    gc.collect()
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        result = call()
        return tracemalloc.get_traced_memory()[1] - before, result
    finally:
        tracemalloc.stop()


IN_PLACE_NORMALS = ["fortran", "soa_transposed", "corners_fortran"]
# Aligned float32 in any other strides: detect() and place() read it batch by
# batch (a 192 KiB buffer of the C++ side's, invisible to tracemalloc and far
# below 36 bytes per triangle); prepare() and build() copy it whole.
STRIDED_NORMALS = ["c_order", "reversed", "every_other", "corners"]
COPIED_NORMALS = ["float64", "big_endian", "unaligned"]


@pytest.mark.parametrize("layout", IN_PLACE_NORMALS + STRIDED_NORMALS + COPIED_NORMALS)
def test_normals_read_in_place_in_batches_or_copied(normals_layouts, layout):
    normals = normals_layouts[layout]
    h_soa = np.asfortranarray(cp.random_units(np.random.default_rng(4), N).astype(np.float32))
    for call in (lambda: glint.detect("safe", normals, [0, 0, 1]), lambda: glint.place(normals, h_soa, 64.0)):
        peak, _ = peak_allocation(call)
        if layout in COPIED_NORMALS:
            assert peak >= N + 36 * N, f"{layout}: {peak} bytes, no copy of the normals?"
        else:
            assert peak <= N + SLACK, f"{layout}: {peak} bytes allocated for {N} triangles"
    peak, _ = peak_allocation(lambda: glint.prepare("exact", normals))
    if layout in IN_PLACE_NORMALS:
        assert peak <= SLACK, f"{layout}: prepare allocated {peak} bytes"
    else:
        assert peak >= 36 * N, f"{layout}: prepare allocated {peak} bytes, no whole copy?"


@pytest.mark.parametrize("layout", ["fortran", "c_order", "reversed", "every_other", "float64"])
def test_per_triangle_h_read_in_place_in_batches_or_copied(tris, h_layouts, layout):
    normals = np.asfortranarray(tris)
    argument = h_layouts[layout]
    if layout == "reversed":
        normals = np.asfortranarray(tris[::-1])
    peak, _ = peak_allocation(lambda: glint.detect("exact", normals, argument))
    if layout == "float64":
        assert peak >= N + 12 * N, f"{layout}: {peak} bytes, no copy of h?"
    else:
        assert peak <= N + SLACK, f"{layout}: {peak} bytes"
    prepared = glint.prepare("exact", normals)
    peak, _ = peak_allocation(lambda: prepared.detect(argument))
    if layout == "fortran":
        assert peak <= N + SLACK, f"Prepared.detect: {peak} bytes"
    else:
        assert peak >= N + 12 * N, f"Prepared.detect, {layout}: {peak} bytes, no copy of h?"


def test_outputs_feed_the_next_call_in_place(tris):
    rng = np.random.default_rng(6)
    vertex_normals = cp.random_units(rng, 5000).astype(np.float32)
    positions = rng.normal(size=(5000, 3)).astype(np.float32)
    faces = rng.integers(0, 5000, size=(N, 3)).astype(np.uint32)
    peak, normals = peak_allocation(lambda: glint.triangle_normals(vertex_normals, faces))
    # The storage is the C++ TriangleNormals' (not seen by tracemalloc): no
    # numpy copy of it; the indices are always copied (12 bytes a triangle,
    # docs/python.md §3: read in place, a racing write passed the check).
    assert normals.strides[0] == 4 and 12 * N <= peak <= 12 * N + SLACK
    peak, h = peak_allocation(lambda: glint.halfway_at_centroids(positions, faces, [9, 9, 9], [0, 0, 5]))
    assert h.strides[0] == 4 and peak <= 12 * N + 12 * N + SLACK  # positions (C order) in place, the faces copied
    peak, _ = peak_allocation(lambda: glint.detect("safe", normals, h))
    assert peak <= N + SLACK
    peak, _ = peak_allocation(lambda: glint.place(normals, h, 32.0))
    assert peak <= N + SLACK
    prepared = glint.prepare("exact", normals)
    peak, _ = peak_allocation(lambda: prepared.detect(h))
    assert peak <= N + SLACK
    peak, _ = peak_allocation(lambda: glint.halfway_at_centroids(positions, faces.astype(np.int64), [9, 9, 9], [0, 0, 5]))
    assert peak >= 12 * N + 12 * N, "int64 indices are converted to uint32"
    assert peak <= 12 * N + 24 * N + 12 * N + SLACK  # (numpy's int64 astype, then the uint32 copy)


def test_output_dtypes_and_values(tris):
    detected = glint.detect("cone", tris, [0, 0, 1])
    assert detected.dtype == np.bool_ and detected.shape == (N,)
    assert set(np.unique(detected.view(np.uint8))) <= {0, 1}
    codes = glint.place(tris, [0, 0, 1], 8.0)
    assert codes.dtype == np.uint8 and set(np.unique(codes)) <= set(glint.Placement)
    assert glint.NormalIndex.build("safe", tris).query([0, 0, 1]).dtype == np.uint32
    assert glint.halfway([1, 0, 0], [0, 1, 0]).dtype == np.float32


def test_read_only_inputs_are_read_not_written(tris):
    normals = np.asfortranarray(tris)
    normals.flags.writeable = False
    before = normals.copy()
    glint.detect("safe", normals, [0, 0, 1])
    glint.place(normals, [0, 0, 1], 16.0)
    glint.prepare("safe", normals)
    glint.NormalIndex.build("exact", normals)
    assert np.array_equal(before.view(np.uint32), normals.view(np.uint32))


def test_read_in_place_sees_the_array_as_it_is_at_the_call(tris):
    normals = np.asfortranarray(tris)
    first = glint.detect("exact", normals, [0, 0, 1])
    normals[:] = [[0, 0, 1], [0, 1, 1], [1, 0, 1]]  # (0, 0, 1) is now every triangle's corner a
    assert glint.detect("exact", normals, [0, 0, 1]).all() and not first.all()


def test_prepared_and_index_hold_their_own_copies(tris):
    normals = np.asfortranarray(tris)
    h = [0.3, 0.5, 0.8]
    want = glint.detect("safe", normals, h)
    prepared, index = glint.prepare("safe", normals), glint.NormalIndex.build("safe", normals)
    normals[:] = np.nan  # would make every triangle a "cannot rule out"
    del normals
    gc.collect()
    assert np.array_equal(prepared.detect(h), want)
    assert np.array_equal(index.query(h), np.flatnonzero(want))


def test_results_outlive_their_makers():
    rng = np.random.default_rng(8)
    vertex_normals = cp.random_units(rng, 100).astype(np.float32)
    faces = rng.integers(0, 100, size=(300, 3))
    normals = glint.triangle_normals(vertex_normals, faces)
    want = vertex_normals[faces]
    index = glint.NormalIndex.build("safe", normals)
    hits = index.query(vertex_normals[0])
    del index, vertex_normals, faces
    gc.collect()
    assert np.array_equal(normals, want)       # the C++ TriangleNormals is owned by the array
    assert hits.size >= 1 and np.all(np.diff(hits.astype(np.int64)) > 0)
    view = normals[::2, 1]                      # a view keeps the owner alive too
    del normals
    gc.collect()
    assert np.array_equal(view, want[::2, 1])
