#!/usr/bin/python3
"""Build a glint.Mesh from a mesh file, ask it which of several nearby point
lights can put a highlight on each triangle, check the answer against a
sampled numpy oracle, and save a figure of the mesh coloured by how many
specular terms a renderer would still evaluate per triangle.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/mesh_lights.py \\
        tests/data/bunny.obj --lights 8 --out out/bunny_lights.png

The lights and the eye are points near the mesh (docs/mesh.md §1), so the
halfway vector turns across every triangle; Mesh.specular_masks bounds that
turn per cluster and per triangle. Bit j of a triangle's mask is 0 only when
light j's spot {N : (N.h)^shininess >= cutoff} reaches no point of it, for
any blend of its vertex normals: the renderer may skip light j's specular
term there and changes no pixel by more than cutoff times that light's
intensity times k_s (docs/render.md §3 picks the cutoff from that).

The oracle here is independent of glint and much weaker than the guarantee:
at each corner (normal = the vertex normal) and at the centroid (normal = the
normalized sum of the three), it evaluates (N.h)^shininess with h formed at
that point, in double. A lit sample under a 0 bit would be a bug in glint;
the script then exits with status 1.
"""
import argparse
import json
import pathlib
import time

import numpy as np

import glint
import mesh_figure  # examples/python/mesh_figure.py and mesh_file.py, next to this script
from mesh_file import load
from mesh_figure import plt


def ring_of_lights(count, centre, radius):
    """`count` point lights on a golden-angle spiral around the mesh, from
    0.6 to 2.5 bounding radii from its centre: some nearly touching it (where
    h turns the most), some far."""
    k = np.arange(count) + 0.5
    up = 1 - 2 * k / count  # even in height
    around = np.pi * (3 - np.sqrt(5)) * k
    directions = np.stack([np.sqrt(1 - up**2) * np.cos(around), up, np.sqrt(1 - up**2) * np.sin(around)], axis=1)
    distances = radius * np.geomspace(0.6, 2.5, count) if count > 1 else np.array([1.5 * radius])
    return centre + directions * distances[:, None]


def halfway(lights, eye, points):
    """h (points, lights, 3) at each point, in double."""
    to_light = lights[None, :, :] - points[:, None, :]
    to_eye = (eye - points)[:, None, :]
    w = to_light / np.linalg.norm(to_light, axis=2, keepdims=True) + to_eye / np.linalg.norm(to_eye, axis=2,
                                                                                             keepdims=True)
    return w / np.maximum(np.linalg.norm(w, axis=2, keepdims=True), 1e-300)


def lit_samples(positions, normals, faces, lights, eye, shininess, cutoff):
    """(t, lights) bool: some corner or the centroid of the triangle is lit,
    with that point's normal as described in the module's docstring."""
    unit = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    lit = np.zeros((len(faces), len(lights)), dtype=bool)
    corners = [(positions[faces[:, k]], unit[faces[:, k]]) for k in range(3)]
    blend = unit[faces].sum(axis=1)
    centroid = (positions[faces].mean(axis=1), blend / np.maximum(np.linalg.norm(blend, axis=1, keepdims=True), 1e-300))
    for points, n in corners + [centroid]:
        cosine = np.einsum("tk,tlk->tl", n, halfway(lights, eye, points))
        lit |= (cosine > 0) & (np.power(np.clip(cosine, 0, 1), shininess) >= cutoff)
    return lit


def popcount(masks):
    return np.unpackbits(masks.view(np.uint8).reshape(len(masks), 8), axis=1).sum(axis=1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("mesh", nargs="?", default=pathlib.Path(__file__).parents[2] / "tests/data/bunny.obj")
    parser.add_argument("--out", default="out/mesh_lights.png", help="the figure (PNG, SVG, PDF: by extension)")
    parser.add_argument("--lights", type=int, default=8, help=f"point lights, 1 to {glint.max_lights}")
    parser.add_argument("--shininess", type=float, default=64.0)
    parser.add_argument("--cutoff", type=float, default=1 / 255)
    parser.add_argument("--masks", help="also save the per-triangle light masks (.npy, uint64)")
    parser.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    args = parser.parse_args()
    if not 1 <= args.lights <= glint.max_lights:
        parser.error(f"--lights must be 1 to {glint.max_lights}")

    positions, vertex_normals, faces = load(args.mesh)
    lo, hi = positions.min(axis=0), positions.max(axis=0)
    centre = (lo + hi) / 2
    radius = np.linalg.norm(hi - lo) / 2
    lights = ring_of_lights(args.lights, centre, radius)
    eye = centre + 2.5 * radius * np.array([0.0, 0.3, 1.0]) / np.linalg.norm([0.0, 0.3, 1.0])

    started = time.perf_counter()
    mesh = glint.Mesh.build(positions, vertex_normals, faces)  # float32 copies; clusters by meshoptimizer
    build_seconds = time.perf_counter() - started
    query = dict(eye=glint.Eye.at(eye), shininess=args.shininess, cutoff=args.cutoff, threads=glint.Threads.all)
    masks = mesh.specular_masks(lights, **query)  # (t,) uint64, bit j for lights[j]
    seconds = []
    for _ in range(5):  # the best of five: the machine may be busy
        started = time.perf_counter()
        mesh.specular_masks(lights, **query)
        seconds.append(time.perf_counter() - started)

    # The oracle sees the float32 inputs glint saw.
    f32 = np.float32
    lit = lit_samples(positions.astype(f32).astype(float), vertex_normals.astype(f32).astype(float), faces,
                      lights.astype(f32).astype(float), eye.astype(f32).astype(float), args.shininess, args.cutoff)
    kept = (masks[:, None] >> np.arange(args.lights, dtype=np.uint64)[None, :]) & np.uint64(1) == 1
    dropped_lit = int(np.count_nonzero(lit & ~kept))
    terms = popcount(masks)

    span = 1.05 * radius  # the mesh fills the frame; the lights in it are drawn
    colours = plt.get_cmap("viridis")(terms / args.lights)
    figure, axes = mesh_figure.draw(positions[faces], colours, centre, span, eye - centre, zoom=1.2)
    near = np.all(np.abs(lights - centre) <= span, axis=1)
    axes.scatter(*lights[near].T, color="orange", edgecolors="black", s=40, depthshade=False)
    mappable = plt.cm.ScalarMappable(cmap="viridis", norm=plt.Normalize(0, args.lights))
    figure.colorbar(mappable, ax=axes, shrink=0.6, label="specular terms evaluated per triangle")
    skipped = 1 - terms.sum() / (len(faces) * args.lights)
    axes.set_title(f"{pathlib.Path(args.mesh).name}: {len(faces)} triangles, {args.lights} point lights "
                   f"({np.count_nonzero(near)} in the frame, orange), "
                   f"shininess {args.shininess:g}\nspecular terms skipped: {skipped:.0%}", fontsize=9)
    out = pathlib.Path(args.out)
    mesh_figure.save(figure, out)
    if args.masks:
        np.save(args.masks, masks)

    summary = {
        "mesh": str(args.mesh), "triangles": len(faces), "clusters": mesh.cluster_count, "lights": lights.tolist(),
        "eye": eye.tolist(), "shininess": args.shininess, "cutoff": args.cutoff,
        "skipped_share": float(skipped), "lit_pairs_sampled": int(np.count_nonzero(lit)),
        "lit_pairs_dropped": dropped_lit, "build_seconds": build_seconds, "query_seconds_best": min(seconds),
        "isa": glint.active_isa().name, "out": str(out),
    }
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"{out}: {len(faces)} triangles in {mesh.cluster_count} clusters, {args.lights} lights: "
              f"{skipped:.0%} of the specular terms skipped, specular_masks {min(seconds) * 1e3:.2f} ms "
              f"(build {build_seconds * 1e3:.1f} ms, {glint.active_isa().name}); "
              f"oracle: {summary['lit_pairs_sampled']} lit (triangle, light) pairs, {dropped_lit} dropped")
    if dropped_lit:
        raise SystemExit(f"glint dropped {dropped_lit} (triangle, light) pairs the oracle finds lit")


if __name__ == "__main__":
    main()
