#pragma once

// The report of a search's ledger (dasr falsify, ReportContent::search): the requirement and what the
// search found, the robustness against the evaluations, the counterexample's inputs beside the nominal
// ones with its replay command, and its signals against the requirement's thresholds and windows.
// Internal to reports/.

#include <string>
#include <vector>

#include "reports/report_content.h"

namespace dasr {

/// Fills c->search when the ledger holds a search; the counterexample is run again for its series.
void GatherSearch(const Ledger& ledger, const std::vector<Ledger::Row>& rows, ReportContent* c);
/// The sentences at the top of a search's report.
std::vector<std::string> SearchFindings(const ReportContent& c);
/// Adds the search's figures (section "search").
void AddSearchFigures(ReportContent* c, FigureScript* figures);
std::string SearchSectionHtml(const ReportContent& c, const std::string& figures);
std::string SearchSectionMarkdown(const ReportContent& c);

}  // namespace dasr
