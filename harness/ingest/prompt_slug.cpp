#include "harness/ingest/prompt_slug.h"

namespace atlas {
namespace {

constexpr size_t kMaxSlugLength = 60;

bool is_ascii_alnum(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }

/// `s` without leading and trailing '-'.
std::string trim_dashes(const std::string& s) {
  const size_t first = s.find_first_not_of('-');
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of('-') - first + 1);
}

}  // namespace

std::string prompt_slug(const std::string& prompt) {
  std::string slug;
  for (const char c : prompt) {
    if (is_ascii_alnum(c))
      slug += (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    else if (slug.empty() || slug.back() != '-')
      slug += '-';
  }
  slug = trim_dashes(trim_dashes(slug).substr(0, kMaxSlugLength));
  return slug.empty() ? "prompt" : slug;
}

std::string unique_slug(const std::string& slug, std::set<std::string>& taken) {
  std::string candidate = slug;
  for (int n = 2; taken.count(candidate) != 0; ++n) candidate = slug + "-" + std::to_string(n);
  taken.insert(candidate);
  return candidate;
}

}  // namespace atlas
