#include "cli/export_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <map>
#include <set>

#include "campaign/metrics.h"
#include "campaign/parameters.h"
#include "common/input_error.h"
#include "scenario/series_csv.h"

namespace dasr {
namespace {

// One dispersed input's columns: `size` components if it is a vector, one column if a scalar.
struct InputColumns {
  std::string parameter;
  bool vector = false;
  std::size_t size = 1;
};

// " [unit]" of a parameter or metric, "[1]" for a pure number.
std::string UnitSuffix(const char* unit) { return fmt::format(" [{}]", *unit ? unit : "1"); }

std::string Field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string Number(double x) { return std::isfinite(x) ? fmt::format("{}", x) : ""; }

std::string Number(const nlohmann::ordered_json& x) { return x.is_number() ? Number(x.get<double>()) : ""; }

// The input columns of `rows`, in the order their parameters first appear; the shape of each from the
// first row where it is not null. InputError for a row whose value has another shape.
std::vector<InputColumns> InputLayout(const std::string& path, const std::vector<Ledger::Row>& rows,
                                      std::vector<nlohmann::ordered_json>* inputs) {
  std::vector<InputColumns> layout;
  for (const Ledger::Row& row : rows) {
    inputs->push_back(nlohmann::ordered_json::parse(row.inputs));
    for (const auto& item : inputs->back().items()) {
      const std::string& parameter = item.key();
      const nlohmann::ordered_json& value = item.value();
      auto column = std::find_if(layout.begin(), layout.end(), [&](const InputColumns& c) { return c.parameter == parameter; });
      if (column == layout.end()) column = layout.insert(layout.end(), {parameter, value.is_array(), value.is_array() ? value.size() : 1});
      if (value.is_null()) continue;  // a non-finite scalar: an empty cell in any layout
      if (value.is_array() != column->vector || (value.is_array() && value.size() != column->size)) {
        throw InputError(fmt::format("{}: trial {}: input {} is {}, not the {} of the trials before: no one column layout "
                                     "(use the narrow export)", path, row.trial, parameter, value.dump(), column->vector ?
                                     fmt::format("{}-vector", column->size) : std::string("number")));
      }
    }
  }
  return layout;
}

}  // namespace

std::string WideCsv(const Ledger& ledger) {
  const std::vector<Ledger::Row> rows = ledger.Rows();
  std::vector<nlohmann::ordered_json> inputs;
  const std::vector<InputColumns> layout = InputLayout(ledger.path(), rows, &inputs);
  std::vector<std::string> header = {"trial", "outcome", "detail"};
  for (const InputColumns& c : layout) {
    const ParameterSpec* spec = FindParameterSpec(c.parameter);
    const std::string unit = spec == nullptr ? "" : UnitSuffix(SiUnit(spec->dimension));
    if (!c.vector) header.push_back(c.parameter + unit);
    for (std::size_t k = 0; c.vector && k < c.size; ++k) header.push_back(fmt::format("{}[{}]{}", c.parameter, k, unit));
  }
  header.push_back("u");
  header.push_back("margins");
  for (const MetricDef& m : NumericMetrics()) header.push_back(m.name + UnitSuffix(m.unit));
  for (const TextMetricDef& m : TextMetrics()) header.push_back(m.name);
  std::set<std::string> distinct;
  for (const std::string& name : header) {
    if (!distinct.insert(name).second) {
      throw InputError(ledger.path() + ": two dispersed inputs spread into columns of one name, " + name +
                       " (a vector and one of its entries): use the narrow export");
    }
  }
  const std::map<std::int64_t, SubsetPoint> places = ledger.SubsetPlaces();
  std::string out;
  for (std::size_t i = 0; i < header.size(); ++i) out += (i == 0 ? "" : ",") + Field(header[i]);
  out += Ledger::PlaceHeader(places) + "\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Ledger::Row& row = rows[r];
    out += fmt::format("{},{},{}", row.trial, Field(row.outcome), Field(row.detail));
    for (const InputColumns& c : layout) {
      const nlohmann::ordered_json value = inputs[r].contains(c.parameter) ? inputs[r].at(c.parameter) : nlohmann::ordered_json();
      for (std::size_t k = 0; k < c.size; ++k) out += "," + (value.is_array() ? Number(value.at(k)) : Number(value));
    }
    out += "," + Field(row.u) + "," + Field(row.margins);
    for (const double x : row.metrics) out += "," + Number(x);
    for (const std::string& text : row.texts) out += "," + Field(text);
    out += Ledger::PlaceCells(places, row.trial) + "\n";
  }
  return out;
}

int ExportCommand(const std::string& dir, const std::string& output, bool wide) {
  const Ledger ledger(dir);
  const std::string csv = wide ? WideCsv(ledger) : ledger.ExportCsv();
  if (output == "-") {
    return std::fputs(csv.c_str(), stdout) < 0;
  }
  const std::string path = output.empty() ? dir + "/trials.csv" : output;
  WriteFileAtomically(path, csv);
  std::printf("wrote %s\n", path.c_str());
  return 0;
}

}  // namespace dasr
