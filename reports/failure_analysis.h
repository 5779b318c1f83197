#pragma once

// The report's failure analysis: the trials that did not pass grouped by outcome, detail and
// base_hold_end, and the violating trials' retained traces drawn against each violated requirement.
// Internal to reports/.

#include <functional>
#include <string>
#include <vector>

#include "campaign/ledger.h"
#include "reports/report_content.h"

namespace dasr {

/// The series column (scenario/series_csv.h) whose samples a trial metric summarises: its largest
/// (max_*, momentum_residual), last (final_*) or smallest (min_sigma_*) value; "" for a metric that
/// no single column gives (rates, counts, the base hold, the peak rates over several joints).
std::string SignalOf(const std::string& metric);

/// The trials that did not pass, grouped by outcome, detail and base_hold_end; most trials first,
/// ties in the order of their first trial.
std::vector<FailureGroup> GroupFailures(const std::vector<Ledger::Row>& rows);

/// Each requirement that a requirement_violated trial breaks (by its stored metric), with those
/// trials and the requirement's signal; most violations first, ties in the campaign's order.
/// `drawn` is left empty.
std::vector<RequirementFailures> ViolatedRequirements(const Campaign& campaign, const std::vector<Ledger::Row>& rows);

/// Fills c->failure_groups and c->violated from `rows`, and adds figure failures.svg: for every
/// violated requirement with a signal, the retained traces of its violating trials (up to 20) with
/// the requirement's value as a line. Reads only the series it draws.
void AddFailureAnalysis(const Ledger& ledger, const std::vector<Ledger::Row>& rows, ReportContent* c, FigureScript* figures);

/// The "Failure analysis" section (reports/failure_pages.cc): the failures by outcome, detail and
/// base_hold_end, each violated requirement with its worst value, and `figures` (the section's
/// figures, already written for the page). Empty when every trial passed.
std::string FailureSectionHtml(const ReportContent& c, const std::string& figures);
std::string FailureSectionMarkdown(const ReportContent& c);

/// What the worst-trials table lists, as a sentence; `code` marks up a command.
std::string WorstTrialsIntro(const ReportContent& c, const std::function<std::string(const std::string&)>& code,
                             const std::function<std::string(const std::string&)>& escape);

}  // namespace dasr
