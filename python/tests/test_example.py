"""examples/python/placement_figure.py on the bunny, as a user runs it: its
placement codes are those of glint.place on the mesh (normals gathered here
by numpy, not by glint.triangle_normals), its counts match, and the figure is
a PNG with the mesh drawn in the placement colours."""
import json
import os
import subprocess
import sys

import matplotlib.image
import meshio
import numpy as np

import glint
from conftest import env_path


def test_placement_figure_on_the_bunny(tmp_path):
    source = env_path("GLINT_SOURCE_DIR")
    bunny = source / "tests/data/bunny.obj"
    out, codes_file = tmp_path / "bunny.png", tmp_path / "codes.npy"
    result = subprocess.run(
        [sys.executable, str(source / "examples/python/placement_figure.py"), str(bunny), "--out", str(out),
         "--light", "0.4,1,0.7", "--eye", "0,0.3,1", "--shininess", "32", "--codes", str(codes_file), "--json"],
        capture_output=True, text=True, timeout=300, env={**os.environ, "MPLCONFIGDIR": str(tmp_path / "mpl")})
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)

    mesh = meshio.read(bunny)
    faces = mesh.cells_dict["triangle"]
    normals = mesh.point_data["obj:vn"].astype(np.float32)[faces]
    h = glint.halfway([0.4, 1, 0.7], [0, 0.3, 1])
    want = glint.place(normals, h, 32.0)
    codes = np.load(codes_file)
    assert np.array_equal(codes, want)
    assert summary["triangles"] == len(faces) == 3674
    assert summary["counts"] == {p.name: int(np.count_nonzero(want == p)) for p in glint.Placement}
    assert summary["counts"]["outside"] < len(faces) and summary["counts"]["covering"] > 0

    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = matplotlib.image.imread(out)[..., :3]
    assert image.shape[:2] == (640, 640)
    drawn = np.any(image < 0.97, axis=2).mean()
    assert drawn > 0.15, f"only {drawn:.0%} of the figure is drawn"
    # The spot's colours cover whole regions of the mesh, not only the legend swatches.
    spot = np.all(np.abs(image - np.array([1.0, 0.95, 0.2])) < 0.02, axis=2).mean()
    assert spot > 0.01, f"covering colour on {spot:.2%} of the figure"
