"""The module against the C++ API, byte for byte, on every ISA of this build
and CPU, for every bound entry point, on random and adversarial inputs handed
over in every layout (read in place or copied).

The C++ side is glint_py_reference (reference.cpp), which builds its triangles
with TriangleNormals::push_back from the raw float32 corpus and writes each
call's bytes (or the exception it threw) to a file; these tests make the same
calls through the module and compare. Contract errors must come with the C++
message, as the Python exception the mapping names.
"""
import os
import subprocess

import meshio
import numpy as np
import pytest

import corpus as cp
import glint
from agreement import agreement_isas, same_bytes, same_error
from conftest import env_path

# Every ISA (under the sanitizers two: agreement.py). The corpus: 9,000 random triangles (and 536 adversarial ones), 5,000 under
# the sanitizers; either way more than one batch of run_batched() (4096) and
# a ragged tail.
ISAS = agreement_isas()
RANDOM_COUNT = 5000 if os.environ.get("GLINT_PY_SANITIZED") else 9000


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    """Writes the corpus, runs the C++ reference once per ISA, returns the inputs."""
    d = tmp_path_factory.mktemp("agreement")
    tris, hs, hv = cp.corpus(random_count=RANDOM_COUNT)
    assert len(tris) > 4096 and len(tris) % 4096 != 0
    tris.tofile(d / "normals.f32")
    hs.tofile(d / "h_uniform.f32")
    hv.tofile(d / "h_varying.f32")
    np.array(cp.SPOTS, dtype=np.float32).tofile(d / "spots.f32")
    np.array(cp.RESOLUTIONS, dtype=np.uint32).tofile(d / "resolutions.u32")
    mesh = meshio.read(env_path("GLINT_SOURCE_DIR") / "tests/data/bunny.obj")
    positions = mesh.points.astype(np.float32)
    vertex_normals = mesh.point_data["obj:vn"].astype(np.float32)
    faces = mesh.cells_dict["triangle"]
    positions.tofile(d / "positions.f32")
    vertex_normals.tofile(d / "vertex_normals.f32")
    faces.astype(np.uint32).tofile(d / "indices.u32")
    light_eye = np.array([3, 4, 5, -2, 1, 6], dtype=np.float32)
    light_eye.tofile(d / "light_eye.f32")
    rng = np.random.default_rng(7)
    pairs = rng.normal(size=(500, 6)).astype(np.float32)
    pairs[:3, :3] = [[0, 0, 0], [np.nan, 0, 1], [np.inf, 0, 0]]
    pairs[3, 3:] = -pairs[3, :3]                                   # light opposite the eye
    pairs[4] = [1e-40, 0, 0, 0, 3e38, 0]
    pairs.tofile(d / "halfway.f32")
    reference = env_path("GLINT_PY_REFERENCE")
    for isa in ISAS:
        subprocess.run([str(reference), isa, str(d)], check=True)
    return dict(dir=d, tris=tris, hs=hs, hv=hv, positions=positions, vertex_normals=vertex_normals,
                faces=faces, light=light_eye[:3], eye=light_eye[3:], pairs=pairs)


def out(case, isa, name):
    return case["dir"] / isa / name


@pytest.mark.parametrize("isa", ISAS)
def test_detect_every_layout(case, isa):
    glint.force_isa(isa)
    for method in glint.Method:
        for layout, normals, order in cp.layouts(case["tris"]):
            for j, h in enumerate(case["hs"]):
                same_bytes(glint.detect(method, normals, h), out(case, isa, f"detect.{method.name}.u{j}.u8"), order,
                           f"{isa} {method.name} {layout} h{j}")
        for layout, h, order in cp.layouts(case["hv"]):
            normals = case["tris"] if order is None else case["tris"][order]
            for layout_n, normals_arg in (("c_order", normals), ("fortran", np.asfortranarray(normals))):
                same_bytes(glint.detect(method.value, normals_arg, h), out(case, isa, f"detect.{method.name}.v.u8"),
                           order, f"{isa} {method.name} normals {layout_n}, per-triangle h {layout}")


@pytest.mark.parametrize("isa", ISAS)
def test_prepared(case, isa):
    glint.force_isa(isa)
    layouts = [entry for entry in cp.layouts(case["tris"]) if entry[0] in ("c_order", "fortran", "corners", "float64")]
    for method in glint.Method:
        info = [int(x) for x in out(case, isa, f"prepared.{method.name}.txt").read_text().split()]
        for layout, normals, _ in layouts:
            p = glint.prepare(method.name, normals)
            what = f"{isa} prepared {method.name} from {layout}"
            assert p.method is method and isinstance(p.method, glint.Method)
            assert [len(p), p.bytes_per_triangle, p.memory_bytes, p.cone_side_count, p.exact_side_count] == info, what
            for j, h in enumerate(case["hs"]):
                same_bytes(p.detect(h), out(case, isa, f"prepared.{method.name}.u{j}.u8"), None, f"{what} h{j}")
            for layout_h, h, order in cp.layouts(case["hv"]):
                if order is None:
                    same_bytes(p.detect(h), out(case, isa, f"prepared.{method.name}.v.u8"), None, f"{what} h {layout_h}")
        clone = glint.prepare(method, case["tris"]).clone()
        same_bytes(clone.detect(case["hs"][1]), out(case, isa, f"prepared.{method.name}.u1.u8"), None, "clone")


@pytest.mark.parametrize("isa", ISAS)
def test_place_and_spot_radius(case, isa):
    glint.force_isa(isa)
    layouts = [entry for entry in cp.layouts(case["tris"]) if entry[0] in ("c_order", "fortran", "reversed", "corners")]
    for k, (shininess, cutoff) in enumerate(cp.SPOTS):
        radius = out(case, isa, f"spot_radius.s{k}.f64")
        if radius.exists():
            assert np.float64(glint.spot_radius(shininess, cutoff)).tobytes() == radius.read_bytes()
        else:
            same_error(radius, lambda: glint.spot_radius(shininess, cutoff), f"spot {k}")
        for j, h in enumerate(case["hs"]):
            path = out(case, isa, f"place.u{j}.s{k}.u8")
            for layout, normals, order in layouts:
                what = f"{isa} place spot {k} h{j} {layout}"
                if path.exists():
                    codes = glint.place(normals, h, shininess, cutoff)
                    assert codes.dtype == np.uint8
                    same_bytes(codes, path, order, what)
                else:
                    same_error(path, lambda: glint.place(normals, h, shininess, cutoff), what)
        path = out(case, isa, f"place.v.s{k}.u8")
        for layout, h, order in cp.layouts(case["hv"]):
            normals = case["tris"] if order is None else case["tris"][order]
            if path.exists():
                same_bytes(glint.place(normals, h, shininess, cutoff=cutoff), path, order, f"{isa} place v {layout}")
            else:
                same_error(path, lambda: glint.place(normals, h, shininess, cutoff), f"{isa} place v {layout}")
    # The default cutoff is C++'s Spot{}.cutoff: spots 0 and 1 use 1/255.
    same_bytes(glint.place(case["tris"], case["hs"][1], 64.0), out(case, isa, "place.u1.s1.u8"))


@pytest.mark.parametrize("isa", ISAS)
def test_normal_index(case, isa):
    glint.force_isa(isa)
    for method in glint.Method:
        for r in cp.RESOLUTIONS:
            base = f"index.{method.name}.r{r}"
            info = out(case, isa, base + ".txt")
            if not info.exists():
                same_error(info, lambda: glint.NormalIndex.build(method, case["tris"], r), base)
                continue
            for layout, normals in (("c_order", case["tris"]), ("fortran", np.asfortranarray(case["tris"]))):
                index = glint.NormalIndex.build(method, normals, resolution=r)
                what = f"{isa} {base} from {layout}"
                assert index.method is method
                assert [len(index), index.memory_bytes, index.resolution, index.filed_entries, index.overflow_count,
                        index.largest_cell] == [int(x) for x in info.read_text().split()], what
                for j, h in enumerate(case["hs"]):
                    hits = index.query(h)
                    assert hits.dtype == np.uint32
                    same_bytes(hits, out(case, isa, f"{base}.q{j}.u32"), None, f"{what} h{j}")
                    for k, (shininess, cutoff) in enumerate(cp.SPOTS):
                        path = out(case, isa, f"{base}.s{k}.q{j}.u32")
                        if path.exists():
                            same_bytes(index.query_spot(h, shininess, cutoff), path, None, f"{what} h{j} spot {k}")
                        else:
                            same_error(path, lambda: index.query_spot(h, shininess, cutoff), f"{what} spot {k}")


@pytest.mark.parametrize("isa", ISAS)
def test_mesh_entry_points(case, isa):
    glint.force_isa(isa)
    faces = case["faces"]
    raw = np.zeros(faces.size * 4 + 1, dtype=np.uint8)
    unaligned = np.frombuffer(raw.data, dtype=np.uint32, count=faces.size, offset=1)
    unaligned[...] = faces.reshape(-1)
    index_forms = [("int64 (t, 3)", faces.astype(np.int64)), ("uint32 flat", faces.astype(np.uint32).reshape(-1)),
                   ("int32 fortran", np.asfortranarray(faces.astype(np.int32))), ("list", faces.tolist()),
                   ("uint32 unaligned", unaligned)]
    light = {name: arg for name, arg, order in cp.layouts(case["light"]) if order is None}  # one vector, each layout
    for layout, positions, _ in cp.layouts(case["positions"]):
        if layout == "reversed":
            continue  # would renumber the vertices
        for (form, indices), light_form in zip(index_forms * 2, list(light) * 2):
            h = glint.halfway_at_centroids(positions, indices, light[light_form], tuple(case["eye"]))
            assert h.shape == (len(faces), 3) and h.strides[0] == 4
            same_bytes(h, out(case, isa, "halfway_at_centroids.f32"), None, f"halfway_at_centroids {layout} {form}")
    for layout, vertex_normals, _ in cp.layouts(case["vertex_normals"]):
        if layout == "reversed":
            continue
        normals = glint.triangle_normals(vertex_normals, index_forms[0][1])
        assert normals.shape == (len(faces), 3, 3) and normals.strides[0] == 4
        same_bytes(normals, out(case, isa, "triangle_normals.f32"), None, f"triangle_normals {layout}")
    pairs = case["pairs"]
    same_bytes(glint.halfway(pairs[:, :3], pairs[:, 3:]), out(case, isa, "halfway.f32"), None, "halfway rows")
    want = np.fromfile(out(case, isa, "halfway.f32"), dtype=np.float32).reshape(-1, 3)
    for i in range(8):
        assert glint.halfway(pairs[i, :3], pairs[i, 3:]).tobytes() == want[i].tobytes()
        assert glint.halfway(pairs[i:i + 1, :3], pairs[i, 3:])[0].tobytes() == want[i].tobytes()


def test_mesh_errors_carry_the_cpp_message(tmp_path):
    """Out-of-range and malformed indices: the C++ exception's type and text."""
    reference = env_path("GLINT_PY_REFERENCE")
    positions = np.eye(3, dtype=np.float32)
    for name, indices in (("out_of_range", np.array([0, 1, 2, 2, 1, 3], dtype=np.uint32)),
                          ("not_triangles", np.array([0, 1, 2, 2], dtype=np.uint32))):
        d = tmp_path / name
        d.mkdir()
        for file, array in (("normals.f32", np.zeros(0, np.float32)), ("positions.f32", positions),
                            ("vertex_normals.f32", positions), ("indices.u32", indices),
                            ("light_eye.f32", np.array([3, 4, 5, -2, 1, 6], dtype=np.float32))):
            array.tofile(d / file)
        subprocess.run([str(reference), "scalar", str(d)], check=True)
        same_error(d / "scalar/halfway_at_centroids.f32",
                   lambda: glint.halfway_at_centroids(positions, indices, [3, 4, 5], [-2, 1, 6]), name)
        same_error(d / "scalar/triangle_normals.f32", lambda: glint.triangle_normals(positions, indices), name)


def test_same_isas_and_version_as_cpp():
    reference = str(env_path("GLINT_PY_REFERENCE"))
    isas = subprocess.run([reference, "--isas"], check=True, capture_output=True, text=True).stdout.split()
    assert isas == [isa.name for isa in glint.supported_isas()]
    version = subprocess.run([reference, "--version"], check=True, capture_output=True, text=True).stdout.strip()
    assert glint.__version__ == version
