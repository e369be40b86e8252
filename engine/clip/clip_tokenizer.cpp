#include "engine/clip/clip_tokenizer.h"

#include <limits>
#include <stdexcept>

#include "engine/clip/clip_text.h"

namespace atlas {

ClipTokenizer::ClipTokenizer(const std::string& vocabulary_path)
    : path_(vocabulary_path.empty() ? default_clip_vocabulary_path() : vocabulary_path),
      vocab_(ClipVocabulary::load(path_)) {}

std::vector<std::string> ClipTokenizer::merge(std::vector<std::string> word) const {
  for (;;) {
    if (word.size() < 2) break;
    int best = std::numeric_limits<int>::max();
    size_t at = 0;
    for (size_t i = 0; i + 1 < word.size(); ++i) {
      const auto it = vocab_.merge_rank.find(word[i] + " " + word[i + 1]);
      if (it != vocab_.merge_rank.end() && it->second < best) best = it->second, at = i;
    }
    if (best == std::numeric_limits<int>::max()) break;
    const std::string first = word[at], second = word[at + 1];
    std::vector<std::string> merged;
    merged.reserve(word.size());
    for (size_t i = 0; i < word.size();) {
      if (i + 1 < word.size() && word[i] == first && word[i + 1] == second) {
        merged.push_back(first + second);
        i += 2;
      } else {
        merged.push_back(word[i++]);
      }
    }
    word.swap(merged);
  }
  return word;
}

std::vector<int> ClipTokenizer::encode(std::string_view text) const {
  std::vector<int> ids;
  for (const std::string& token : pre_tokenize(clean_prompt(text))) {
    if (token == "<|startoftext|>" || token == "<|endoftext|>") {
      ids.push_back(vocab_.ids.at(token));
      continue;
    }
    std::vector<std::string> word;
    for (unsigned char byte : token) word.push_back(vocab_.byte_symbol[byte]);
    word.back() += "</w>";
    for (const std::string& symbol : merge(std::move(word))) {
      const auto it = vocab_.ids.find(symbol);
      if (it == vocab_.ids.end()) throw std::runtime_error(path_ + ": no id for the BPE symbol '" + symbol + "'");
      ids.push_back(it->second);
    }
  }
  return ids;
}

std::vector<int64_t> ClipTokenizer::tokenize(std::string_view text) const {
  std::vector<int64_t> out(kContext, 0);
  const std::vector<int> ids = encode(text);
  out[0] = kStart;
  const size_t body = std::min(ids.size(), size_t(kContext - 2));
  for (size_t i = 0; i < body; ++i) out[i + 1] = ids[i];
  out[body + 1] = kEnd;
  return out;
}

}  // namespace atlas
