// Cell text made safe for the table forms the reports write (Markdown, LaTeX).
#pragma once

#include <string>

namespace atlas {

/// `s` with LaTeX's special characters escaped (_ % & # $ { } ~ ^ \), for a tabular cell or caption.
std::string latex_escape(const std::string& s);

/// `s` with '|' escaped and each line break written as <br>, for a Markdown table cell.
std::string markdown_cell(const std::string& s);

}  // namespace atlas
