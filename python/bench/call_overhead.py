#!/usr/bin/python3
"""The cost of calling glint from Python: each case timed through the module
(timeit) and through the C++ API (glint_py_bench_cpp, Google Benchmark) on the
same triangles, in alternating rounds, medians reported.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/call_overhead.py \\
        --cpp build/python/bench/glint_py_bench_cpp

The triangles are like bench/corpus.hpp's "mesh" corpus: angular radius 0.5 to
5 degrees, centres in a 6.8-degree cap around h = (0.3, 0.5, 0.8), so that
about 1% hold h. The Python calls allocate their output arrays (the C++ ones
reuse theirs): that is part of what a Python caller pays.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import timeit

import numpy as np

import glint

H = np.array([0.3, 0.5, 0.8], dtype=np.float32)


def mesh_like(n, seed=1):
    rng = np.random.default_rng(seed)
    h = H / np.linalg.norm(H)

    def around(centres, angles):
        helper = np.where(np.abs(centres[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
        t = np.cross(centres, helper)
        t /= np.linalg.norm(t, axis=1, keepdims=True)
        u = np.cross(centres, t)
        az = rng.uniform(0, 2 * np.pi, size=(len(centres), 1))
        a = angles[:, None]
        return np.cos(a) * centres + np.sin(a) * (np.cos(az) * t + np.sin(az) * u)

    deg = np.pi / 180
    centres = around(np.tile(h, (n, 1)), 6.8 * deg * np.sqrt(rng.uniform(size=n)))
    radius = 0.5 * deg * 10 ** rng.uniform(size=n)
    return np.stack([around(centres, radius) for _ in range(3)], axis=1).astype(np.float32)


def cases(tris):
    soa = np.asfortranarray(tris)
    aos = np.ascontiguousarray(tris)
    per_triangle = np.asfortranarray(np.tile(H, (len(tris), 1)))
    prepared = glint.prepare("safe", soa)
    index = glint.NormalIndex.build("safe", soa)
    # name: (Python call, the C++ benchmark it is compared with)
    return {
        "detect safe, uniform h (SoA, in place)": (lambda: glint.detect("safe", soa, H), "detect_safe_uniform"),
        "detect safe, uniform h (AoS, in batches)": (lambda: glint.detect("safe", aos, H), "detect_safe_uniform"),
        "detect exact, per-triangle h (in place)": (lambda: glint.detect("exact", soa, per_triangle),
                                                    "detect_exact_per_triangle"),
        "Prepared.detect safe, uniform h": (lambda: prepared.detect(H), "prepared_safe_uniform"),
        "place, uniform h, shininess 64": (lambda: glint.place(soa, H, 64.0), "place_uniform"),
        "NormalIndex.query safe": (lambda: index.query(H), "index_query_safe"),
    }


def cpp_times(binary, directory, repetitions, min_time):
    result = subprocess.run([binary, str(directory), f"--benchmark_repetitions={repetitions}",
                             "--benchmark_enable_random_interleaving=true", f"--benchmark_min_time={min_time}",
                             "--benchmark_format=json"], check=True, capture_output=True, text=True)
    times = {}
    for b in json.loads(result.stdout)["benchmarks"]:
        if b.get("run_type", "iteration") == "iteration":
            scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
            times.setdefault(b["run_name"].split("/")[1], []).append(b["real_time"] * scale)
    return times


def python_times(todo, repetitions, min_time, rng):
    times = {}
    names = list(todo)
    for _ in range(repetitions):
        rng.shuffle(names)  # interleaved, like the C++ side
        for name in names:
            timer = timeit.Timer(todo[name][0])
            number, _ = timer.autorange()
            number = max(1, int(number * min_time / 0.2))
            times.setdefault(name, []).append(timer.timeit(number) / number)
    return times


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cpp", required=True, help="the glint_py_bench_cpp binary")
    parser.add_argument("--sizes", default="16,1024,1048576", help="triangle counts (16: the fixed cost alone)")
    parser.add_argument("--rounds", type=int, default=6, help="alternations of the C++ and the Python runs")
    parser.add_argument("--repetitions", type=int, default=3, help="repetitions per round and side")
    parser.add_argument("--min-time", type=float, default=0.2, help="seconds per repetition")
    parser.add_argument("--smoke", action="store_true", help="1024 triangles, one short round: does it run")
    args = parser.parse_args()
    if args.smoke:
        args.sizes, args.rounds, args.repetitions, args.min_time = "1024", 1, 1, 0.01
    rng = np.random.default_rng(0)
    print(f"glint {glint.__version__}, ISA {glint.active_isa().name}, {args.rounds} rounds x {args.repetitions} "
          f"repetitions per side; medians (and the overhead between the two sides' fastest repetitions)")
    print(f"{'case':44} {'triangles':>9} {'C++ us':>10} {'Python us':>10} {'overhead us':>12} {'Python/C++':>10} "
          f"{'(fastest) us':>12}")
    for n in (int(s) for s in args.sizes.split(",")):
        tris = mesh_like(n)
        todo = cases(tris)
        cpp, py = {}, {}
        with tempfile.TemporaryDirectory() as directory:
            tris.tofile(pathlib.Path(directory) / "normals.f32")
            np.tile(H, (n, 1)).tofile(pathlib.Path(directory) / "h.f32")
            for _ in range(args.rounds):
                for k, v in cpp_times(args.cpp, directory, args.repetitions, args.min_time).items():
                    cpp.setdefault(k, []).extend(v)
                for k, v in python_times(todo, args.repetitions, args.min_time, rng).items():
                    py.setdefault(k, []).extend(v)
        for name, (_, cpp_name) in todo.items():
            c, p = statistics.median(cpp[cpp_name]) * 1e6, statistics.median(py[name]) * 1e6
            fastest = (min(py[name]) - min(cpp[cpp_name])) * 1e6
            print(f"{name:44} {n:9d} {c:10.2f} {p:10.2f} {p - c:12.2f} {p / c:10.3f} {fastest:12.2f}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
