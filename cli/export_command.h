#pragma once

#include <string>

#include "campaign/ledger.h"

namespace dasr {

/// The trial table with every as-applied input spread into columns of its own, one per component
/// (`robot.base.inertia_kgm2[0] [kg m^2]`, ...), and the unit in each header: trial, outcome,
/// detail, the inputs, u, the metrics (`final_position_error_m [m]`), the text metrics. Numbers in
/// their shortest round-trip form; an empty cell where a value is missing or non-finite. The same
/// columns in every row. Throws InputError if the rows' inputs do not share one layout.
std::string WideCsv(const Ledger& ledger);

/// `dasr export DIR [--output CSV] [--wide]`: writes the trial table (Ledger::ExportCsv, or WideCsv)
/// to CSV (default DIR/trials.csv) and says where; to standard output alone if CSV is "-". Returns the exit code.
int ExportCommand(const std::string& dir, const std::string& output, bool wide);

}  // namespace dasr
