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
