"""Threads: every kernel call releases the GIL, and several Python threads
calling at once (on shared inputs and shared Prepared / NormalIndex / Mesh objects,
while another thread switches the ISA) get exactly the single-threaded
bytes."""
import sys
import threading
import time

import numpy as np
import pytest

import corpus as cp
import glint

N = 20000


@pytest.fixture(scope="module")
def data():
    rng = np.random.default_rng(21)
    tris = np.asfortranarray(cp.random_triangles(rng, N))
    h = np.asfortranarray(cp.random_units(rng, N).astype(np.float32))
    positions = rng.normal(size=(N, 3)).astype(np.float32)
    faces = rng.integers(0, N, size=(N, 3)).astype(np.uint32)
    return dict(tris=tris, h=h, positions=positions, faces=faces, prepared=glint.prepare("safe", tris),
                index=glint.NormalIndex.build("exact", tris, plan="plain_scan"), mesh=glint.Mesh.build(positions, positions, faces))


def calls(d):
    """Every call that runs a kernel (or a C++ loop) outside the GIL. Vectors
    are float32 arrays, read in place: converting a list, numpy may release
    the GIL itself (in its casts), which the GIL test must not mistake for
    the binding's doing."""
    h, up = np.array([0.3, 0.5, 0.8], np.float32), np.array([0, 0, 1], np.float32)
    light, eye = np.array([5, 5, 5], np.float32), np.array([0, 0, 9], np.float32)
    lights = [glint.Light.point(light), glint.Light.directional(up), glint.Light.point(-light)]
    at = glint.Eye.at(eye)
    return {
        "detect": lambda: glint.detect("safe", d["tris"], h),
        "detect per-triangle h": lambda: glint.detect("exact", d["tris"], d["h"]),
        "detect copied": lambda: glint.detect("paper", np.ascontiguousarray(d["tris"]), up),
        "place": lambda: glint.place(d["tris"], d["h"], 64.0),
        "prepare": lambda: glint.prepare("exact", d["tris"]).detect(up),
        "Prepared.detect": lambda: d["prepared"].detect(d["h"]),
        "NormalIndex.build": lambda: glint.NormalIndex.build("safe", d["tris"], 16).query(up),
        "NormalIndex.query": lambda: d["index"].query(h),
        "NormalIndex.query_spot": lambda: d["index"].query_spot(h, 32.0),
        "halfway_at_centroids": lambda: glint.halfway_at_centroids(d["positions"], d["faces"], light, eye),
        "halfway rows": lambda: glint.halfway(d["positions"], up),
        "triangle_normals": lambda: glint.triangle_normals(d["positions"], d["faces"]),
        "Mesh.build": lambda: glint.Mesh.build(d["positions"], d["positions"], d["faces"]).cluster_order,
        "Mesh.place": lambda: d["mesh"].place(lights[0], at, 32.0),
        "Mesh.specular_masks": lambda: d["mesh"].specular_masks(lights, at, 32.0),
        "Mesh.specular_masks Threads.all": lambda: d["mesh"].specular_masks(lights, at, 8.0, threads="all"),
        # 64 lights: the cluster level alone is otherwise too short a call for
        # the main thread to win the GIL while it is released.
        "Mesh.cluster_masks": lambda: d["mesh"].cluster_masks(lights * 21 + lights[:1], at, 32.0),
    }


# Every call but the copied one: numpy may release the GIL itself while it
# copies, which would let the test pass for the wrong reason.
IN_PLACE = [name for name in calls({}) if name != "detect copied"]


@pytest.mark.parametrize("name", IN_PLACE)
def test_the_gil_is_released_during_the_call(data, name):
    """With a switch interval of 1000 s no thread is preempted: the main
    thread gets the GIL only when the worker gives it up, which, between
    `phase = "calling"` and `phase = "returned"`, happens only inside the
    calls, and only if the binding releases the GIL there. A woken main thread
    can still lose the race for the GIL to the worker's reacquiring it after a
    short call, so the worker repeats the call until the main thread has run,
    for up to 20 s: a fixed count of calls (200) could all fit in the main
    thread's 1 ms wait plus its wake-up on a loaded machine, and failed so.
    A binding that held the GIL would keep the main thread out for all 20 s
    (the switch interval never expires) and fail. No timing is asserted."""
    call = calls(data)[name]
    phase, seen = ["not started"], []

    def worker():
        phase[0] = "calling"
        deadline = time.monotonic() + 20.0
        while not seen and time.monotonic() < deadline:
            call()
        phase[0] = "returned"

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1000)
    try:
        thread = threading.Thread(target=worker)
        thread.start()
        while phase[0] == "not started":  # the worker has not run yet: let it
            threading.Event().wait(0.001)
        seen.append(phase[0])
    finally:
        sys.setswitchinterval(interval)
    thread.join()
    assert seen == ["calling"], f"{name}: the main thread ran only after the calls returned: the GIL was held"


def as_bytes(result):
    return np.ascontiguousarray(result).view(np.uint8).tobytes()


def test_threads_at_once_give_the_same_bytes(data):
    todo = calls(data)
    want = {name: as_bytes(call()) for name, call in todo.items()}
    errors, results = [], []
    start = threading.Barrier(6)
    stop_switching = threading.Event()

    def caller(order):
        start.wait()
        for _ in range(3):
            for name in order:
                results.append((name, as_bytes(todo[name]())))

    def switcher():
        # force_isa may race with running calls: each call runs on the path it
        # saw at its start, and every path writes the same bytes.
        start.wait()
        isas = glint.supported_isas()
        i = 0
        while not stop_switching.is_set():
            glint.force_isa(isas[i % len(isas)])
            i += 1
            stop_switching.wait(0.0005)

    names = list(todo)
    threads = [threading.Thread(target=caller, args=(names[k:] + names[:k],)) for k in range(5)]
    threads.append(threading.Thread(target=switcher))
    for t in threads:
        t.start()
    for t in threads[:5]:
        t.join()
    stop_switching.set()
    threads[5].join()
    assert len(results) == 5 * 3 * len(names)
    for name, got in results:
        if got != want[name]:
            errors.append(name)
    assert not errors, f"results differ under threads: {sorted(set(errors))}"


@pytest.mark.parametrize("call", ["triangle_normals", "halfway_at_centroids", "Mesh.build"])
def test_an_index_array_written_during_the_call_is_never_read_out_of_bounds(call):
    """Another thread writes the last index between 0 and 2^31 - 1 while the
    call runs with the GIL released. The C++ code checks every index and
    then reads them again: read in place, an index that passed the check was
    then read out of bounds (a segfault within a few calls). The binding now
    copies the indices with the GIL held, so each call sees one state: an
    answer, or the IndexError of the large index (docs/python.md §3, §5)."""
    v = 16
    pts = np.zeros((v, 3), np.float32)
    pts[:, 2] = 1
    t = 400_000 if call == "Mesh.build" else 2_000_000
    idx = np.zeros(3 * t, np.int32)
    run = {
        "triangle_normals": lambda: glint.triangle_normals(pts, idx),
        "halfway_at_centroids": lambda: glint.halfway_at_centroids(pts, idx, [0, 0, 5], [0, 5, 5]),
        "Mesh.build": lambda: glint.Mesh.build(pts, pts, idx),
    }[call]
    stop = threading.Event()

    def writer():
        while not stop.is_set():
            idx[-1] = 2**31 - 1
            idx[-1] = 0

    th = threading.Thread(target=writer, daemon=True)
    th.start()
    answers = errors = 0
    try:
        for _ in range(40):
            try:
                run()
                answers += 1
            except IndexError as e:
                assert "out of range" in str(e)
                errors += 1
    finally:
        stop.set()
        th.join()
    assert answers + errors == 40
