#pragma once

#include <string>
#include <vector>

#include "scenario/run_scenario.h"

namespace dasr {

/// Writes a scenario's time series as CSV (header row; SI units and degrees as the column names
/// say) to `path`, through a temporary file renamed into place. Throws InputError if it cannot.
void WriteSeriesCsv(const std::string& path, const std::vector<SeriesRow>& series);
/// The same CSV as text.
std::string SeriesCsvText(const std::vector<SeriesRow>& series);

/// A series CSV read back (a retained series of the campaign database): column names and rows.
struct SeriesTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// The index of column `name`; std::out_of_range if there is none.
  int Column(const std::string& name) const;
};
SeriesTable ParseSeriesCsv(const std::string& text);

/// Writes `text` to `path` atomically (temporary file + rename). Throws InputError if it cannot.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace dasr
