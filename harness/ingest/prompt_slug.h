// Ids made from prompt text, for prompts that no prompt set names.
#pragma once

#include <set>
#include <string>

namespace atlas {

/// `prompt` lowercased, each run of characters other than ASCII letters and digits turned into one
/// '-', leading and trailing '-' removed, cut to at most 60 characters (and trimmed again);
/// "prompt" when nothing is left. "A DSLR photo of a cat: sitting!" -> "a-dslr-photo-of-a-cat-sitting".
std::string prompt_slug(const std::string& prompt);

/// `slug` itself when it is not in `taken`, else the first of slug-2, slug-3, ... that is not;
/// the result is added to `taken`.
std::string unique_slug(const std::string& slug, std::set<std::string>& taken);

}  // namespace atlas
