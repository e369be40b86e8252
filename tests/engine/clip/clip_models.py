#!/usr/bin/env python3
"""Tiny, seeded, CLIP-shaped ONNX models and an independent numpy forward pass of them.

The end-to-end tests of our C++ CLIP scorer use these in place of a real CLIP export: they have
the inputs, outputs and symbolic batch dims of the two layouts the scorer accepts, but only a few
MB of weights, and `image_embeds` / `text_embeds` recompute their outputs in float64 numpy from
the weights stored in the .onnx file (never through onnxruntime), as the reference.

Layouts:
  separate  image.onnx: "image" float32 [batch, 3, S, S] -> "image_embeds" float32 [batch, D]
            text.onnx:  "text" int32|int64 [batch, 77]   -> "text_embeds" float32 [batch, D]
  combined  combined.onnx (the Hugging Face exporters' layout):
            "input_ids" int64 [text_batch, 77], "attention_mask" int64 [text_batch, 77],
            "pixel_values" float32 [image_batch, 3, S, S]
            -> "text_embeds" float32 [text_batch, D], "image_embeds" float32 [image_batch, D]
  misfit    misfit.onnx: "features" float32 [batch, 5], "flags" bool [batch]
            -> "score" float32 [batch] (fits neither layout)

Branches (the same initializer names in both layouts, and the same weights for the same seed and
size, so either layout gives the same embeddings):
  image  Conv patch embedding (kernel = stride = P) -> [N, W, T] -> [N, T, W] -> + position [T, W]
         -> LayerNorm -> mean over tokens -> Tanh -> @ projection [W, D]
  text   Gather from a [49408, W] token table -> + position [77, W] (combined: * attention_mask)
         -> CumSum over tokens (a causal pooling standing in for causal attention, so that the
         end token's feature depends on the whole prompt, not just on its length) -> LayerNorm
         -> feature at the end token (ArgMax of the ids, GatherND) -> @ projection [W, D]

Use as a module, or from the command line:
    python tests/engine/clip/clip_models.py --out DIR [--size 224] [--seed 0]   # writes, prints paths
    python tests/engine/clip/clip_models.py --self-test     # numpy forward vs onnxruntime, all models
"""

import argparse
import json
import os
import sys
import tempfile

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

OPSET = 17
IR_VERSION = 8
WIDTH = 32  # W: token feature width
EMBED_DIM = 24  # D: embedding width
VOCAB = 49408  # CLIP's vocabulary size
CONTEXT = 77  # CLIP's text context length
START_TOKEN = 49406
END_TOKEN = 49407
LN_EPSILON = 1e-5
PATCH_SIZE = {224: 16, 336: 24}  # S -> P; both give a 14 x 14 token grid
CLIP_MEAN = np.array([0.48145466, 0.4578275, 0.40821073])
CLIP_STD = np.array([0.26862954, 0.26130258, 0.27577711])
TOLERANCE = 1e-5
TEXT_DTYPES = {"int32": TensorProto.INT32, "int64": TensorProto.INT64}

# ---------------------------------------------------------------- weights


def _patch_size(image_size):
    """The patch size P for an S x S input (224 or 336)."""
    if image_size not in PATCH_SIZE:
        raise ValueError(f"image_size must be one of {sorted(PATCH_SIZE)}, not {image_size}")
    return PATCH_SIZE[image_size]


def _normal(rng, shape, scale, offset=0.0):
    """float32 samples offset + scale * N(0, 1)."""
    return (offset + scale * rng.standard_normal(shape)).astype(np.float32)


def _text_weights(rng):
    """Seeded weights of the text branch, by initializer name."""
    return {
        "token_embedding": _normal(rng, (VOCAB, WIDTH), 1.0),
        "text_position": _normal(rng, (CONTEXT, WIDTH), 0.1),
        "text_ln_scale": _normal(rng, WIDTH, 0.1, 1.0),
        "text_ln_bias": _normal(rng, WIDTH, 0.1),
        "text_projection": _normal(rng, (WIDTH, EMBED_DIM), 1.0 / np.sqrt(WIDTH)),
    }


def _image_weights(rng, image_size):
    """Seeded weights of the image branch for S x S inputs, by initializer name."""
    patch = _patch_size(image_size)
    tokens = (image_size // patch) ** 2
    return {
        "patch_weight": _normal(rng, (WIDTH, 3, patch, patch), 1.0 / np.sqrt(3 * patch * patch)),
        "patch_bias": _normal(rng, WIDTH, 0.1),
        "image_position": _normal(rng, (tokens, WIDTH), 0.1),
        "image_ln_scale": _normal(rng, WIDTH, 0.1, 1.0),
        "image_ln_bias": _normal(rng, WIDTH, 0.05),
        "image_projection": _normal(rng, (WIDTH, EMBED_DIM), 2.0 / np.sqrt(WIDTH)),
    }


def _weights(seed, image_size):
    """(image, text) weights from one seeded generator; text first, so it does not depend on S."""
    rng = np.random.default_rng(seed)
    text = _text_weights(rng)
    return _image_weights(rng, image_size), text


# ---------------------------------------------------------------- graph


def _image_nodes(pixels, image_size):
    """Nodes of the image branch, from the input named `pixels` to "image_embeds"."""
    patch = _patch_size(image_size)
    return [
        helper.make_node(
            "Conv",
            [pixels, "patch_weight", "patch_bias"],
            ["image_patches"],
            kernel_shape=[patch, patch],
            strides=[patch, patch],
        ),
        helper.make_node("Reshape", ["image_patches", "image_token_shape"], ["image_wt"]),
        helper.make_node("Transpose", ["image_wt"], ["image_tw"], perm=[0, 2, 1]),
        helper.make_node("Add", ["image_tw", "image_position"], ["image_tokens"]),
        _layer_norm_node("image_tokens", "image_ln", "image_normed"),
        helper.make_node("ReduceMean", ["image_normed"], ["image_pooled"], axes=[1], keepdims=0),
        helper.make_node("Tanh", ["image_pooled"], ["image_features"]),
        helper.make_node("MatMul", ["image_features", "image_projection"], ["image_embeds"]),
    ]


def _text_nodes(ids, text_dtype, mask=None):
    """Nodes of the text branch, from the ids input `ids` (and `mask`) to "text_embeds"."""
    nodes = []
    if text_dtype == "int32":
        nodes.append(helper.make_node("Cast", [ids], ["text_ids64"], to=TensorProto.INT64))
        ids = "text_ids64"
    nodes += [
        helper.make_node("Gather", ["token_embedding", ids], ["text_gathered"], axis=0),
        helper.make_node("Add", ["text_gathered", "text_position"], ["text_tokens"]),
    ]
    tokens = "text_tokens"
    if mask is not None:
        nodes += [
            helper.make_node("Cast", [mask], ["text_mask_float"], to=TensorProto.FLOAT),
            helper.make_node("Unsqueeze", ["text_mask_float", "text_mask_axes"], ["text_mask3"]),
            helper.make_node("Mul", [tokens, "text_mask3"], ["text_masked"]),
        ]
        tokens = "text_masked"
    return nodes + [
        helper.make_node("CumSum", [tokens, "text_token_axis"], ["text_causal"]),
        _layer_norm_node("text_causal", "text_ln", "text_normed"),
        helper.make_node("ArgMax", [ids], ["text_end"], axis=1, keepdims=1),
        helper.make_node("GatherND", ["text_normed", "text_end"], ["text_features"], batch_dims=1),
        helper.make_node("MatMul", ["text_features", "text_projection"], ["text_embeds"]),
    ]


def _layer_norm_node(x, prefix, out):
    """LayerNormalization over the last axis with `prefix`_scale and `prefix`_bias."""
    return helper.make_node(
        "LayerNormalization",
        [x, f"{prefix}_scale", f"{prefix}_bias"],
        [out],
        axis=-1,
        epsilon=LN_EPSILON,
    )


def _constants(*names):
    """The shape/axis constants of the given names, as initializers by name."""
    constants = {
        "image_token_shape": np.array([0, WIDTH, -1], dtype=np.int64),
        "text_token_axis": np.array(1, dtype=np.int64),
        "text_mask_axes": np.array([-1], dtype=np.int64),
    }
    return {name: constants[name] for name in names}


def _value_info(name, elem_type, shape):
    """A tensor value info (strings in `shape` are symbolic dims)."""
    return helper.make_tensor_value_info(name, elem_type, shape)


def _model(name, nodes, inputs, outputs, tensors):
    """An opset-17 model of `nodes` with `tensors` (name -> array) as initializers."""
    initializers = [numpy_helper.from_array(array, name=key) for key, array in tensors.items()]
    graph = helper.make_graph(nodes, name, inputs, outputs, initializer=initializers)
    return helper.make_model(
        graph,
        producer_name="atlas-bench tests/engine/clip/clip_models.py",
        opset_imports=[helper.make_opsetid("", OPSET)],
        ir_version=IR_VERSION,
    )


def _save(model, path):
    """Write `model` to `path` atomically, after onnx's full check of the written file."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path) or ".", suffix=".onnx.tmp")
    os.close(fd)
    try:
        onnx.save(model, tmp)
        onnx.checker.check_model(tmp, full_check=True)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    return os.path.abspath(path)


# ---------------------------------------------------------------- builders


def build_separate(out_dir, image_size=224, seed=0, text_dtype="int32"):
    """Write image.onnx and text.onnx into out_dir; return {"image": path, "text": path}."""
    image_weights, text_weights = _weights(seed, image_size)
    pixels = _value_info("image", TensorProto.FLOAT, ["batch", 3, image_size, image_size])
    ids = _value_info("text", TEXT_DTYPES[text_dtype], ["batch", CONTEXT])
    image = _model(
        "clip_image",
        _image_nodes("image", image_size),
        [pixels],
        [_value_info("image_embeds", TensorProto.FLOAT, ["batch", EMBED_DIM])],
        {**image_weights, **_constants("image_token_shape")},
    )
    text = _model(
        "clip_text",
        _text_nodes("text", text_dtype),
        [ids],
        [_value_info("text_embeds", TensorProto.FLOAT, ["batch", EMBED_DIM])],
        {**text_weights, **_constants("text_token_axis")},
    )
    return {
        "image": _save(image, os.path.join(out_dir, "image.onnx")),
        "text": _save(text, os.path.join(out_dir, "text.onnx")),
    }


def build_combined(out_dir, image_size=224, seed=0):
    """Write combined.onnx (Hugging Face layout) into out_dir; return its path."""
    inputs = [
        _value_info("input_ids", TensorProto.INT64, ["text_batch", CONTEXT]),
        _value_info("attention_mask", TensorProto.INT64, ["text_batch", CONTEXT]),
        _value_info("pixel_values", TensorProto.FLOAT, ["image_batch", 3, image_size, image_size]),
    ]
    outputs = [
        _value_info("text_embeds", TensorProto.FLOAT, ["text_batch", EMBED_DIM]),
        _value_info("image_embeds", TensorProto.FLOAT, ["image_batch", EMBED_DIM]),
    ]
    nodes = _text_nodes("input_ids", "int64", mask="attention_mask")
    nodes += _image_nodes("pixel_values", image_size)
    image_weights, text_weights = _weights(seed, image_size)
    constants = _constants("image_token_shape", "text_token_axis", "text_mask_axes")
    tensors = {**text_weights, **image_weights, **constants}
    model = _model("clip_combined", nodes, inputs, outputs, tensors)
    return _save(model, os.path.join(out_dir, "combined.onnx"))


def build_misfit(out_dir):
    """Write misfit.onnx ("features" float [N,5], "flags" bool [N] -> "score" [N]); return path."""
    inputs = [
        _value_info("features", TensorProto.FLOAT, ["batch", 5]),
        _value_info("flags", TensorProto.BOOL, ["batch"]),
    ]
    nodes = [
        helper.make_node("MatMul", ["features", "misfit_weight"], ["misfit_raw"]),
        helper.make_node("Cast", ["flags"], ["misfit_gate"], to=TensorProto.FLOAT),
        helper.make_node("Mul", ["misfit_raw", "misfit_gate"], ["score"]),
    ]
    tensors = {"misfit_weight": np.linspace(-1.0, 1.0, 5, dtype=np.float32)}
    outputs = [_value_info("score", TensorProto.FLOAT, ["batch"])]
    model = _model("misfit", nodes, inputs, outputs, tensors)
    return _save(model, os.path.join(out_dir, "misfit.onnx"))


# ---------------------------------------------------------------- numpy forward


def _load(model_path):
    """The model's initializers as float64/int64 arrays by name, and its input names."""
    model = onnx.load(model_path)
    tensors = {t.name: numpy_helper.to_array(t) for t in model.graph.initializer}
    weights = {k: v.astype(np.float64) if v.dtype.kind == "f" else v for k, v in tensors.items()}
    return weights, {i.name for i in model.graph.input}


def _layer_norm(x, scale, bias):
    """Layer norm over the last axis (population variance, epsilon LN_EPSILON)."""
    centred = x - x.mean(axis=-1, keepdims=True)
    variance = (centred**2).mean(axis=-1, keepdims=True)
    return centred / np.sqrt(variance + LN_EPSILON) * scale + bias


def image_embeds(model_path, pixels):
    """numpy float64 forward of the image branch: pixels [N,3,S,S] -> embeddings [N,D]."""
    w, _ = _load(model_path)
    pixels = np.asarray(pixels, dtype=np.float64)
    n, channels, size, _ = pixels.shape
    patch = w["patch_weight"].shape[-1]
    grid = size // patch
    if grid * patch != size or grid * grid != w["image_position"].shape[0]:
        raise ValueError(f"pixels of size {size} do not fit the model's patch grid")
    patches = pixels.reshape(n, channels, grid, patch, grid, patch)
    patches = patches.transpose(0, 2, 4, 1, 3, 5).reshape(n, grid * grid, -1)
    kernel = w["patch_weight"].reshape(w["patch_weight"].shape[0], -1)
    tokens = patches @ kernel.T + w["patch_bias"] + w["image_position"]
    normed = _layer_norm(tokens, w["image_ln_scale"], w["image_ln_bias"])
    return np.tanh(normed.mean(axis=1)) @ w["image_projection"]


def text_embeds(model_path, ids):
    """numpy float64 forward of the text branch: ids [N,77] -> embeddings [N,D]."""
    w, inputs = _load(model_path)
    ids = np.asarray(ids, dtype=np.int64)
    end = ids.argmax(axis=1)
    tokens = w["token_embedding"][ids] + w["text_position"]
    if "attention_mask" in inputs:  # the mask the self-test feeds: 1 up to the end token
        tokens *= (np.arange(ids.shape[1]) <= end[:, None])[..., None]
    normed = _layer_norm(np.cumsum(tokens, axis=1), w["text_ln_scale"], w["text_ln_bias"])
    return normed[np.arange(len(ids)), end] @ w["text_projection"]


# ---------------------------------------------------------------- self-test


def _layout(session):
    """Which layout ("image", "text", "combined" or None) an onnxruntime session's inputs fit."""
    inputs = {i.name: i for i in session.get_inputs()}
    if set(inputs) == {"input_ids", "attention_mask", "pixel_values"}:
        return "combined"
    if list(inputs) == ["image"] and inputs["image"].type == "tensor(float)":
        return "image" if len(inputs["image"].shape) == 4 else None
    if list(inputs) == ["text"] and inputs["text"].type in ("tensor(int32)", "tensor(int64)"):
        return "text" if len(inputs["text"].shape) == 2 else None
    return None


def _session(path):
    """A single-threaded onnxruntime CPU session of the model at `path`."""
    import onnxruntime

    options = onnxruntime.SessionOptions()
    options.intra_op_num_threads = 1
    options.inter_op_num_threads = 1
    return onnxruntime.InferenceSession(path, options, providers=["CPUExecutionProvider"])


def _test_pixels(rng, image_size, n=3):
    """CLIP-normalised random pixels, float32 [n,3,S,S]."""
    raw = rng.random((n, 3, image_size, image_size))
    return ((raw - CLIP_MEAN[:, None, None]) / CLIP_STD[:, None, None]).astype(np.float32)


def _test_ids(rng, lengths=(5, 19)):
    """CLIP-like token rows (start, random ids, end, zeros) of the given inner lengths."""
    rows = np.zeros((len(lengths), CONTEXT), dtype=np.int64)
    for row, length in zip(rows, lengths):
        row[0] = START_TOKEN
        row[1 : length + 1] = rng.integers(1, START_TOKEN, size=length)
        row[length + 1] = END_TOKEN
    return rows


def _distinct(embeds):
    """Smallest pairwise distance between rows, relative to the largest row norm."""
    gaps = [np.linalg.norm(a - b) for i, a in enumerate(embeds) for b in embeds[i + 1 :]]
    return min(gaps) / np.linalg.norm(embeds, axis=1).max()


class _Checks:
    """Collects named max-abs errors and boolean checks, prints them, and tracks failure."""

    def __init__(self):
        self.failed = False

    def error(self, name, got, want):
        """Record max |got - want| under `name`; fail if above TOLERANCE."""
        err = float(np.abs(np.asarray(got, np.float64) - want).max())
        self._report(name, f"max abs error {err:.3e}", err <= TOLERANCE)

    def check(self, name, detail, ok):
        """Record a boolean check."""
        self._report(name, detail, ok)

    def _report(self, name, detail, ok):
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {detail}")
        self.failed |= not ok


def _check_separate(checks, paths, label, pixels, ids, text_dtype):
    """Compare the separate models' numpy forward with onnxruntime; return both embeddings."""
    image, text = _session(paths["image"]), _session(paths["text"])
    checks.check(f"{label} layouts", f"{_layout(image)}, {_layout(text)}",
                 (_layout(image), _layout(text)) == ("image", "text"))
    want_image = image_embeds(paths["image"], pixels)
    want_text = text_embeds(paths["text"], ids)
    checks.error(f"{label} image", image.run(None, {"image": pixels})[0], want_image)
    feed = {"text": ids.astype(np.dtype(text_dtype))}
    checks.error(f"{label} text", text.run(None, feed)[0], want_text)
    return want_image, want_text


def _check_combined(checks, path, label, pixels, ids):
    """Compare the combined model's numpy forward with onnxruntime; return both embeddings."""
    session = _session(path)
    checks.check(f"{label} layout", _layout(session), _layout(session) == "combined")
    mask = (np.arange(CONTEXT) <= ids.argmax(axis=1)[:, None]).astype(np.int64)
    feed = {"input_ids": ids, "attention_mask": mask, "pixel_values": pixels}
    got = dict(zip([o.name for o in session.get_outputs()], session.run(None, feed)))
    want_image, want_text = image_embeds(path, pixels), text_embeds(path, ids)
    checks.error(f"{label} image", got["image_embeds"], want_image)
    checks.error(f"{label} text", got["text_embeds"], want_text)
    return want_image, want_text


def _check_misfit(checks, path):
    """The misfit model runs in onnxruntime and its inputs fit no layout."""
    session = _session(path)
    feed = {"features": np.ones((2, 5), np.float32), "flags": np.array([True, False])}
    shape = session.run(None, feed)[0].shape
    checks.check("misfit", f"output shape {shape}, layout {_layout(session)}",
                 shape == (2,) and _layout(session) is None)


def self_test():
    """Build every model in a temp dir, check numpy vs onnxruntime; return an exit code."""
    checks, rng = _Checks(), np.random.default_rng(1234)
    ids = _test_ids(rng)
    with tempfile.TemporaryDirectory() as tmp:
        for size in sorted(PATCH_SIZE):
            pixels = _test_pixels(rng, size)
            combined = _check_combined(
                checks, build_combined(tmp, size), f"combined {size}", pixels, ids
            )
            for dtype in TEXT_DTYPES:
                paths = build_separate(os.path.join(tmp, f"{size}-{dtype}"), size, 0, dtype)
                separate = _check_separate(
                    checks, paths, f"separate {size} {dtype}", pixels, ids, dtype
                )
                gap = max(float(np.abs(a - b).max()) for a, b in zip(separate, combined))
                checks.check(f"separate {size} {dtype} = combined", f"{gap:.1e}", gap == 0.0)
            for name, embeds in zip(("image", "text"), combined):
                gap = _distinct(embeds)
                checks.check(f"{size} {name} embeddings distinct",
                             f"min relative gap {gap:.2f}, max |x| {np.abs(embeds).max():.2f}",
                             gap > 0.2)
        _check_misfit(checks, build_misfit(tmp))
    print("self-test", "FAILED" if checks.failed else "passed")
    return 1 if checks.failed else 0


def main(argv=None):
    """CLI: --self-test, or --out DIR to write all models and print their paths as JSON."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--self-test", action="store_true", help="numpy forward vs onnxruntime")
    mode.add_argument("--out", help="directory to write the models into")
    parser.add_argument("--size", type=int, default=224, choices=sorted(PATCH_SIZE))
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.self_test:
        return self_test()
    paths = build_separate(args.out, args.size, args.seed)
    paths["combined"] = build_combined(args.out, args.size, args.seed)
    paths["misfit"] = build_misfit(args.out)
    print(json.dumps(paths, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
