#pragma once

#include <string>
#include <vector>

#include "analysis/verdict.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"

namespace dasr {

/// A campaign's verdict as a JUnit XML document, one <testsuite> as the Ant JUnit schema (the one
/// Jenkins, GitLab and GitHub reporters read) demands it: one testcase per criterion of `verdicts`
/// (a <failure> unless proved) and one per row of `rows` that did not pass (a <failure> with its
/// outcome, detail, inputs and the command that replays it: `program` replay DIR TRIAL, DIR the
/// ledger's absolute folder). The host, start time and run time come from the ledger's manifest.
/// Every text is XML-escaped; characters XML 1.0 cannot hold are written as '?'.
std::string CampaignJunitXml(const Campaign& campaign, const Ledger& ledger, const std::vector<Ledger::Row>& rows,
                             const std::vector<analysis::CriterionVerdict>& verdicts, const std::string& program);

}  // namespace dasr
