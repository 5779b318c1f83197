#pragma once

// The report's section on a subset campaign's estimate (ReportContent::subset): the estimate and its
// interval, each level's threshold and conditional probability, the figure of the levels against the
// trials spent, and the most probable failure point and the failure samples with their replay
// commands. Internal to reports/.

#include <string>

#include "reports/report_content.h"

namespace dasr {

std::string SubsetSectionHtml(const ReportContent& c, const std::string& figures);
std::string SubsetSectionMarkdown(const ReportContent& c);

}  // namespace dasr
