// CLIP's tokenizer: cleaned text, pre-tokens, byte-level BPE, the 77 ids a text encoder reads.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/clip/clip_vocabulary.h"

namespace atlas {

/// Text to CLIP token ids.
class ClipTokenizer {
 public:
  static constexpr int kStart = 49406;  ///< <|startoftext|>
  static constexpr int kEnd = 49407;    ///< <|endoftext|>
  static constexpr int kContext = 77;   ///< ids per prompt

  /// Reads the vocabulary at `vocabulary_path` (default_clip_vocabulary_path() when empty).
  explicit ClipTokenizer(const std::string& vocabulary_path = "");

  /// The BPE ids of `text` (UTF-8), without the start and end tokens.
  std::vector<int> encode(std::string_view text) const;

  /// kContext ids: start, encode(text), end, then zeros; a longer prompt is cut to kContext ids
  /// whose last is the end token.
  std::vector<int64_t> tokenize(std::string_view text) const;

  /// The file the vocabulary was read from.
  const std::string& vocabulary_path() const { return path_; }

 private:
  /// The BPE symbols of one pre-token whose bytes are already mapped to the byte alphabet.
  std::vector<std::string> merge(std::vector<std::string> word) const;

  std::string path_;
  ClipVocabulary vocab_;
};

}  // namespace atlas
