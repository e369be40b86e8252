#!/usr/bin/env python3
"""Exports a Hugging Face transformers CLIPModel to ONNX in one of the two layouts atlas-bench's
CLIP scorer accepts (run it in the venv scripts/setup_export.sh makes):

  combined  combined.onnx: input_ids int64 [text_batch, 77], attention_mask int64 [text_batch, 77],
            pixel_values float32 [image_batch, 3, S, S]
            -> text_embeds float32 [text_batch, D], image_embeds float32 [image_batch, D]
  separate  image.onnx: pixel_values float32 [batch, 3, S, S] -> image_embeds float32 [batch, D]
            text.onnx:  input_ids int64 [batch, 77]           -> text_embeds float32 [batch, D]

The embeddings are the projected pooled outputs, what CLIPModel.get_image_features and
get_text_features return (not normalised: the scorer takes the cosine). S is fixed (the checkpoint's
vision_config.image_size: 336 for openai/clip-vit-large-patch14-336, 224 for most others); the
batch axes are dynamic, text_batch and image_batch separately. The context is CLIP's fixed 77 ids.

    python scripts/export_clip.py --model openai/clip-vit-large-patch14-336 --layout combined --out DIR
    python scripts/export_clip.py --tiny-random --image-size 336 --layout separate --out DIR

--model takes a Hub name (downloaded, or from the local Hugging Face cache) or a local directory
written by save_pretrained. --tiny-random builds instead a small randomly initialised CLIPModel
(seeded; 2 layers, 2 heads, widths 32-64, CLIP's vocabulary size and 77 positions), so that the
export path can be tried without downloading anything; --save-pretrained DIR keeps that model
(or the loaded one) for a reference forward pass. After exporting, the files are checked with
ONNX Runtime against the PyTorch model at batch sizes other than those traced (--no-verify skips
it). Every file is written under a temporary name and moved into place with os.replace; the paths
written are printed as JSON on stdout.
"""

import argparse
import json
import os
import shutil
import sys
import tempfile

CONTEXT = 77  # CLIP's text context length
VOCAB = 49408  # CLIP's vocabulary size
START_TOKEN = 49406
END_TOKEN = 49407
DEFAULT_MODEL = "openai/clip-vit-large-patch14-336"
VERIFY_TOLERANCE = 1e-4  # relative to the largest |embedding| of the PyTorch model


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", default=DEFAULT_MODEL,
                   help=f"Hub name or local directory of a CLIPModel (default {DEFAULT_MODEL})")
    p.add_argument("--layout", choices=("combined", "separate"), required=True)
    p.add_argument("--out", required=True, help="output directory (created if missing)")
    p.add_argument("--opset", type=int, default=17, help="ONNX opset (default 17)")
    p.add_argument("--tiny-random", action="store_true",
                   help="export a small randomly initialised CLIPModel instead of --model")
    p.add_argument("--image-size", type=int, default=224, choices=(224, 336),
                   help="--tiny-random only: the image side S (default 224)")
    p.add_argument("--patch-size", type=int, default=None,
                   help="--tiny-random only: the patch size (default S / 7: 32 at 224, 48 at 336)")
    p.add_argument("--seed", type=int, default=0, help="--tiny-random only: torch.manual_seed (default 0)")
    p.add_argument("--save-pretrained", metavar="DIR",
                   help="also write the PyTorch model with save_pretrained to DIR")
    p.add_argument("--no-verify", action="store_true",
                   help="skip the ONNX Runtime check of the exported files against PyTorch")
    args = p.parse_args(argv)
    if not args.tiny_random and (args.patch_size is not None):
        p.error("--patch-size applies to --tiny-random only")
    return args


# ---------------------------------------------------------------- the PyTorch model


def tiny_random_model(image_size, patch_size, seed):
    """A small CLIPModel with random weights from torch.manual_seed(seed)."""
    import torch
    from transformers import CLIPConfig, CLIPModel

    patch = patch_size or image_size // 7
    text = dict(vocab_size=VOCAB, hidden_size=32, intermediate_size=64, num_hidden_layers=2,
                num_attention_heads=2, max_position_embeddings=CONTEXT, bos_token_id=START_TOKEN,
                eos_token_id=END_TOKEN, pad_token_id=0)
    vision = dict(hidden_size=48, intermediate_size=64, num_hidden_layers=2, num_attention_heads=2,
                  image_size=image_size, patch_size=patch, num_channels=3)
    config = CLIPConfig(text_config=text, vision_config=vision, projection_dim=40)
    torch.manual_seed(seed)
    return CLIPModel._from_config(config, attn_implementation="eager").eval()


def load_model(name):
    """The CLIPModel `name` (Hub name or local directory), in float32, eager attention."""
    import torch
    from transformers import CLIPModel

    return CLIPModel.from_pretrained(name, torch_dtype=torch.float32, attn_implementation="eager").eval()


def _pooled(out):
    """get_*_features' result: a tensor (transformers 4) or an output whose pooler_output it is (5)."""
    return out if hasattr(out, "shape") else out.pooler_output


def image_features(model, pixel_values):
    return _pooled(model.get_image_features(pixel_values=pixel_values))


def text_features(model, input_ids, attention_mask=None):
    return _pooled(model.get_text_features(input_ids=input_ids, attention_mask=attention_mask))


def _wrappers(model):
    """torch modules with plain tensor inputs and outputs for each exported graph."""
    import torch

    class Image(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.clip = model

        def forward(self, pixel_values):
            return image_features(self.clip, pixel_values)

    class Text(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.clip = model

        def forward(self, input_ids):
            return text_features(self.clip, input_ids)

    class Combined(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.clip = model

        def forward(self, input_ids, attention_mask, pixel_values):
            return (text_features(self.clip, input_ids, attention_mask), image_features(self.clip, pixel_values))

    return Image().eval(), Text().eval(), Combined().eval()


# ---------------------------------------------------------------- example inputs


def example_tokens(batch, seed):
    """`batch` rows of 77 ids as CLIP's tokenizer lays them out: start, words, end, 0 padding;
    and the mask that is 1 up to and including the end token. Rows have different lengths."""
    import torch

    g = torch.Generator().manual_seed(seed)
    ids = torch.zeros(batch, CONTEXT, dtype=torch.int64)
    mask = torch.zeros(batch, CONTEXT, dtype=torch.int64)
    for r in range(batch):
        n = 3 + (5 * r + seed) % 20
        ids[r, 0] = START_TOKEN
        ids[r, 1:n + 1] = torch.randint(256, START_TOKEN, (n,), generator=g)
        ids[r, n + 1] = END_TOKEN
        mask[r, :n + 2] = 1
    return ids, mask


def example_pixels(batch, side, seed):
    import torch

    g = torch.Generator().manual_seed(seed)
    return torch.randn(batch, 3, side, side, generator=g)


# ---------------------------------------------------------------- export


def _export(module, args, path, input_names, output_names, dynamic_axes, opset):
    """torch.onnx.export (the TorchScript exporter, which takes dynamic_axes) into a temporary
    directory beside `path`, then os.replace into place: external data files first, if any, and the
    .onnx last."""
    import torch

    out_dir = os.path.dirname(os.path.abspath(path))
    tmp = tempfile.mkdtemp(prefix="." + os.path.basename(path) + ".", dir=out_dir)
    try:
        tmp_path = os.path.join(tmp, os.path.basename(path))
        with torch.no_grad():
            torch.onnx.export(module, args, tmp_path, input_names=input_names, output_names=output_names,
                              dynamic_axes=dynamic_axes, opset_version=opset, do_constant_folding=True,
                              dynamo=False)
        written = []
        for name in sorted(os.listdir(tmp)):
            if name != os.path.basename(path):
                os.replace(os.path.join(tmp, name), os.path.join(out_dir, name))
                written.append(os.path.join(out_dir, name))
        os.replace(tmp_path, path)
        return [path] + written
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def export(model, layout, out, opset):
    """Writes the layout's files into `out`; returns {role: path} and the list of every file written."""
    side = int(model.config.vision_config.image_size)
    image, text, combined = _wrappers(model)
    # Traced at batch sizes 2 and 3 (checked afterwards at others), so that no size is mistaken
    # for a constant and the two batch axes are not tied.
    ids, mask = example_tokens(2, seed=1)
    pixels = example_pixels(3, side, seed=2)
    paths, files = {}, []
    if layout == "combined":
        paths["combined"] = os.path.join(out, "combined.onnx")
        files += _export(combined, (ids, mask, pixels), paths["combined"],
                         ["input_ids", "attention_mask", "pixel_values"], ["text_embeds", "image_embeds"],
                         {"input_ids": {0: "text_batch"}, "attention_mask": {0: "text_batch"},
                          "pixel_values": {0: "image_batch"}, "text_embeds": {0: "text_batch"},
                          "image_embeds": {0: "image_batch"}}, opset)
    else:
        paths["image"] = os.path.join(out, "image.onnx")
        files += _export(image, (pixels,), paths["image"], ["pixel_values"], ["image_embeds"],
                         {"pixel_values": {0: "batch"}, "image_embeds": {0: "batch"}}, opset)
        paths["text"] = os.path.join(out, "text.onnx")
        files += _export(text, (ids,), paths["text"], ["input_ids"], ["text_embeds"],
                         {"input_ids": {0: "batch"}, "text_embeds": {0: "batch"}}, opset)
    return paths, files


# ---------------------------------------------------------------- verification


def verify(model, layout, paths):
    """Runs the exported files in ONNX Runtime at batch sizes 1 and 4 (text) and 1 and 5 (images)
    against the PyTorch model; returns the largest error relative to the largest |embedding|."""
    import numpy as np
    import onnxruntime as ort
    import torch

    side = int(model.config.vision_config.image_size)
    worst = 0.0

    def compare(got, want):
        nonlocal worst
        want = want.detach().numpy()
        if got.shape != want.shape:
            raise RuntimeError(f"ONNX output shape {got.shape}, PyTorch {want.shape}")
        worst = max(worst, float(np.abs(got - want).max() / max(np.abs(want).max(), 1e-30)))

    def session(path):
        return ort.InferenceSession(path, providers=["CPUExecutionProvider"])

    sessions = {role: session(p) for role, p in paths.items()}
    for n_text, n_image in ((1, 5), (4, 1)):
        ids, mask = example_tokens(n_text, seed=10 + n_text)
        pixels = example_pixels(n_image, side, seed=20 + n_image)
        with torch.no_grad():
            want_text = text_features(model, ids, mask)
            want_image = image_features(model, pixels)
        if layout == "combined":
            got_text, got_image = sessions["combined"].run(
                ["text_embeds", "image_embeds"],
                {"input_ids": ids.numpy(), "attention_mask": mask.numpy(), "pixel_values": pixels.numpy()})
        else:
            got_text = sessions["text"].run(["text_embeds"], {"input_ids": ids.numpy()})[0]
            got_image = sessions["image"].run(["image_embeds"], {"pixel_values": pixels.numpy()})[0]
        compare(got_text, want_text)
        compare(got_image, want_image)
    return worst


# ---------------------------------------------------------------- main


def _save_pretrained(model, directory):
    """save_pretrained into a temporary directory, then moved into place (replacing an older one)."""
    directory = os.path.abspath(directory)
    parent = os.path.dirname(directory)
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="." + os.path.basename(directory) + ".", dir=parent)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # mkdtemp's 0700 would outlive the rename
    try:
        model.save_pretrained(tmp)
        if os.path.isdir(directory):
            old = tempfile.mkdtemp(prefix="." + os.path.basename(directory) + ".old.", dir=parent)
            os.replace(directory, os.path.join(old, "model"))
            os.replace(tmp, directory)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, directory)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return directory


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        import torch  # noqa: F401
        import transformers
        transformers.utils.logging.disable_progress_bar()
    except ImportError as e:
        print(f"export_clip: needs torch and transformers ({e}); bash scripts/setup_export.sh makes a venv "
              "with them", file=sys.stderr)
        return 2
    if args.tiny_random:
        model = tiny_random_model(args.image_size, args.patch_size, args.seed)
        source = f"tiny-random (seed {args.seed}, S {args.image_size})"
    else:
        model = load_model(args.model)
        source = args.model
    os.makedirs(args.out, exist_ok=True)
    print(f"export_clip: exporting {source} ({args.layout}, opset {args.opset}, S "
          f"{model.config.vision_config.image_size}, D {model.config.projection_dim}) with torch "
          f"{torch.__version__}, transformers {transformers.__version__}", file=sys.stderr)
    paths, files = export(model, args.layout, os.path.abspath(args.out), args.opset)
    result = {"layout": args.layout, "model": source, "image_size": int(model.config.vision_config.image_size),
              "embed_dim": int(model.config.projection_dim), "opset": args.opset, "files": paths}
    if len(files) > len(paths):
        result["external_data"] = [f for f in files if f not in paths.values()]
    if not args.no_verify:
        error = verify(model, args.layout, paths)
        result["verify_max_relative_error"] = error
        if error > VERIFY_TOLERANCE:
            print(json.dumps(result, indent=1))
            print(f"export_clip: ONNX Runtime differs from PyTorch by {error:.2e} (relative), above "
                  f"{VERIFY_TOLERANCE:.0e}", file=sys.stderr)
            return 1
    if args.save_pretrained:
        result["pretrained"] = _save_pretrained(model, args.save_pretrained)
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
