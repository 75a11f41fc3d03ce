#!/usr/bin/python3
"""Load a mesh with meshio, classify its triangles with glint for a distant
light and a distant eye, and save a matplotlib figure of the mesh coloured by
where the light spot falls (glint.Placement).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/placement_figure.py \\
        tests/data/bunny.obj --out out/bunny_placement.png

The light and the eye are directions (the paper's setting: both far away), so
one halfway vector h serves every triangle and `outside` means what glint.hpp
says: no point of the spot {N : (N.h)^shininess >= cutoff} lies on the
triangle, so its specular term can be skipped. Vertex normals come from the
file (OBJ `vn`, PLY nx/ny/nz) or, when it has none, are area-weighted from the
faces.
"""
import argparse
import json
import pathlib

import numpy as np
from matplotlib.patches import Patch

import glint
import mesh_figure  # examples/python/mesh_figure.py and mesh_file.py, next to this script
from mesh_file import load

COLOURS = {  # by glint.Placement
    glint.Placement.outside: (0.62, 0.64, 0.68),
    glint.Placement.outside_crossing: (0.25, 0.55, 0.95),
    glint.Placement.inside: (1.00, 0.60, 0.00),
    glint.Placement.inside_crossing: (0.90, 0.10, 0.10),
    glint.Placement.covering: (1.00, 0.95, 0.20),
}


def vector(text):
    values = [float(v) for v in text.split(",")]
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"expected X,Y,Z, got {text!r}")
    return np.array(values)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("mesh", nargs="?", default=pathlib.Path(__file__).parents[2] / "tests/data/bunny.obj")
    parser.add_argument("--out", default="out/placement.png", help="the figure (PNG, SVG, PDF: by extension)")
    parser.add_argument("--light", type=vector, default=vector("0.4,1,0.7"), help="direction to the light")
    parser.add_argument("--eye", type=vector, default=vector("0,0.3,1"), help="direction to the eye")
    parser.add_argument("--shininess", type=float, default=32.0)
    parser.add_argument("--cutoff", type=float, default=1 / 255)
    parser.add_argument("--codes", help="also save the placement codes (.npy)")
    parser.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    args = parser.parse_args()

    positions, vertex_normals, faces = load(args.mesh)
    h = glint.halfway(args.light, args.eye)
    normals = glint.triangle_normals(vertex_normals, faces)  # glint's layout: read in place by place()
    codes = glint.place(normals, h, args.shininess, args.cutoff)
    counts = {p.name: int(np.count_nonzero(codes == p)) for p in glint.Placement}

    # The mesh seen from the eye's direction (y up, as scanned meshes
    # usually are), painter-sorted by matplotlib; the skipped triangles
    # lightly shaded so the shape reads.
    corners = positions[faces]
    face_normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    face_normals /= np.maximum(np.linalg.norm(face_normals, axis=1, keepdims=True), 1e-30)
    lambert = np.clip(face_normals @ (args.light / np.linalg.norm(args.light)), 0, 1)
    colours = np.array([COLOURS[glint.Placement(c)] for c in codes])
    outside = codes == glint.Placement.outside
    colours[outside] *= (0.55 + 0.45 * lambert[outside])[:, None]

    lo, hi = positions.min(axis=0), positions.max(axis=0)
    figure, axes = mesh_figure.draw(corners, colours, (lo + hi) / 2, (hi - lo).max() / 2, args.eye, zoom=1.35)
    figure.legend(handles=[Patch(color=COLOURS[p], label=f"{p.name}: {counts[p.name]}") for p in glint.Placement],
                  loc="lower center", ncol=3, fontsize=8, frameon=False)
    axes.set_title(f"{pathlib.Path(args.mesh).name}: {len(faces)} triangles, shininess {args.shininess:g}, "
                   f"skipped {counts['outside'] / len(faces):.0%}", fontsize=9)
    out = pathlib.Path(args.out)
    mesh_figure.save(figure, out)
    if args.codes:
        np.save(args.codes, codes)
    summary = {"mesh": str(args.mesh), "triangles": len(faces), "h": [float(v) for v in h], "counts": counts,
               "isa": glint.active_isa().name, "out": str(out)}
    print(json.dumps(summary) if args.json else
          f"{out}: {len(faces)} triangles, " + ", ".join(f"{k} {v}" for k, v in counts.items()))


if __name__ == "__main__":
    main()
