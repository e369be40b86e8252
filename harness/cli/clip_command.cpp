#include "harness/cli/clip_command.h"

#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "engine/clip/clip_model.h"
#include "engine/clip/clip_score.h"
#include "engine/clip/clip_tokenizer.h"
#include "engine/image/oiio_library.h"
#include "engine/io/json_text.h"
#include "engine/render/render_views.h"
#include "harness/cli/argument_checks.h"
#include "harness/cli/exit_status.h"

namespace atlas {

std::function<int()> add_clip_score_command(CLI::App& app) {
  struct Args {
    std::string prompt, dir, model, image_model, text_model, vocab;
    std::vector<std::string> files;
    int threads = 1, batch = 8;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "clip-score",
      "Print, as JSON, the CLIP score of PROMPT over images: 100 * cos(image embedding, text embedding) per image "
      "and the mean (the paper's appendix definition). The model is your ONNX export of CLIP (scripts/export_clip.md): "
      "--clip-model for one combined model (inputs input_ids, attention_mask, pixel_values; outputs text_embeds, "
      "image_embeds), or --clip-image-model with --clip-text-model for separate encoders. Images are resized as "
      "the reference does (Pillow bicubic, shorter side to the model's S, centre crop).");
  cmd->add_option("--prompt", a->prompt, "the text prompt")->required();
  cmd->add_option("images", a->files, "image files (PNG, JPEG; alpha is dropped)");
  cmd->add_option("--views", a->dir,
                  "a folder of images instead: its rgb_*.png (what `render` writes), else every .png/.jpg")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--clip-model", a->model, "combined CLIP model (.onnx)")->check(CLI::ExistingFile);
  cmd->add_option("--clip-image-model", a->image_model, "CLIP image encoder (.onnx): float [N,3,S,S] -> [N,D]")
      ->check(CLI::ExistingFile);
  cmd->add_option("--clip-text-model", a->text_model, "CLIP text encoder (.onnx): int [N,77] -> [N,D]")
      ->check(CLI::ExistingFile);
  cmd->add_option("--clip-threads", a->threads, "ONNX Runtime intra-op threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--clip-batch", a->batch, "images per model call")->check(CLI::Range(1, 4096))->capture_default_str();
  cmd->add_option("--clip-vocab", a->vocab,
                  "CLIP's BPE vocabulary (default: where scripts/setup.sh put it, or $ATLAS_CLIP_VOCAB)")
      ->check(CLI::ExistingFile);
  return when_parsed(cmd, "clip-score", [=] {
    if (a->dir.empty() == a->files.empty())
      throw std::invalid_argument("give image files or --views DIR (one of them)");
    if (!clip_runtime_built())
      throw std::runtime_error("this build has no ONNX Runtime, so no CLIP: run scripts/setup.sh, then rebuild");
    const std::vector<std::string> files = a->dir.empty() ? a->files : view_images(a->dir);
    const ClipTokenizer tokenizer(a->vocab);
    const ClipModel model({a->model, a->image_model, a->text_model}, {a->threads});
    std::vector<Image8> views;
    for (const auto& f : files) views.push_back(oiio_read_rgb8(f));
    const std::vector<int64_t> tokens = tokenizer.tokenize(a->prompt);
    const ClipScores s = clip_scores(model, tokens, views, a->batch);
    nlohmann::json out = {{"prompt", a->prompt},
                          {"layout", model.layout()},
                          {"image_size", model.image_size()},
                          {"onnxruntime", clip_runtime_version()},
                          {"tokens", tokens},
                          {"mean", s.mean}};
    for (size_t i = 0; i < files.size(); ++i) out["views"].push_back({{"file", files[i]}, {"score", s.per_view[i]}});
    std::cout << json_text(out) << "\n";
  });
}

std::function<int()> add_clip_tokenize_command(CLI::App& app) {
  struct Args {
    std::string text, vocab, lines;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("clip-tokenize",
                         "Print the 77 CLIP token ids of TEXT on one line, space-separated: start token 49406, the "
                         "byte-level BPE ids, end token 49407, zeros (a longer text is cut, keeping the end token).");
  cmd->add_option("text", a->text, "the text (UTF-8)");
  cmd->add_option("--lines", a->lines, "a UTF-8 file instead: each line is a text, and gets its line of ids");
  cmd->add_option("--clip-vocab", a->vocab,
                  "CLIP's BPE vocabulary (default: where scripts/setup.sh put it, or $ATLAS_CLIP_VOCAB)")
      ->check(CLI::ExistingFile);
  return when_parsed(cmd, "clip-tokenize", [=] {
    const bool has_text = cmd->count("text") > 0;
    if (has_text == !a->lines.empty()) throw std::invalid_argument("give TEXT or --lines FILE (one of them)");
    const ClipTokenizer tokenizer(a->vocab);
    auto print = [&](const std::string& text) {
      const std::vector<int64_t> ids = tokenizer.tokenize(text);
      for (size_t i = 0; i < ids.size(); ++i) std::cout << (i ? " " : "") << ids[i];
      std::cout << "\n";
    };
    if (a->lines.empty()) return print(a->text);
    std::ifstream in(a->lines, std::ios::binary);
    if (!in) throw std::invalid_argument("--lines " + a->lines + ": cannot be read");
    size_t number = 0;
    for (std::string line; std::getline(in, line);) {
      ++number;
      try {
        print(line);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(a->lines + ":" + std::to_string(number) + ": " + e.what());
      }
    }
  });
}

}  // namespace atlas
