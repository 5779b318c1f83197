#pragma once

#include <string>
#include <vector>

#include "campaign/campaign.h"

namespace dasr {

// How the campaign report prints numbers: integers as integers, and values beside a requirement
// with enough digits that the comparison shows.

/// x for a table: "-" if not finite; an integral value under 1e15 in full ("20000", not "2e+04");
/// from 1e4 to 1e15 in fixed notation with one decimal; otherwise 4 significant digits.
std::string FormatNumber(double x);

/// x with the fewest significant digits (at least 4, at most 17: exact) such that the printed value,
/// read back, meets or violates each requirement on `metric` exactly as x does, and equals a
/// requirement's value only where x does: a failing 4.64520e-7 beside "< 4.645e-7" prints as
/// "4.6452e-07", not as "4.645e-07". Integral values print as FormatNumber prints them.
std::string FormatAgainst(double x, const std::string& metric, const std::vector<Requirement>& requirements);

/// "metric [unit]", or the name alone for a metric without a unit (campaign/metrics.h).
std::string WithUnit(const std::string& metric);

}  // namespace dasr
