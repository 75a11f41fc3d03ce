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


def test_mesh_lights_on_the_bunny(tmp_path):
    """examples/python/mesh_lights.py: its masks are glint.Mesh's for the lights
    and eye it reports, its oracle finds lit pairs and glint keeps every one,
    and a wrongly cleared bit would be reported (its oracle can fail)."""
    source = env_path("GLINT_SOURCE_DIR")
    bunny = source / "tests/data/bunny.obj"
    out, masks_file = tmp_path / "lights.png", tmp_path / "masks.npy"
    result = subprocess.run(
        [sys.executable, str(source / "examples/python/mesh_lights.py"), str(bunny), "--out", str(out),
         "--lights", "8", "--shininess", "64", "--masks", str(masks_file), "--json"],
        capture_output=True, text=True, timeout=300, env={**os.environ, "MPLCONFIGDIR": str(tmp_path / "mpl")})
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    assert summary["triangles"] == 3674 and len(summary["lights"]) == 8
    assert summary["lit_pairs_dropped"] == 0 and summary["lit_pairs_sampled"] > 100
    assert 0.5 < summary["skipped_share"] < 1.0

    mesh_file = meshio.read(bunny)
    faces = mesh_file.cells_dict["triangle"]
    positions, normals = mesh_file.points, mesh_file.point_data["obj:vn"]
    mesh = glint.Mesh.build(positions, normals, faces)
    want = mesh.specular_masks(np.array(summary["lights"]), glint.Eye.at(summary["eye"]), 64.0)
    masks = np.load(masks_file)
    assert masks.dtype == np.uint64 and np.array_equal(masks, want)

    # The script's oracle, on its own: every pair it finds lit has its bit,
    # and clearing one such bit is what it reports.
    sys.path.insert(0, str(source / "examples/python"))
    try:
        import mesh_lights
    finally:
        sys.path.pop(0)
    f = np.float32
    lit = mesh_lights.lit_samples(positions.astype(f).astype(float), normals.astype(f).astype(float), faces,
                                  np.array(summary["lights"], dtype=f).astype(float),
                                  np.array(summary["eye"], dtype=f).astype(float), 64.0, 1 / 255)
    assert np.count_nonzero(lit) == summary["lit_pairs_sampled"]
    bits = (masks[:, None] >> np.arange(8, dtype=np.uint64)) & np.uint64(1) == 1
    assert not np.any(lit & ~bits)
    t, j = np.argwhere(lit)[0]
    broken = masks.copy()
    broken[t] &= ~np.uint64(1 << int(j))
    assert np.any(lit & ~((broken[:, None] >> np.arange(8, dtype=np.uint64)) & np.uint64(1) == 1))

    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = matplotlib.image.imread(out)[..., :3]
    drawn = np.any(image < 0.97, axis=2).mean()
    assert drawn > 0.04, f"only {drawn:.0%} of the figure is drawn"
    # The mesh itself, in the colour of "no specular term" (viridis at 0).
    none = np.all(np.abs(image - np.array([0.267, 0.005, 0.329])) < 0.03, axis=2).mean()
    assert none > 0.01, f"the zero-terms colour on {none:.2%} of the figure"
