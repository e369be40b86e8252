"""Mesh: a triangle mesh as numpy arrays, trimesh-style (libigl's data model underneath)."""
import numpy as np

from . import _atlas_bench as _core


class Mesh:
    """A triangle mesh.

    Attributes (each checked and converted when set):
        V: (n, 3) float64 vertex positions, metres once placed; z is up after load_mesh / place.
        F: (m, 3) int32 vertex indices of each triangle, counter-clockwise seen from outside.
        UV: (n, 2) float64 texture coordinates, or None.
        C: (n, 3) float64 vertex colours in [0, 1], or None.
        texture: path of the diffuse texture (an OBJ material's map_Kd), or None.
        centroid_origin: (3,) float64, the point the atlas3d convention's centre of mass is taken
            about for an open surface (docs/protocol.md §2.3); the origin for arrays from memory.
        source: the file the mesh came from, for messages; "(arrays)" for one built from memory.

    `vertices` and `faces` are V and F under trimesh's names.
    """

    def __init__(self, V, F, *, UV=None, C=None, texture=None, centroid_origin=None, source="(arrays)"):
        self.V = V
        self.F = F
        self.UV = UV
        self.C = C
        self.texture = None if texture is None else str(texture)
        self.centroid_origin = np.zeros(3) if centroid_origin is None else centroid_origin
        self.source = str(source)
        _core.check_mesh(self._V, self._F)

    @property
    def V(self) -> np.ndarray:
        return self._V

    @V.setter
    def V(self, value):
        V = np.ascontiguousarray(value, dtype=np.float64)
        if V.ndim != 2 or V.shape[1] != 3:
            raise ValueError(f"V must have shape (n, 3), got {V.shape}")
        self._V = V

    @property
    def F(self) -> np.ndarray:
        return self._F

    @F.setter
    def F(self, value):
        F = np.asarray(value)
        if F.ndim != 2 or F.shape[1] != 3:
            raise ValueError(f"F must have shape (m, 3), got {F.shape}")
        if F.size and not np.issubdtype(F.dtype, np.integer):
            raise ValueError(f"F must hold integer vertex indices, got {F.dtype}")
        if F.size and (F.min() < 0 or F.max() > np.iinfo(np.int32).max):
            raise ValueError(f"F: index {int(F.min() if F.min() < 0 else F.max())} is not a vertex index")
        self._F = np.ascontiguousarray(F, dtype=np.int32)

    @property
    def UV(self):
        return self._UV

    @UV.setter
    def UV(self, value):
        self._UV = None if value is None else np.ascontiguousarray(value, dtype=np.float64)

    @property
    def C(self):
        return self._C

    @C.setter
    def C(self, value):
        self._C = None if value is None else np.ascontiguousarray(value, dtype=np.float64)

    @property
    def centroid_origin(self) -> np.ndarray:
        return self._centroid_origin

    @centroid_origin.setter
    def centroid_origin(self, value):
        origin = np.ascontiguousarray(value, dtype=np.float64).reshape(-1)
        if origin.shape != (3,):
            raise ValueError(f"centroid_origin must have 3 values, got {origin.shape}")
        self._centroid_origin = origin

    @property
    def vertices(self) -> np.ndarray:
        return self._V

    @property
    def faces(self) -> np.ndarray:
        return self._F

    def copy(self) -> "Mesh":
        """A deep copy."""
        return Mesh(self._V.copy(), self._F.copy(), UV=None if self._UV is None else self._UV.copy(),
                    C=None if self._C is None else self._C.copy(), texture=self.texture,
                    centroid_origin=self._centroid_origin.copy(), source=self.source)

    def __repr__(self) -> str:
        return f"Mesh({len(self._V)} vertices, {len(self._F)} faces, source={self.source!r})"

    @classmethod
    def _from_core(cls, d: dict) -> "Mesh":
        """The Mesh of a dict the extension returns."""
        return cls(d["V"], d["F"], UV=d["UV"], C=d["C"], texture=d["texture"],
                   centroid_origin=d["centroid_origin"], source=d["source"])
