#include "engine/clip/clip_vocabulary.h"

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <zlib.h>

namespace atlas {
namespace {

constexpr int kMerges = 49152 - 256 - 2;  // the vocabulary's 49408 ids: 512 byte symbols, merges, 2 specials

std::string utf8(char32_t c) {
  std::string s;
  if (c < 0x80) {
    s += char(c);
  } else if (c < 0x800) {
    s += char(0xC0 | (c >> 6));
    s += char(0x80 | (c & 0x3F));
  } else {
    s += char(0xE0 | (c >> 12));
    s += char(0x80 | ((c >> 6) & 0x3F));
    s += char(0x80 | (c & 0x3F));
  }
  return s;
}

/// The bytes in CLIP's byte alphabet order: the printable ones (!..~, ¡..¬, ®..ÿ) stand for
/// themselves; every other byte, in order, for 256, 257, ...
std::vector<std::pair<int, char32_t>> byte_alphabet() {
  std::vector<std::pair<int, char32_t>> out;
  auto printable = [](int b) { return (b >= '!' && b <= '~') || (b >= 0xA1 && b <= 0xAC) || (b >= 0xAE && b <= 0xFF); };
  for (int b = 0; b < 256; ++b)
    if (printable(b)) out.emplace_back(b, char32_t(b));
  char32_t next = 256;
  for (int b = 0; b < 256; ++b)
    if (!printable(b)) out.emplace_back(b, next++);
  return out;
}

std::string read_gzip(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f)
    throw std::runtime_error(path +
                             ": cannot open the CLIP vocabulary (run scripts/setup.sh, or set ATLAS_CLIP_VOCAB)");
  std::string out;
  std::vector<char> buffer(1 << 16);
  for (;;) {
    const int n = gzread(f, buffer.data(), unsigned(buffer.size()));
    if (n < 0) {
      gzclose(f);
      throw std::runtime_error(path + ": not a readable gzip file");
    }
    if (n == 0) break;
    out.append(buffer.data(), size_t(n));
  }
  gzclose(f);
  return out;
}

}  // namespace

ClipVocabulary ClipVocabulary::load(const std::string& path) {
  const std::string text = read_gzip(path);
  ClipVocabulary v;
  std::vector<std::string> symbols;
  for (const auto& [byte, code] : byte_alphabet()) {
    v.byte_symbol[size_t(byte)] = utf8(code);
    symbols.push_back(utf8(code));
  }
  const size_t bytes = symbols.size();
  for (size_t i = 0; i < bytes; ++i) symbols.push_back(symbols[i] + "</w>");
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // the "#version" header
  int rank = 0;
  while (rank < kMerges && std::getline(in, line)) {
    const size_t space = line.find(' ');
    if (space == std::string::npos || space == 0 || space + 1 == line.size())
      throw std::runtime_error(path + ": merge line " + std::to_string(rank + 2) + " is not two symbols");
    v.merge_rank[line] = rank++;  // a repeated merge keeps its last rank, as a dict built from the list would
    symbols.push_back(line.substr(0, space) + line.substr(space + 1));
  }
  if (rank != kMerges)
    throw std::runtime_error(path + ": holds " + std::to_string(rank) + " merges; CLIP's vocabulary has " +
                             std::to_string(kMerges));
  symbols.push_back("<|startoftext|>");
  symbols.push_back("<|endoftext|>");
  for (size_t id = 0; id < symbols.size(); ++id) v.ids[symbols[id]] = int(id);
  return v;
}

std::string default_clip_vocabulary_path() {
  if (const char* p = std::getenv("ATLAS_CLIP_VOCAB"); p && *p) return p;
  std::string cache;
  if (const char* c = std::getenv("ATLAS_BENCH_CACHE"); c && *c) {
    cache = c;
  } else {
    const char* home = std::getenv("HOME");
    cache = std::string(home ? home : ".") + "/.cache/atlas-bench";
  }
  return cache + "/clip/bpe_simple_vocab_16e6.txt.gz";
}

}  // namespace atlas
