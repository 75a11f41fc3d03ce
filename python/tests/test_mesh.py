"""glint.Mesh against the C++ glint::Mesh, byte for byte, on every ISA of this
build and CPU: build (size, memory, clusters, cluster order; Threads both ways), place,
specular_masks and cluster_masks, for the bunny, a height field, a triangle
soup with hostile vertices, a mesh smaller than one block and an empty one;
64 lights of every kind (and a 65th, refused), eyes local, distant, hostile
and refused, one spot or one per light, Threads both ways, arrays in several
layouts.

The C++ side is glint_py_reference (reference_mesh.cpp): it builds each mesh
with Mesh::build from the raw float32 files and writes every query's bytes,
or the exception it threw (whose message Python must carry).
"""
import subprocess

import meshio
import numpy as np
import pytest

import corpus as cp
import glint
from agreement import agreement_isas, same_bytes, same_error
from conftest import env_path

ISAS = agreement_isas()
MESHES = ["bunny", "grid", "soup", "tiny", "empty"]
THREADS = [glint.Threads.calling, glint.Threads.all]


def mesh_inputs(name, rng):
    if name == "bunny":
        m = meshio.read(env_path("GLINT_SOURCE_DIR") / "tests/data/bunny.obj")
        return (m.points.astype(np.float32), m.point_data["obj:vn"].astype(np.float32),
                m.cells_dict["triangle"].astype(np.uint32))
    if name == "grid":
        return cp.grid_mesh(rng)
    if name == "soup":
        return cp.soup_mesh(rng)
    if name == "tiny":
        return cp.grid_mesh(rng, side=3)
    return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint32)


@pytest.fixture(scope="module")
def meshes(tmp_path_factory):
    """Writes each mesh's inputs, runs the C++ reference once per ISA."""
    rng = np.random.default_rng(16)
    out = {}
    for name in MESHES:
        d = tmp_path_factory.mktemp(name)
        positions, normals, faces = mesh_inputs(name, rng)
        anchor = positions if len(positions) else np.zeros((1, 3), np.float32)
        case = dict(dir=d, positions=positions, normals=normals, faces=faces,
                    lights=cp.mesh_lights(rng, anchor), eyes=cp.mesh_eyes(anchor),
                    spots=np.array(cp.MESH_SPOTS, dtype=np.float32), light_spots=cp.mesh_light_spots(rng))
        for file, array in (("mesh_positions.f32", positions), ("mesh_normals.f32", normals),
                            ("mesh_indices.u32", faces), ("mesh_lights.f32", case["lights"]),
                            ("mesh_eyes.f32", case["eyes"]), ("mesh_spots.f32", case["spots"]),
                            ("mesh_light_spots.f32", case["light_spots"]),
                            ("mesh_counts.u32", np.array(cp.MESH_COUNTS, dtype=np.uint32))):
            array.tofile(d / file)
        for isa in ISAS:
            subprocess.run([str(env_path("GLINT_PY_REFERENCE")), isa, str(d)], check=True)
        out[name] = case
    return out


def build_layouts(case):
    """The ways the same mesh can be handed to Mesh.build."""
    p, n, f = case["positions"], case["normals"], case["faces"]
    raw = np.zeros(p.nbytes + 1, dtype=np.uint8)
    unaligned = np.frombuffer(raw.data, dtype=np.float32, count=p.size, offset=1).reshape(p.shape)
    unaligned[...] = p
    return [("float32, uint32 (3t,)", p, n, f.reshape(-1)),
            ("float64, int64 (t, 3)", p.astype(np.float64), n.astype(np.float64), f.astype(np.int64)),
            ("fortran, int32 fortran", np.asfortranarray(p), np.asfortranarray(n), np.asfortranarray(f.astype(np.int32))),
            ("unaligned, big-endian normals, lists of indices", unaligned, n.astype(">f4"), f.tolist())]


def built(case, isa):
    """The mesh, built from a layout that changes with the ISA."""
    layouts = build_layouts(case)
    _, p, n, f = layouts[ISAS.index(isa) % len(layouts)]
    return glint.Mesh.build(p, n, f)


def light_object(row):
    x, y, z, w = (float(v) for v in row)
    if w == 1:
        return glint.Light.point((x, y, z))
    return glint.Light.directional([x, y, z]) if w == 0 else glint.Light(np.array([x, y, z]), w)


def eye_object(row):
    x, y, z, w = (float(v) for v in row)
    if w == 1:
        return glint.Eye.at((x, y, z))
    return glint.Eye.distant((x, y, z)) if w == 0 else glint.Eye((x, y, z), w=w)


def lights_forms(rows):
    """lights as Light objects, as (k, 4) float64 rows, and (when every one is
    a point) as (k, 3) positions."""
    forms = [[light_object(r) for r in rows], rows.astype(np.float64)]
    if len(rows) and (rows[:, 3] == 1).all():
        forms.append(rows[:, :3].copy())
    return forms


def out(case, isa, name):
    return case["dir"] / isa / name


def check(path, call, what):
    if path.exists():
        same_bytes(call(), path, None, what)
    else:
        same_error(path, call, what)


@pytest.mark.parametrize("isa", ISAS)
@pytest.mark.parametrize("name", MESHES)
def test_build_and_clusters(meshes, name, isa):
    glint.force_isa(isa)
    case = meshes[name]
    info = [int(x) for x in out(case, isa, "mesh.txt").read_text().split()]
    for k, (layout, p, n, f) in enumerate(build_layouts(case)):
        for t in THREADS:  # (the C++ reference builds on the calling thread)
            mesh = glint.Mesh.build(p, n, f, threads=t if k % 2 else t.name)
            what = f"{isa} {name} from {layout}, {t.name}"
            assert [len(mesh), mesh.memory_bytes, mesh.cluster_count] == info, what
            clusters, order = mesh.clusters, mesh.cluster_order
            assert clusters.dtype == np.uint32 and clusters.shape == (mesh.cluster_count, 2), what
            assert order.dtype == np.uint32 and order.shape == (len(mesh),), what
            same_bytes(clusters, out(case, isa, "mesh.clusters.u32"), None, what)
            same_bytes(order, out(case, isa, "mesh.order.u32"), None, what)
            assert np.array_equal(np.sort(order), np.arange(len(mesh))), what


@pytest.mark.parametrize("isa", ISAS)
@pytest.mark.parametrize("name", MESHES)
def test_place(meshes, name, isa):
    glint.force_isa(isa)
    case = meshes[name]
    mesh = built(case, isa)
    lights = case["lights"]
    for j in [*range(8), len(lights) - 1]:
        light = light_object(lights[j])
        for e, eye_row in enumerate(case["eyes"]):
            eye = eye_object(eye_row)
            for s, (shininess, cutoff) in enumerate(case["spots"]):
                for t in THREADS:
                    path = out(case, isa, f"mesh.place.l{j}.e{e}.s{s}.{t.name}.u8")
                    threads = t if (j + s) % 2 else t.name
                    check(path, lambda: mesh.place(light, eye, float(shininess), float(cutoff), threads=threads),
                          f"{isa} {name} place light {j} eye {e} spot {s} {t.name}")
    # The default cutoff is C++'s Spot{}.cutoff (spot 0 uses 1/255).
    same_bytes(mesh.place(light_object(lights[1]), eye_object(case["eyes"][0]), 64.0),
               out(case, isa, "mesh.place.l1.e0.s0.calling.u8"), None, f"{name} default cutoff")


@pytest.mark.parametrize("isa", ISAS)
@pytest.mark.parametrize("name", MESHES)
@pytest.mark.parametrize("kind", ["masks", "cmasks"])
def test_masks(meshes, name, isa, kind):
    glint.force_isa(isa)
    case = meshes[name]
    mesh = built(case, isa)
    query = mesh.specular_masks if kind == "masks" else mesh.cluster_masks
    entries = len(mesh) if kind == "masks" else mesh.cluster_count
    spots, light_spots = case["spots"], case["light_spots"]
    for c, (count, spot_count) in enumerate(cp.MESH_COUNTS):
        forms = lights_forms(case["lights"][:count])
        per_shininess, per_cutoff = light_spots[:spot_count, 0], light_spots[:spot_count, 1]
        for e, eye_row in enumerate(case["eyes"]):
            eye = eye_object(eye_row)
            for t in THREADS:
                for s in range(len(spots) + 1):
                    lights = forms[(c + e + s) % len(forms)]
                    what = f"{isa} {name} {kind} counts {c} eye {e} spot {s} {t.name} lights {type(lights).__name__}"
                    if s < len(spots):
                        args = (float(spots[s, 0]), float(spots[s, 1]))
                        tag = f"s{s}"
                    else:
                        args = (per_shininess, per_cutoff.tolist()) if e % 2 else (per_shininess.tolist(), per_cutoff)
                        tag = "per"
                    path = out(case, isa, f"mesh.{kind}.c{c}.e{e}.{tag}.{t.name}.u64")

                    def call():
                        bits = query(lights, eye, *args, threads=t)
                        assert bits.dtype == np.uint64 and bits.shape == (entries,), what
                        return bits

                    check(path, call, what)


def test_build_errors_carry_the_cpp_message(tmp_path):
    """Counts that disagree, ragged and out-of-range indices: the C++
    exception's type and text."""
    positions = np.eye(3, dtype=np.float32)
    cases = {"fewer_normals": (positions, positions[:2], np.array([0, 1, 2], np.uint32)),
             "ragged": (positions, positions, np.array([0, 1, 2, 2], np.uint32)),
             "out_of_range": (positions, positions, np.array([0, 1, 2, 2, 1, 3], np.uint32)),
             "at_uint32_max": (positions, positions, np.array([0, 1, 2**32 - 1], np.uint32))}
    for name, (p, n, f) in cases.items():
        d = tmp_path / name
        d.mkdir()
        p.tofile(d / "mesh_positions.f32")
        n.tofile(d / "mesh_normals.f32")
        f.tofile(d / "mesh_indices.u32")
        subprocess.run([str(env_path("GLINT_PY_REFERENCE")), "scalar", str(d)], check=True)
        same_error(d / "scalar/mesh.txt", lambda: glint.Mesh.build(p, n, f), name)
        same_error(d / "scalar/mesh.txt", lambda: glint.Mesh.build(p.astype(np.float64), n, f.astype(np.int64)), name)
