"""The glint::Mesh part of docs/performance.md (bench/report.py calls it):
issue 16's targets with their verdicts, and the tables behind them, from the
mesh/* benchmarks of bench/bench_mesh.cpp."""

SIZES = [245760, 983040, 7864320]
LIGHTS = [1, 8, 32, 64]


def _ms(b):
    """CPU milliseconds of one iteration (single-threaded benchmarks), or the
    wall-clock time for the threaded ones (named .../real_time)."""
    if not b:
        return None
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
    return (b["real_time"] if b["name"].endswith("real_time") else b["cpu_time"]) * scale


def _fmt(x, unit="ms"):
    return "–" if x is None else (f"{x:.3f} {unit}" if x < 10 else f"{x:.1f} {unit}")


def mesh_section(md, rows, isas, verdict_cell):
    get = rows.get
    simd = [i for i in isas if i != "scalar"]
    md.append("## `glint::Mesh`: clustered, local and many lights (issue 16)\n")
    md.append("The default scene (245,760 triangles) and its tessellations (983,040; 7,864,320 = twice level 8, "
              "the copy moved aside), the render tool's point light and local eye, shininess 64 "
              "(`bench/bench_mesh.cpp`). `flat` is the pipeline `glint render` used before `glint::Mesh` "
              "(`bench/flat_culling.cpp`: h per centroid, a double-precision turn bound per triangle, 21 regrouped "
              "`place()` calls). Lights beyond the first are placed at random around the scene, 1.5 to 6 radii "
              "away. Times are CPU time of one call (wall-clock time for the threaded rows).\n")

    md.append("| target | measured | verdict |")
    md.append("|---|---|---|")
    for isa, need in (("avx512", 20), ("avx2", 10)):
        for n in SIZES:
            flat, mesh = _ms(get(f"mesh/flat/{isa}/{n}")), _ms(get(f"mesh/place/{isa}/{n}"))
            if flat and mesh:
                md.append(f"| `Mesh::place` ≥ {need}× the flat path, {n:,} triangles, {isa} | {flat / mesh:.0f}× "
                          f"({mesh:.2f} vs {flat:.0f} ms) | {verdict_cell(flat / mesh >= need)} |")
    for isa in simd:
        one, eight = _ms(get(f"mesh/masks/1/{isa}/245760")), _ms(get(f"mesh/masks/8/{isa}/245760"))
        if one and eight:
            md.append(f"| `specular_masks`, 8 lights ≤ 4× 1 light, default scene, {isa} | {eight / one:.1f}× "
                      f"({eight:.2f} vs {one:.3f} ms) | {verdict_cell(eight / one <= 4)} |")
    md.append("")
    md.append("Why 8 lights cost more than 4× one light: the work is output-sensitive. A call costs a fixed part "
              "(zeroing the output, the cluster pass, writing the kept bits back in the caller's order) and, per "
              "light, the triangle blocks of the clusters its cones leave open; 8 lights spread around the scene "
              "light 8 different regions and leave about 8 times as many blocks open (the `decided` column), each "
              "costing the same. What the blocks share across lights (their normals, cone caps and the eye's "
              "direction) is already computed once per block.\n")

    md.append("### `specular_masks`: time per call, triangle·lights per second, share of (cluster, light) pairs "
              "the cones decide, share of (triangle, light) bits set\n")
    md.append("| triangles | ISA | " + " | ".join(f"{l} light{'s' if l > 1 else ''}" for l in LIGHTS) + " |")
    md.append("|---|---|" + "---|" * len(LIGHTS))
    for n in SIZES:
        for isa in simd:
            cells = []
            for l in LIGHTS:
                b = get(f"mesh/masks/{l}/{isa}/{n}")
                if not b:
                    cells.append("–")
                    continue
                ms = _ms(b)
                cells.append(f"{_fmt(ms)}; {n * l / (ms * 1e-3) / 1e9:.2f} G/s; decided {b['pairs_decided']:.1%}; "
                             f"kept {b['kept']:.1%}")
            md.append(f"| {n:,} | {isa} | " + " | ".join(cells) + " |")
    md.append("")

    md.append("### `Mesh::place` against the flat path, one light\n")
    md.append("| triangles | ISA | flat | `Mesh::place` | speed-up | triangles kept |")
    md.append("|---|---|---|---|---|---|")
    for n in SIZES:
        for isa in isas:
            flat, b = _ms(get(f"mesh/flat/{isa}/{n}")), get(f"mesh/place/{isa}/{n}")
            mesh = _ms(b)
            if not b:
                continue
            md.append(f"| {n:,} | {isa} | {_fmt(flat)} | {_fmt(mesh)} | "
                      f"{f'{flat / mesh:.0f}×' if flat else '–'} | {b['kept']:.1%} |")
    md.append("")

    md.append("### Threads (`Threads::all` capped at 1 and 2 worker threads, widest ISA, wall-clock time)\n")
    md.append("| triangles | call | 1 thread | 2 threads | 2 ÷ 1 |")
    md.append("|---|---|---|---|---|")
    for n in SIZES:
        for call in ("place", "masks8", "build"):
            t1 = _ms(get(f"mesh/threads/1/{call}/{n}/real_time"))
            t2 = _ms(get(f"mesh/threads/2/{call}/{n}/real_time"))
            label = {"place": "place", "masks8": "specular_masks, 8 lights", "build": "`Mesh::build`"}[call]
            md.append(f"| {n:,} | {label} | {_fmt(t1)} | "
                      f"{_fmt(t2)} | {f'{t1 / t2:.2f}×' if t1 and t2 else '–'} |")
    md.append("")

    md.append("### `Mesh::build` and memory\n")
    md.append("On the calling thread (`Threads::all` on two threads: the table above; docs/mesh.md §2, "
              "\"Pieces\").\n")
    md.append("| triangles | build | per triangle | clusters | bytes per triangle |")
    md.append("|---|---|---|---|---|")
    for n in SIZES:
        b = get(f"mesh/build/{n}")
        if b:
            ms = _ms(b)
            md.append(f"| {n:,} | {_fmt(ms)} | {ms * 1e6 / n:.0f} ns | {b['clusters']:,.0f} | "
                      f"{b['bytes_per_triangle']:.1f} |")
    md.append("")
