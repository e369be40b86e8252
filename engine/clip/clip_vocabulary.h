// CLIP's byte-level BPE vocabulary (bpe_simple_vocab_16e6.txt.gz): the byte alphabet, the merges
// in rank order and the token ids they give. The file is not part of the project: it is read at
// run time from where scripts/setup.sh put it.
#pragma once

#include <array>
#include <string>
#include <unordered_map>

namespace atlas {

/// The vocabulary of CLIP's tokenizer.
struct ClipVocabulary {
  std::array<std::string, 256> byte_symbol;         ///< UTF-8 of the code point that stands for each byte
  std::unordered_map<std::string, int> ids;         ///< symbol (a "</w>" suffix ends a word) -> token id
  std::unordered_map<std::string, int> merge_rank;  ///< "left right" -> rank (lower merges first)

  /// Reads a gzip-compressed merges file; throws std::runtime_error naming `path` when it cannot
  /// be read or does not hold CLIP's 48894 merges.
  static ClipVocabulary load(const std::string& path);
};

/// Where the vocabulary is looked for: $ATLAS_CLIP_VOCAB, else
/// ${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}/clip/bpe_simple_vocab_16e6.txt.gz.
std::string default_clip_vocabulary_path();

}  // namespace atlas
