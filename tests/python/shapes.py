"""Small meshes made here for the loss tests: a jittered icosphere with no two vertices at the
same height (no ties in any minimum, no vertex on the edge of b-lap's bottom band)."""
import numpy as np


def icosphere(subdivisions=1):
    """The unit icosphere: (V, F), outward winding."""
    t = (1 + 5 ** 0.5) / 2
    V = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    F = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    V = [np.array(v, float) / np.linalg.norm(v) for v in V]
    for _ in range(subdivisions):
        mid, out = {}, []
        def middle(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                m = V[a] + V[b]
                V.append(m / np.linalg.norm(m))
                mid[key] = len(V) - 1
            return mid[key]
        for a, b, c in F:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            out += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        F = out
    return np.array(V), np.array(F, dtype=np.int32)


def lumpy_body(seed=0):
    """A 42-vertex lumpy ball of about 0.3 m, squashed into a slightly tipped ellipsoid and lifted
    to sit on z = 0: a body that rocks, with every vertex height distinct."""
    V, F = icosphere(1)
    rng = np.random.default_rng(seed)
    V = V * (1 + 0.08 * rng.uniform(-1, 1, (len(V), 1)))
    V = V * np.array([0.18, 0.14, 0.10])
    a = 0.12
    R = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    V = V @ R.T
    V[:, 2] -= V[:, 2].min()
    return V, F
