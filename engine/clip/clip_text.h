// The text half of CLIP's tokenizer before BPE: the prompt cleaned as the reference cleans it
// (ftfy's fixes for well-formed text, HTML character references, whitespace, lower case) and
// split by CLIP's pre-tokenisation pattern.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace atlas {

/// The prompt as CLIP's tokenizer sees it, UTF-8 in and out. In order: per line, ftfy's fixes
/// that apply to well-formed text (HTML references when the line has no '<', Latin ligatures,
/// full- and half-width forms, curly quotes, terminal escapes, control characters, NFC); then
/// HTML references twice more, whitespace runs to one space, trimmed, lower-cased (full case
/// mapping). Not done: ftfy's mojibake repair and C1-control decoding. HTML references: numeric
/// ones, and the named &amp; &lt; &gt; &quot; &apos; &nbsp; (ftfy's step also in capitals); other
/// names stay as written.
/// Throws std::invalid_argument for text that is not UTF-8, naming the byte offset.
std::string clean_prompt(std::string_view utf8);

/// CLIP's pre-tokens of cleaned text, in order: <|startoftext|>, <|endoftext|>, the contractions
/// 's 't 're 've 'm 'll 'd, runs of letters, single digits (any number character), and runs of
/// what is neither a letter, a number nor white space.
std::vector<std::string> pre_tokenize(std::string_view cleaned);

}  // namespace atlas
