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

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

import glint  # noqa: E402
from mesh_file import load  # noqa: E402  (examples/python/mesh_file.py, next to this script)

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

    figure = plt.figure(figsize=(6.4, 6.4), dpi=100)
    axes = figure.add_subplot(projection="3d")
    # Edges in the face colour hide the antialiasing seams between triangles.
    axes.add_collection3d(Poly3DCollection(corners, facecolors=colours, edgecolors=colours, linewidths=0.3))
    lo, hi = positions.min(axis=0), positions.max(axis=0)
    middle, half = (lo + hi) / 2, (hi - lo).max() / 2
    axes.set_xlim(middle[0] - half, middle[0] + half)
    axes.set_ylim(middle[1] - half, middle[1] + half)
    axes.set_zlim(middle[2] - half, middle[2] + half)
    eye = args.eye / np.linalg.norm(args.eye)
    # vertical_axis="y": elevation from the y axis' plane, azimuth around y.
    axes.view_init(elev=np.degrees(np.arcsin(np.clip(eye[1], -1, 1))), azim=np.degrees(np.arctan2(eye[0], eye[2])),
                   vertical_axis="y")
    axes.set_box_aspect((1, 1, 1), zoom=1.35)
    axes.set_axis_off()
    figure.legend(handles=[Patch(color=COLOURS[p], label=f"{p.name}: {counts[p.name]}") for p in glint.Placement],
                  loc="lower center", ncol=3, fontsize=8, frameon=False)
    axes.set_title(f"{pathlib.Path(args.mesh).name}: {len(faces)} triangles, shininess {args.shininess:g}, "
                   f"skipped {counts['outside'] / len(faces):.0%}", fontsize=9)
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out)
    if args.codes:
        np.save(args.codes, codes)
    summary = {"mesh": str(args.mesh), "triangles": len(faces), "h": [float(v) for v in h], "counts": counts,
               "isa": glint.active_isa().name, "out": str(out)}
    print(json.dumps(summary) if args.json else
          f"{out}: {len(faces)} triangles, " + ", ".join(f"{k} {v}" for k, v in counts.items()))


if __name__ == "__main__":
    main()
