"""Reading a mesh file for the Python examples: positions, vertex normals and
triangles as numpy arrays, through meshio."""
import sys

import meshio
import numpy as np


def load(path):
    """Positions (v, 3), vertex normals (v, 3), triangles (t, 3) of a mesh file."""
    mesh = meshio.read(path)
    faces = mesh.cells_dict.get("triangle")
    if faces is None or len(faces) == 0:
        sys.exit(f"{path}: no triangles (cells: {', '.join(mesh.cells_dict) or 'none'})")
    positions = np.asarray(mesh.points, dtype=np.float64)[:, :3]
    data = mesh.point_data
    if "obj:vn" in data:
        normals = np.asarray(data["obj:vn"], dtype=np.float64)
    elif all(k in data for k in ("nx", "ny", "nz")):
        normals = np.stack([data["nx"], data["ny"], data["nz"]], axis=1).astype(np.float64)
    else:
        print(f"{path}: no vertex normals; area-weighted ones from the faces", file=sys.stderr)
        p = positions[faces]
        face_normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])  # length = twice the area
        normals = np.zeros_like(positions)
        for corner in range(3):
            np.add.at(normals, faces[:, corner], face_normals)
    return positions, normals, faces
