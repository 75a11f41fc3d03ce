"""Deterministic test inputs for the Python suite: random and adversarial
triangles of vertex normals, directions h on and near their corners and
edges, spots valid and invalid, and the layouts one array can be handed to
glint in.

Everything is float32 in the end; geometry is done in float64 and rounded once.
"""
import numpy as np

F32 = np.float32


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def random_units(rng, n):
    return unit(rng.normal(size=(n, 3)))


def around(rng, centres, angles):
    """A direction at `angles` from each unit centre, at a random azimuth."""
    helper = np.where(np.abs(centres[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
    t = unit(np.cross(centres, helper))
    u = np.cross(centres, t)
    az = rng.uniform(0, 2 * np.pi, size=(len(centres), 1))
    a = angles[:, None]
    return np.cos(a) * centres + np.sin(a) * (np.cos(az) * t + np.sin(az) * u)


def random_triangles(rng, n):
    """Spherical triangles with angular radius 1e-4 to ~1.5 rad, anywhere,
    with lengths from 1e-30 to 1e30 on a quarter of them."""
    centres = random_units(rng, n)
    radius = 10 ** rng.uniform(-4, 0.2, size=n)
    corners = np.stack([around(rng, centres, radius) for _ in range(3)], axis=1)
    scale = np.where(rng.uniform(size=(n, 3, 1)) < 0.25, 10 ** rng.uniform(-30, 30, size=(n, 3, 1)), 1.0)
    return (corners * scale).astype(F32)


def adversarial_triangles(rng):
    """Hostile and degenerate triangles: non-finite and zero components,
    identical, collinear and antipodal corners, denormal and huge lengths,
    signed zeros, triangles far below float resolution."""
    base = random_triangles(rng, 64).astype(np.float64)
    out = []
    for bad in (np.nan, np.inf, -np.inf, 0.0):
        for position in range(9):
            t = base.copy().reshape(-1, 9)[:8]
            t[:, position] = bad
            out.append(t.reshape(-1, 3, 3))
    zero = np.zeros((4, 3, 3))
    zero[1, 0] = [0, 0, 1]
    zero[2, :2] = [0, 0, 1]
    out.append(zero)
    a, b = random_units(rng, 32), random_units(rng, 32)
    out.append(np.stack([a, a, a], axis=1))                       # identical corners
    out.append(np.stack([a, b, unit(a + b)], axis=1))             # on one great circle
    out.append(np.stack([a, -a, b], axis=1))                      # antipodal corners
    out.append(np.stack([a, b, -unit(a + b)], axis=1))
    out.append(base[:32] * 1e-40)                                 # denormal lengths
    out.append(base[:32] * 3e38 / np.abs(base[:32]).max(axis=(1, 2), keepdims=True))  # near FLT_MAX
    signed = base[:16].copy()
    signed[:, :, 0] = -0.0
    out.append(signed)
    tiny = np.stack([around(rng, a, np.full(32, 1e-7)) for _ in range(3)], axis=1)
    out.append(tiny)                                              # below float resolution
    axes = np.array([[[1, 0, 0], [0, 1, 0], [0, 0, 1]], [[1, 0, 0], [0, 0, 1], [0, 1, 0]],
                     [[-1, 0, 0], [0, -1, 0], [0, 0, -1]], [[1, 1, 0], [0, 1, 1], [1, 0, 1]]], dtype=np.float64)
    out.append(axes)
    with np.errstate(over="ignore", invalid="ignore"):
        return np.concatenate(out).astype(F32)


def corpus(seed=18, random_count=9000):
    """Triangles (n, 3, 3), uniform h list (k, 3), per-triangle h (n, 3)."""
    rng = np.random.default_rng(seed)
    tris = np.concatenate([random_triangles(rng, random_count), adversarial_triangles(rng)])
    n = len(tris)
    t64 = tris.astype(np.float64)
    with np.errstate(invalid="ignore", over="ignore"):
        centre = np.nan_to_num(t64.sum(axis=1))
    uniform = [
        [0, 0, 1], [0.3, 0.5, 0.8], tris[0, 0], tris[1, 1],           # exactly a corner
        unit(t64[2, 0] + t64[2, 1]), centre[3],                        # on an edge, the centre
        [0, 0, 0], [np.nan, 0, 1], [np.inf, 0, 0], [1e-40, 2e-40, 0], [3e38, 3e38, -3e38],
        random_units(rng, 1)[0],
    ]
    uniform = np.array(uniform, dtype=np.float64).astype(F32)
    # Per triangle: a corner, an edge midpoint, the centre, just beside a
    # corner, anywhere, hostile.
    choice = rng.integers(0, 6, size=n)
    with np.errstate(invalid="ignore", over="ignore"):
        candidates = np.stack([
            t64[:, 0], t64[:, 0] + t64[:, 1], centre,
            t64[:, 2] + 1e-7 * np.abs(t64[:, 2]).max(axis=1, keepdims=True) * random_units(rng, n),
            random_units(rng, n), np.where(rng.uniform(size=(n, 1)) < 0.5, np.nan, 0.0) * np.ones((n, 3)),
        ])
        per_triangle = candidates[choice, np.arange(n)].astype(F32)
    return tris, uniform, per_triangle


# (shininess, cutoff): valid ones, then ones the C++ contract refuses.
SPOTS = [(1.0, 1 / 255), (64.0, 1 / 255), (1e4, 0.5), (0.5, 1e-6), (3e38, 0.999),
         (-1.0, 1 / 255), (np.nan, 1 / 255), (64.0, 0.0), (64.0, 1.0), (np.inf, 0.5), (64.0, np.nan)]
RESOLUTIONS = [0, 1, 7, 4097]


def layouts(a):
    """The ways an (n, 3, 3) float32 array or an (n, 3) one can be handed to
    glint, each as (name, argument, order), where `order` maps a result of the
    argument back to the triangles of `a` (None: the same order)."""
    n = len(a)
    out = [("c_order", np.ascontiguousarray(a), None),
           ("fortran", np.asfortranarray(a), None),
           ("float64", a.astype(np.float64), None),
           ("big_endian", a.astype(a.dtype.newbyteorder(">")), None),
           ("reversed", a[::-1], slice(None, None, -1)),
           ("list", a.tolist(), None)]
    raw = np.zeros(a.nbytes + 1, dtype=np.uint8)
    unaligned = np.frombuffer(raw.data, dtype=F32, count=a.size, offset=1).reshape(a.shape)
    unaligned[...] = a
    out.append(("unaligned", unaligned, None))
    doubled = np.zeros((2 * n,) + a.shape[1:], dtype=F32)
    doubled[::2] = a
    out.append(("every_other", doubled[::2], None))
    if a.ndim == 3:
        rows = np.ascontiguousarray(a.transpose(1, 2, 0))  # (3, 3, n) C order
        out.append(("soa_transposed", rows.transpose(2, 0, 1), None))
        out.append(("corners", (a[:, 0], a[:, 1], a[:, 2]), None))
        out.append(("corners_fortran", tuple(np.asfortranarray(a[:, c]) for c in range(3)), None))
    return out


# glint.Mesh inputs ---------------------------------------------------------

def grid_mesh(rng, side=40):
    """A wavy height field: shared vertices, smooth vertex normals (with noise),
    2 (side - 1)^2 triangles."""
    u, v = np.meshgrid(np.linspace(-1, 1, side), np.linspace(-1, 1, side))
    height = 0.2 * np.sin(3 * u) * np.cos(2 * v)
    positions = np.stack([u, v, height], axis=-1).reshape(-1, 3)
    gu, gv = 0.6 * np.cos(3 * u) * np.cos(2 * v), -0.4 * np.sin(3 * u) * np.sin(2 * v)
    normals = unit(np.stack([-gu, -gv, np.ones_like(u)], axis=-1).reshape(-1, 3) + 0.05 * rng.normal(size=(side**2, 3)))
    k = np.arange(side * side).reshape(side, side)[:-1, :-1].reshape(-1)
    faces = np.concatenate([np.stack([k, k + 1, k + side], 1), np.stack([k + 1, k + side + 1, k + side], 1)])
    return positions.astype(F32), normals.astype(F32), faces.astype(np.uint32)


def soup_mesh(rng, count=2500):
    """Independent triangles (no shared vertex) of sizes 1e-4 to 0.3 in a unit
    box, normals near the face normal or anywhere, then hostile vertices:
    NaN, +-Inf, beyond 2^60, zero and non-finite normals, repeated corners,
    a denormal triangle, duplicated positions."""
    centres = rng.uniform(-1, 1, size=(count, 1, 3))
    positions = centres + 10 ** rng.uniform(-4, -0.5, size=(count, 1, 1)) * rng.normal(size=(count, 3, 3))
    face = unit(np.cross(positions[:, 1] - positions[:, 0], positions[:, 2] - positions[:, 0]) + 1e-30)
    bent = 10 ** rng.uniform(-3, 0.3, size=(count, 1, 1))
    normals = unit(face[:, None, :] + bent * rng.normal(size=(count, 3, 3)))
    positions, normals = positions.reshape(-1, 3), normals.reshape(-1, 3)
    for i, value in enumerate((np.nan, np.inf, -np.inf, 2.0**61, -2.0**62, 1e-40)):
        positions[30 * i + 1, i % 3] = value
    for i, value in enumerate((np.nan, np.inf, 0.0)):
        normals[400 + 30 * i] = value
    positions[600:603] = positions[600]                            # a triangle that is a point
    positions[903] = positions[906]                                # two triangles sharing a position
    with np.errstate(over="ignore"):
        positions, normals = positions.astype(F32), normals.astype(F32)
    faces = np.arange(3 * count, dtype=np.uint32).reshape(-1, 3)
    faces[700] = [2100, 2100, 2101]                                # repeated corner index
    return positions, normals, faces


def mesh_lights(rng, positions, count=64):
    """count valid lights (x, y, z, w) about the mesh, then one with w = 0.5
    (refused by C++: only the calls naming it see it). Point lights near and
    far, at a vertex, inside the mesh's ball; directional ones; hostile ones."""
    finite = positions[np.isfinite(positions).all(axis=1) & (np.abs(positions) < 1e3).all(axis=1)]
    centre = finite.mean(axis=0)
    lights = [np.append(centre + d * random_units(rng, 1)[0], 1.0) for d in (0.05, 0.5, 2, 10, 1e4)]
    lights += [np.append(finite[7 % len(finite)], 1.0), np.append(centre, 1.0),            # at a vertex, inside
               [0, 0, 1, 0], [0.3, -0.5, 0.8, 0], [0, 0, 0, 0],               # directional; zero direction
               [np.nan, 0, 1, 1], [np.inf, 0, 0, 1], [0, 0, -1, 0], [1e30, 0, 0, 1]]
    while len(lights) < count:
        far = rng.uniform() < 0.3
        xyz = random_units(rng, 1)[0] if far else centre + 10 ** rng.uniform(-1.5, 1) * random_units(rng, 1)[0]
        lights.append(np.append(xyz, 0.0 if far else 1.0))
    lights.append(np.append(centre + 3, 0.5))
    return np.array(lights, dtype=np.float64).astype(F32)


def mesh_eyes(positions):
    finite = positions[np.isfinite(positions).all(axis=1) & (np.abs(positions) < 1e3).all(axis=1)]
    centre = finite.mean(axis=0)
    return np.array([np.append(centre + [0.2, 0.3, 3], 1), np.append(finite[3 % len(finite)] + [0, 0, 1e-3], 1),
                     [0, 0, 1, 0], [np.nan, 0, 0, 1], np.append(centre + [0, 0, 2], 2.0)], dtype=F32)


# Spots for all lights at once (the last two invalid), per-light spots, and
# (lights, per-light spots) counts for the masks calls: 0, 1, 7 and 64
# lights; 7 lights with 3 spots, and 65 lights, refused.
MESH_SPOTS = [(64.0, 1 / 255), (1.0, 1 / 255), (1e4, 0.5), (0.5, 1e-6), (-1.0, 1 / 255), (64.0, 1.0)]
MESH_COUNTS = [(0, 0), (1, 1), (7, 7), (7, 3), (64, 64), (65, 65)]


def mesh_light_spots(rng, count=65):
    return np.stack([10 ** rng.uniform(0, 4, size=count), 10 ** rng.uniform(-4, -0.3, size=count)], 1).astype(F32)
