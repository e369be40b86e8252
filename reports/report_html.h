// The report as one HTML page: provenance, figures, every table, and each item record a click away.
#pragma once

#include <string>
#include <vector>

#include "reports/report_data.h"

namespace atlas {

/// `text` with &, <, >, " and ' replaced by entities, safe inside elements and quoted attributes.
std::string html_escape(const std::string& text);

/// The page: the run's provenance, the figures named in `figures` (files beside the page), the
/// tables of report_tables, and links from the per-prompt rows to their item records (the store
/// is the page's parent folder). Images report their natural width into data-natural-width once
/// loaded, so a browser test can see that they rendered.
std::string report_html(const ReportData& d, const std::vector<std::string>& figures);

}  // namespace atlas
