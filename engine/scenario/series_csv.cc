#include "scenario/series_csv.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

#include "common/input_error.h"

namespace dasr {

int SeriesTable::Column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  throw std::out_of_range("series CSV: no column " + name);
}

SeriesTable ParseSeriesCsv(const std::string& text) {
  SeriesTable table;
  std::istringstream in(text);
  std::string line;
  if (std::getline(in, line)) {
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) table.columns.push_back(cell);
  }
  while (std::getline(in, line)) {
    std::vector<double>& row = table.rows.emplace_back();
    row.reserve(table.columns.size());
    const char* p = line.c_str();
    char* end = nullptr;
    for (double v = std::strtod(p, &end); end != p; v = std::strtod(p, &end)) {
      row.push_back(v);
      p = *end == ',' ? end + 1 : end;
    }
  }
  return table;
}

void WriteSeriesCsv(const std::string& path, const std::vector<SeriesRow>& series) {
  WriteFileAtomically(path, SeriesCsvText(series));
}

namespace {

// "prefix1suffix,prefix2suffix,..." for n entries, each preceded by a comma.
std::string Numbered(const char* prefix, Eigen::Index n, const char* suffix) {
  std::string out;
  for (Eigen::Index i = 1; i <= n; ++i) out += fmt::format(",{}{}{}", prefix, i, suffix);
  return out;
}

void AppendValues(std::string* text, const Eigen::Ref<const Eigen::VectorXd>& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) *text += fmt::format(",{:.9e}", v[i]);
}

}  // namespace

std::string SeriesCsvHeader(Eigen::Index mission_joints, Eigen::Index balance_joints, Eigen::Index wheels) {
  return "t_s,ee_ex_m,ee_ey_m,ee_ez_m,ee_position_error_m,ee_rx_deg,ee_ry_deg,ee_rz_deg,ee_attitude_error_deg,"
         "base_vx_m_s,base_vy_m_s,base_vz_m_s,base_wx_rad_s,base_wy_rad_s,base_wz_rad_s,"
         "base_ex_m,base_ey_m,base_ez_m,base_position_error_m,base_rx_deg,base_ry_deg,base_rz_deg,"
         "base_attitude_error_deg,sigma_min_Jm_lower_bound,momentum_residual,sigma_min_JTwb,joint_rate_error_rad_s" +
         Numbered("theta_b", balance_joints, "_rad") + Numbered("theta_dot_a", mission_joints, "_rad_s") +
         Numbered("theta_dot_b", balance_joints, "_rad_s") + Numbered("wheel_speed", wheels, "_rad_s") +
         Numbered("F_hat_P", 3, "_Ns") + Numbered("F_hat_L", 3, "_Nms") + "\n";
}

std::string SeriesCsvText(const std::vector<SeriesRow>& series) {
  const SeriesRow first = series.empty() ? SeriesRow{} : series.front();
  std::string text = SeriesCsvHeader(first.theta_dot_a.size(), first.theta_b.size(), first.wheel_speeds.size());
  text.reserve(series.size() * 800);
  for (const SeriesRow& r : series) {
    const auto& e = r.ee_position_error;
    const auto& a = r.ee_rotation_error_deg;
    const auto& b = r.base_position_error;
    const auto& c = r.base_rotation_error_deg;
    text += fmt::format("{:.6f},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},", r.t, e.x(), e.y(), e.z(),
                        e.norm(), a.x(), a.y(), a.z(), a.norm());
    text += fmt::format("{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},", r.V0[0], r.V0[1], r.V0[2], r.V0[3], r.V0[4], r.V0[5]);
    text += fmt::format("{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.3e},{:.9e},{:.3e}", b.x(), b.y(),
                        b.z(), b.norm(), c.x(), c.y(), c.z(), c.norm(), r.sigma_min_Jm_lower_bound, r.momentum_residual,
                        r.sigma_min_JTwb, r.joint_rate_error);
    AppendValues(&text, r.theta_b);
    AppendValues(&text, r.theta_dot_a);
    AppendValues(&text, r.theta_dot_b);
    AppendValues(&text, r.wheel_speeds);
    AppendValues(&text, r.F_hat);
    text += '\n';
  }
  return text;
}

}  // namespace dasr
