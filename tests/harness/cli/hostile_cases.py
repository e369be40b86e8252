"""Hostile and odd mesh files, made in a folder the caller gives: each case is (name, make, expected),
where make(folder) writes the files and returns the path to read, and expected is (exit status,
a part the message must hold). Shared by test_hostile_files.py (through the command line) and the
Python package's tests (through load_mesh and evaluate)."""
import base64
import json
import os
import stat
import struct

TETRA = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
TETRA_OFF = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
# The tetrahedron as glTF: 4 float32 positions (48 bytes), then 12 uint16 indices (24 bytes).
TETRA_POSITIONS = struct.pack("<12f", 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1)


def tetra_indices(*extra):
    """The tetrahedron's 12 indices (as uint16), with `extra` replacing the first ones."""
    idx = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
    idx[:len(extra)] = extra
    return struct.pack("<12H", *idx)


def gltf_doc(uri=None, byte_length=72, count=4, index_count=12, images=None):
    """A glTF document of the tetrahedron whose one buffer is at `uri` (None: the GLB's BIN chunk)."""
    buffer = {"byteLength": byte_length}
    if uri is not None:
        buffer["uri"] = uri
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [buffer],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                        {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": count, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 1]},
                      {"bufferView": 1, "componentType": 5123, "count": index_count, "type": "SCALAR"}],
    }
    if images is not None:
        doc["images"] = images
    return doc


def glb_bytes(doc, bin_bytes, json_length=None, total_length=None):
    """A GLB (version 2) of `doc` and `bin_bytes`; the lengths may be made to lie."""
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    binary = bin_bytes + b"\0" * (-len(bin_bytes) % 4)
    body = struct.pack("<II", json_length if json_length is not None else len(text), 0x4E4F534A) + text
    body += struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<4sII", b"glTF", 2, total_length if total_length is not None else 12 + len(body)) + body


def write(folder, name, data):
    path = os.path.join(folder, name) if isinstance(name, str) else os.path.join(os.fsencode(folder), name)
    parent = os.path.dirname(path)
    if parent:
        os.makedirs(parent, exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    return path


def gltf_case(uri, extra=None, images=None, sub=True):
    """A .gltf in `folder`/mesh/ whose buffer is at `uri`; extra(folder) makes the files around it."""
    def make(folder):
        where = os.path.join(folder, "mesh") if sub else folder
        os.makedirs(where, exist_ok=True)
        if extra:
            extra(folder, where)
        return write(where, "m.gltf", json.dumps(gltf_doc(uri, images=images)))
    return make


def data(name, content):
    return lambda folder: write(folder, name, content)


def fifo(folder, where):
    os.mkfifo(os.path.join(where, "fifo.bin"))


def secret(folder, where):
    write(folder, "secret.bin", TETRA_POSITIONS + tetra_indices())


def link_out(folder, where):
    secret(folder, where)
    os.symlink(os.path.join(folder, "secret.bin"), os.path.join(where, "link.bin"))


def device(folder, where):
    path = os.path.join(where, "dev.bin")
    try:
        os.mknod(path, 0o600 | stat.S_IFCHR, os.makedev(1, 3))  # /dev/null's numbers; needs root
    except PermissionError:
        os.symlink("/dev/zero", path)  # then a link to a device, outside the folder


def obj_with_mtllib(mtllib, extra=None):
    def make(folder):
        where = os.path.join(folder, "mesh")
        os.makedirs(where, exist_ok=True)
        if extra:
            extra(folder, where)
        return write(where, "m.obj", "mtllib " + mtllib + "\n" + TETRA)
    return make


def mtl_fifo(folder, where):
    os.mkfifo(os.path.join(where, "fifo.mtl"))


def mtl_outside(folder, where):
    write(folder, "outside.mtl", "newmtl a\nmap_Kd t.png\n")


def symlink_loop(folder):
    a, b = os.path.join(folder, "loop-a.obj"), os.path.join(folder, "loop-b.obj")
    os.symlink(b, a)
    os.symlink(a, b)
    return a


def leak_through_link(folder):
    """An OBJ that is a link to a file holding a long secret where a number should be."""
    write(folder, "private.txt", "v 0 0 s3cr3t-passphrase-that-must-not-leak-0123456789\n" + TETRA)
    os.symlink(os.path.join(folder, "private.txt"), os.path.join(folder, "leak.obj"))
    return os.path.join(folder, "leak.obj")


def bad_name(folder):
    return write(folder, b"name-\xff\xfe.obj", "v 0 0 nan\n" + TETRA)


def scaled_tetra(s, name):
    return data(name, "".join("v %g %g %g\n" % (s * x, s * y, s * z)
                              for x, y, z in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]) +
                "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")


def data_uri(images=None):
    """A .gltf whose buffer is a base64 data URI (with `images`, if any)."""
    def make(folder):
        payload = base64.b64encode(TETRA_POSITIONS + tetra_indices()).decode()
        doc = gltf_doc("data:application/octet-stream;base64," + payload, images=images)
        where = os.path.join(folder, "mesh")
        os.makedirs(where, exist_ok=True)
        return write(where, "inline.gltf", json.dumps(doc))
    return make


# (name, make, (exit status, message part)); the message must also name the mesh's path.
ROUND_TWO = [
    # 1. Bytes that are not UTF-8: a clear error and a JSON file, never an abort.
    ("utf8-vertex.obj", data("utf8-vertex.obj", b"v 0 0 \xff\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), (1, "'\\xFF' is not a number")),
    ("random-bytes.off", data("random-bytes.off", b"OFF\n# c\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n\xff\xfe\x80 0 1 2\n"),
     (1, "a face starts with its corner count, not '\\xFF\\xFE\\x80'")),
    ("name-\\xff.obj", bad_name, (1, "is not a finite number")),
    # 2. References that leave the mesh's folder, or name a device.
    ("gltf-absolute", gltf_case("/etc/passwd"), (1, "points outside the mesh's folder")),
    ("gltf-dotdot", gltf_case("../../../../etc/passwd"), (1, "points outside the mesh's folder")),
    ("gltf-secret", gltf_case("../secret.bin", secret), (1, "points outside the mesh's folder")),
    ("gltf-link-out", gltf_case("link.bin", link_out), (1, "points outside the mesh's folder")),
    ("gltf-device", gltf_case("dev.bin", device), (1, "dev.bin")),
    ("gltf-image-out", data_uri(images=[{"uri": "../../etc/passwd"}]), (1, "image 0's uri '../../etc/passwd' points outside")),
    ("gltf-data-uri", data_uri(), (0, "")),
    ("obj-mtllib-out", obj_with_mtllib("../outside.mtl", mtl_outside), (1, "mtllib '../outside.mtl' points outside")),
    ("obj-mtllib-abs", obj_with_mtllib("/etc/passwd"), (1, "points outside the mesh's folder")),
    # 3. Declared sizes that would make the reader allocate gigabytes.
    ("glb-ok.glb", data("glb-ok.glb", glb_bytes(gltf_doc(), TETRA_POSITIONS + tetra_indices())), (0, "")),
    ("glb-json-4g.glb", data("glb-json-4g.glb", glb_bytes(gltf_doc(), TETRA_POSITIONS + tetra_indices(), json_length=0xFFFFFFF0)),
     (1, "its JSON chunk declares 4294967280 bytes")),
    ("glb-json-1g.glb", data("glb-json-1g.glb", glb_bytes(gltf_doc(), TETRA_POSITIONS + tetra_indices(), json_length=1 << 30)),
     (1, "its JSON chunk declares 1073741824 bytes")),
    ("glb-length.glb", data("glb-length.glb", glb_bytes(gltf_doc(), TETRA_POSITIONS + tetra_indices(), total_length=1 << 31)),
     (1, "its GLB header declares 2147483648 bytes")),
    ("glb-buffer.glb", data("glb-buffer.glb", glb_bytes(gltf_doc(byte_length=10 ** 9), TETRA_POSITIONS + tetra_indices())),
     (1, "buffer 0 declares 1000000000 bytes but the BIN chunk holds 72")),
    ("glb-accessor.glb", data("glb-accessor.glb", glb_bytes(gltf_doc(count=10 ** 8), TETRA_POSITIONS + tetra_indices())),
     (1, "accessor 0 declares 100000000 elements")),
    ("stl-count.stl", data("stl-count.stl", bytes(80) + struct.pack("<I", 10 ** 9) + bytes(50)),
     (1, "binary STL declares 1000000000 triangles")),
    ("stl-short.stl", data("stl-short.stl", b"not an stl"), (1, "is neither ASCII STL")),
    # 4. A FIFO behind a reference: refused at once, never a hang.
    ("obj-mtllib-fifo", obj_with_mtllib("fifo.mtl", mtl_fifo), (1, "is a FIFO")),
    ("gltf-buffer-fifo", gltf_case("fifo.bin", fifo), (1, "is a FIFO")),
    # 5. Indices out of range: refused with the face and the index, never clamped or dropped.
    ("off-index-99.off", data("off-index-99.off", TETRA_OFF.replace("3 1 2 3", "3 1 2 99")),
     (1, "face 4 refers to vertex 99 but 4 are defined")),
    ("off-index-uint.off", data("off-index-uint.off", TETRA_OFF.replace("3 1 2 3", "3 1 2 4294967295")),
     (1, "face 4 refers to vertex 4294967295 but 4 are defined")),
    ("off-index-neg.off", data("off-index-neg.off", TETRA_OFF.replace("3 1 2 3", "3 1 2 -1")),
     (1, "face 4: corner 3 ('-1') is not a vertex index")),
    ("off-huge-face.off", data("off-huge-face.off", TETRA_OFF.replace("3 1 2 3", "1000000000 1 2 3")),
     (1, "face 4 has 1000000000 corners")),
    ("glb-index.glb", data("glb-index.glb", glb_bytes(gltf_doc(), TETRA_POSITIONS + tetra_indices(0, 2, 7))),
     (1, "face 1 (index 2) refers to vertex 7 but 4 are defined")),
    # 8. Messages that named the wrong cause, or quoted too much.
    ("symlink-loop", symlink_loop, (1, "loop of symbolic links")),
    ("leak-through-link", leak_through_link, (1, "'s3cr3t-passphrase-that-m...' is not a number")),
    ("tiny-1e-9.obj", scaled_tetra(1e-9, "tiny-1e-9.obj"), (1, "scale_error: is too small for the contact model")),
    ("huge-1e6.obj", scaled_tetra(1e6, "huge-1e6.obj"), (1, "scale_error")),
]


def write_seeds(out, extensions=(".gltf", ".glb")):
    """Writes every case's files with one of `extensions` into `out` (fuzzing seeds); returns how many."""
    import shutil
    import tempfile
    os.makedirs(out, exist_ok=True)
    n = 0
    with tempfile.TemporaryDirectory() as tmp:
        for k, (name, make, _) in enumerate(ROUND_TWO):
            folder = os.path.join(tmp, str(k))
            os.makedirs(folder)
            try:
                make(folder)
            except OSError:
                continue
            for root, _, files in os.walk(folder):
                for f in files:
                    path = os.path.join(root, f)
                    if f.endswith(extensions) and os.path.isfile(path) and not os.path.islink(path):
                        shutil.copy(path, os.path.join(out, "case-%d-%s" % (k, f)))
                        n += 1
    return n


if __name__ == "__main__":
    # hostile_cases.py --seeds DIR EXT: the cases' files of extension EXT, as fuzzing seeds.
    import sys
    if len(sys.argv) == 4 and sys.argv[1] == "--seeds":
        print(write_seeds(sys.argv[2], (sys.argv[3],)))
    else:
        sys.exit("usage: hostile_cases.py --seeds DIR EXT")
