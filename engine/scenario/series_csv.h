#pragma once

#include <string>
#include <vector>

#include "common/write_file.h"  // WriteFileAtomically, which the series and the reports use

#include "scenario/run_scenario.h"

namespace dasr {

/// Writes a scenario's time series as CSV (header row; SI units and degrees as the column names
/// say) to `path`, through a temporary file renamed into place. Throws InputError if it cannot.
void WriteSeriesCsv(const std::string& path, const std::vector<SeriesRow>& series);
/// The same CSV as text. Vector columns are sized by the first row (none for an empty series).
std::string SeriesCsvText(const std::vector<SeriesRow>& series);
/// The header row (with its newline) for a robot with these sizes: the error, base-twist and sigma
/// columns, then theta_b1_rad.., theta_dot_a1_rad_s.., theta_dot_b1_rad_s.., wheel_speed1_rad_s..,
/// F_hat_P1_Ns..F_hat_P3_Ns, F_hat_L1_Nms..F_hat_L3_Nms (SeriesRow says what each one is).
std::string SeriesCsvHeader(Eigen::Index mission_joints, Eigen::Index balance_joints, Eigen::Index wheels);

/// A series CSV read back (a retained series of the campaign database): column names and rows.
struct SeriesTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// The index of column `name`; std::out_of_range if there is none.
  int Column(const std::string& name) const;
};
SeriesTable ParseSeriesCsv(const std::string& text);


}  // namespace dasr
