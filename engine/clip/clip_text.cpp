#include "engine/clip/clip_text.h"

#include <stdexcept>
#include <unordered_map>

#include <unicode/locid.h>
#include <unicode/normalizer2.h>
#include <unicode/uchar.h>
#include <unicode/ucnv.h>
#include <unicode/unistr.h>
#include <unicode/utf8.h>

namespace atlas {
namespace {

using Text = std::u32string;

Text decode(std::string_view s) {
  Text out;
  int32_t i = 0;
  const int32_t n = int32_t(s.size());
  while (i < n) {
    const int32_t at = i;
    UChar32 c;
    U8_NEXT(reinterpret_cast<const uint8_t*>(s.data()), i, n, c);
    if (c < 0) throw std::invalid_argument("the prompt is not UTF-8 (byte " + std::to_string(at) + ")");
    out += char32_t(c);
  }
  return out;
}

std::string encode(const Text& t) {
  std::string out;
  for (char32_t c : t) {
    uint8_t buf[4];
    int32_t n = 0;
    U8_APPEND_UNSAFE(buf, n, UChar32(c));  // c came from decode(): a valid code point
    out.append(reinterpret_cast<const char*>(buf), size_t(n));
  }
  return out;
}

icu::UnicodeString to_icu(const Text& t) {
  icu::UnicodeString u;
  for (char32_t c : t) u.append(UChar32(c));
  return u;
}

Text from_icu(const icu::UnicodeString& u) {
  Text out;
  for (int32_t i = 0; i < u.length();) {
    const UChar32 c = u.char32At(i);
    out += char32_t(c);
    i += U16_LENGTH(c);
  }
  return out;
}

const icu::Normalizer2& normalizer(bool compatibility) {
  UErrorCode status = U_ZERO_ERROR;
  const icu::Normalizer2* n =
      compatibility ? icu::Normalizer2::getNFKCInstance(status) : icu::Normalizer2::getNFCInstance(status);
  if (U_FAILURE(status)) throw std::runtime_error(std::string("ICU normaliser: ") + u_errorName(status));
  return *n;
}

Text normalized(const Text& t, bool compatibility) {
  UErrorCode status = U_ZERO_ERROR;
  const icu::UnicodeString out = normalizer(compatibility).normalize(to_icu(t), status);
  if (U_FAILURE(status)) throw std::runtime_error(std::string("ICU normaliser: ") + u_errorName(status));
  return from_icu(out);
}

bool is_space(char32_t c) { return u_isUWhiteSpace(UChar32(c)); }
bool is_letter(char32_t c) { return (U_GET_GC_MASK(UChar32(c)) & U_GC_L_MASK) != 0; }
bool is_number(char32_t c) { return (U_GET_GC_MASK(UChar32(c)) & U_GC_N_MASK) != 0; }

/// The character a numeric reference stands for, as HTML5 reads it: code points 0x80..0x9F are
/// Windows-1252, surrogates and values past U+10FFFF are U+FFFD, and the controls and
/// non-characters HTML forbids vanish (an empty result).
Text numeric_reference(unsigned long long n) {
  if (n == 0) return U"\uFFFD";
  if (n == 0x0D) return U"\r";
  if (n >= 0x80 && n <= 0x9F) {
    UErrorCode status = U_ZERO_ERROR;
    UConverter* cp1252 = ucnv_open("windows-1252", &status);
    if (U_FAILURE(status)) throw std::runtime_error(std::string("ICU windows-1252 converter: ") + u_errorName(status));
    const char byte = char(n);
    UChar out[4];
    const int32_t len = ucnv_toUChars(cp1252, out, 4, &byte, 1, &status);
    ucnv_close(cp1252);
    if (U_FAILURE(status) || len < 1) return Text(1, char32_t(n));
    return Text(1, char32_t(out[0]));
  }
  if ((n >= 0xD800 && n <= 0xDFFF) || n > 0x10FFFF) return U"\uFFFD";
  const bool forbidden = (n >= 0x01 && n <= 0x08) || n == 0x0B || (n >= 0x0E && n <= 0x1F) ||
                         (n >= 0x7F && n <= 0x9F) || (n >= 0xFDD0 && n <= 0xFDEF) || (n & 0xFFFE) == 0xFFFE;
  if (forbidden) return U"";
  return Text(1, char32_t(n));
}

/// The named references we resolve: the ones prompts carry (the rest stay as written).
const std::unordered_map<std::u32string, Text>& named_references() {
  static const std::unordered_map<std::u32string, Text> table = {
      {U"amp;", U"&"},  {U"amp", U"&"},   {U"AMP;", U"&"},       {U"AMP", U"&"},      {U"lt;", U"<"},
      {U"lt", U"<"},    {U"LT;", U"<"},   {U"LT", U"<"},         {U"gt;", U">"},      {U"gt", U">"},
      {U"GT;", U">"},   {U"GT", U">"},    {U"quot;", U"\""},     {U"quot", U"\""},    {U"QUOT;", U"\""},
      {U"QUOT", U"\""}, {U"apos;", U"'"}, {U"nbsp;", U"\u00A0"}, {U"nbsp", U"\u00A0"}};
  return table;
}

bool is_digit(char32_t c) { return c >= '0' && c <= '9'; }
bool is_hex(char32_t c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }

/// HTML character references resolved once, as HTML5 (and Python's html.unescape) reads them:
/// "&#N", "&#xH" with or without ';', and names with the longest known prefix.
Text unescape_references(const Text& t) {
  Text out;
  size_t i = 0;
  while (i < t.size()) {
    if (t[i] != '&') {
      out += t[i++];
      continue;
    }
    size_t j = i + 1;
    if (j < t.size() && t[j] == '#') {
      const bool hex = j + 1 < t.size() && (t[j + 1] == 'x' || t[j + 1] == 'X');
      size_t k = j + (hex ? 2 : 1);
      const size_t digits = k;
      unsigned long long n = 0;
      while (k < t.size() && (hex ? is_hex(t[k]) : is_digit(t[k]))) {
        const char32_t c = t[k];
        const unsigned v = is_digit(c) ? unsigned(c - '0') : unsigned((c | 0x20) - 'a' + 10);
        n = n > 0x10FFFFull ? n : n * (hex ? 16 : 10) + v;
        ++k;
      }
      if (k == digits) {  // "&#" with no digits: not a reference
        out += t[i++];
        continue;
      }
      if (k < t.size() && t[k] == ';') ++k;
      out += numeric_reference(n);
      i = k;
      continue;
    }
    size_t k = j;
    auto name_char = [](char32_t c) {
      return c != '\t' && c != '\n' && c != '\f' && c != ' ' && c != '<' && c != '&' && c != '#' && c != ';';
    };
    while (k < t.size() && k - j < 32 && name_char(t[k])) ++k;
    if (k == j) {
      out += t[i++];
      continue;
    }
    if (k < t.size() && t[k] == ';') ++k;
    const Text name = t.substr(j, k - j);
    const auto& table = named_references();
    if (auto it = table.find(name); it != table.end()) {
      out += it->second;
      i = k;
      continue;
    }
    bool replaced = false;
    for (size_t x = name.size() - 1; x > 1; --x) {
      if (auto it = table.find(name.substr(0, x)); it != table.end()) {
        out += it->second;
        out += name.substr(x);
        replaced = true;
        break;
      }
    }
    if (!replaced) out += U"&" + name;
    i = k;
  }
  return out;
}

bool is_alnum(char32_t c) { return is_digit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

/// ftfy's own reference step, stricter than HTML5's: only "&name;" and "&#...;" with up to 24
/// letters or digits and the ';'; names also in capitals (&NBSP;); a numeric reference only when
/// it resolves whole.
Text ftfy_unescape(const Text& t) {
  static const std::unordered_map<std::u32string, Text> names = {
      {U"&amp;", U"&"},  {U"&AMP;", U"&"},  {U"&lt;", U"<"},        {U"&LT;", U"<"},
      {U"&gt;", U">"},   {U"&GT;", U">"},   {U"&quot;", U"\""},     {U"&QUOT;", U"\""},
      {U"&apos;", U"'"}, {U"&APOS;", U"'"}, {U"&nbsp;", U"\u00A0"}, {U"&NBSP;", U"\u00A0"}};
  Text out;
  size_t i = 0;
  while (i < t.size()) {
    if (t[i] == '&') {
      size_t k = i + 1;
      if (k < t.size() && t[k] == '#') ++k;
      const size_t body = k;
      while (k < t.size() && k - body < 24 && is_alnum(t[k])) ++k;
      if (k > body && k < t.size() && t[k] == ';') {
        const Text match = t.substr(i, k + 1 - i);
        Text replacement = match;
        if (auto it = names.find(match); it != names.end()) {
          replacement = it->second;
        } else if (t[i + 1] == '#') {
          const Text resolved = unescape_references(match);
          if (resolved.find(U';') == Text::npos) replacement = resolved;
        }
        out += replacement;
        i = k + 1;
        continue;
      }
    }
    out += t[i++];
  }
  return out;
}

/// ftfy's Latin ligatures and digraphs, spelt out.
const std::unordered_map<char32_t, Text>& ligatures() {
  static const std::unordered_map<char32_t, Text> table = {
      {0x0132, U"IJ"},      {0x0133, U"ij"},      {0x0149, U"\u02BCn"}, {0x01F1, U"DZ"},      {0x01F2, U"Dz"},
      {0x01F3, U"dz"},      {0x01C4, U"D\u017D"}, {0x01C5, U"D\u017E"}, {0x01C6, U"d\u017E"}, {0x01C7, U"LJ"},
      {0x01C8, U"Lj"},      {0x01C9, U"lj"},      {0x01CA, U"NJ"},      {0x01CB, U"Nj"},      {0x01CC, U"nj"},
      {0xFB00, U"ff"},      {0xFB01, U"fi"},      {0xFB02, U"fl"},      {0xFB03, U"ffi"},     {0xFB04, U"ffl"},
      {0xFB05, U"\u017Ft"}, {0xFB06, U"st"}};
  return table;
}

bool is_removed_control(char32_t c) {
  return c <= 0x08 || c == 0x0B || (c >= 0x0E && c <= 0x1F) || c == 0x7F || (c >= 0x206A && c <= 0x206F) ||
         c == 0xFEFF || (c >= 0xFFF9 && c <= 0xFFFC);
}

/// ESC [ digits-and-semicolons letter: a terminal colour or cursor code.
size_t terminal_escape_length(const Text& t, size_t i) {
  if (t[i] != 0x1B || i + 1 >= t.size() || t[i + 1] != '[') return 0;
  size_t k = i + 2;
  while (k < t.size() && (is_digit(t[k]) || t[k] == ';')) ++k;
  if (k < t.size() && ((t[k] >= 'a' && t[k] <= 'z') || (t[k] >= 'A' && t[k] <= 'Z'))) return k + 1 - i;
  return 0;
}

/// ftfy's fixes of one line of well-formed text, in ftfy's order.
Text fix_line(Text line) {
  if (line.find(U'<') == Text::npos) line = ftfy_unescape(line);
  Text step;
  for (char32_t c : line) {  // ligatures
    if (auto it = ligatures().find(c); it != ligatures().end())
      step += it->second;
    else
      step += c;
  }
  line.swap(step), step.clear();
  for (char32_t c : line) {  // character width
    if (c == 0x3000) {
      step += U' ';
    } else if (c >= 0xFF01 && c < 0xFFF0) {
      step += normalized(Text(1, c), true);
    } else {
      step += c;
    }
  }
  line.swap(step), step.clear();
  for (char32_t& c : line) {  // quotes
    if (c == 0x02BC || (c >= 0x2018 && c <= 0x201B))
      c = U'\'';
    else if (c >= 0x201C && c <= 0x201F)
      c = U'"';
  }
  for (size_t i = 0; i < line.size();) {  // line breaks, terminal escapes, control characters
    if (line[i] == '\r') {
      step += U'\n';
      i += (i + 1 < line.size() && line[i + 1] == '\n') ? 2 : 1;
      continue;
    }
    if (line[i] == 0x2028 || line[i] == 0x2029 || line[i] == 0x85) {
      step += U'\n', ++i;
      continue;
    }
    if (const size_t n = terminal_escape_length(line, i)) {
      i += n;
      continue;
    }
    if (!is_removed_control(line[i])) step += line[i];
    ++i;
  }
  return normalized(step, false);
}

Text trimmed(const Text& t) {
  size_t a = 0, b = t.size();
  while (a < b && is_space(t[a])) ++a;
  while (b > a && is_space(t[b - 1])) --b;
  return t.substr(a, b - a);
}

bool folds_to(char32_t c, char ascii) { return c == char32_t(ascii) || (ascii == 's' && c == 0x017F); }

/// Length of `word` (ASCII, lower case) at t[i] under case folding, or 0.
size_t match_at(const Text& t, size_t i, std::string_view word) {
  if (i + word.size() > t.size()) return 0;
  for (size_t k = 0; k < word.size(); ++k)
    if (!folds_to(t[i + k], word[k]) && !(word[k] >= 'a' && word[k] <= 'z' && t[i + k] == char32_t(word[k] - 32)))
      return 0;
  return word.size();
}

}  // namespace

std::string clean_prompt(std::string_view utf8) {
  const Text text = decode(utf8);
  Text fixed;
  for (size_t start = 0; start < text.size();) {  // ftfy works line by line
    size_t end = text.find(U'\n', start);
    end = end == Text::npos ? text.size() : end + 1;
    fixed += fix_line(text.substr(start, end - start));
    start = end;
  }
  fixed = trimmed(unescape_references(unescape_references(fixed)));
  Text collapsed;
  for (char32_t c : fixed) {
    if (is_space(c)) {
      if (collapsed.empty() || collapsed.back() != U' ') collapsed += U' ';
    } else {
      collapsed += c;
    }
  }
  collapsed = trimmed(collapsed);
  icu::UnicodeString lower = to_icu(collapsed);
  lower.toLower(icu::Locale::getRoot());
  return encode(from_icu(lower));
}

std::vector<std::string> pre_tokenize(std::string_view cleaned) {
  const Text t = decode(cleaned);
  std::vector<std::string> out;
  static constexpr std::string_view kSpecials[] = {"<|startoftext|>", "<|endoftext|>"};
  static constexpr std::string_view kContractions[] = {"'s", "'t", "'re", "'ve", "'m", "'ll", "'d"};
  size_t i = 0;
  while (i < t.size()) {
    size_t n = 0;
    for (auto w : kSpecials)
      if (!n) n = match_at(t, i, w);
    for (auto w : kContractions)
      if (!n) n = match_at(t, i, w);
    if (!n && is_letter(t[i])) {
      n = 1;
      while (i + n < t.size() && is_letter(t[i + n])) ++n;
    }
    if (!n && is_number(t[i])) n = 1;
    if (!n && !is_space(t[i])) {
      n = 1;
      while (i + n < t.size() && !is_space(t[i + n]) && !is_letter(t[i + n]) && !is_number(t[i + n])) ++n;
    }
    if (!n) {  // white space between tokens
      ++i;
      continue;
    }
    out.push_back(encode(t.substr(i, n)));
    i += n;
  }
  return out;
}

}  // namespace atlas
