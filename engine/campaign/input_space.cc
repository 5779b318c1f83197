#include "campaign/input_space.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace dasr {

const char* Input::unit() const { return SiUnit(parameter.spec->dimension); }

std::string Input::Block() const {
  return size == 1 ? fmt::format("u[{}]", offset) : fmt::format("u[{}..{}]", offset, offset + size - 1);
}

void InputSpace::Add(Dispersion law, BoundParameter parameter) {
  Input input{std::move(law), std::move(parameter), dimension_, 0, 0};
  input.size = input.law.Dimension();
  const auto same = std::find(parameters_.begin(), parameters_.end(), input.parameter.name);
  input.slot = static_cast<int>(same - parameters_.begin());
  if (same == parameters_.end()) parameters_.push_back(input.parameter.name);
  dimension_ += input.size;
  inputs_.push_back(std::move(input));
}

std::vector<AppliedValue> InputSpace::Apply(const Eigen::VectorXd& u, TrialEdit* edit) const {
  if (u.size() != dimension_) {
    throw std::invalid_argument(fmt::format("u has {} entries; the input space has d = {}", u.size(), dimension_));
  }
  if (!u.allFinite()) throw std::invalid_argument("u has a non-finite entry");
  std::vector<AppliedValue> values(parameters_.size());
  for (const Input& input : inputs_) {
    const Eigen::VectorXd value = input.law.Map(u.data() + input.offset, edit->Read(input.parameter));
    edit->Apply(input.parameter, value);
    values[static_cast<std::size_t>(input.slot)] = {input.parameter.name, value};
  }
  return values;
}

std::string InputSpace::Describe() const {
  std::string out = fmt::format("input space: d = {} standard normal{}\n", dimension_, dimension_ == 1 ? "" : "s");
  for (const Input& in : inputs_) {
    std::string support;
    if (const auto s = in.law.Support()) support = fmt::format("; support [{:g}, {:g}]", s->first, s->second);
    const std::string name = in.law.name == in.parameter.name ? "" : " (input " + in.law.name + ")";
    out += fmt::format("  {:<10} d_i = {}  {}{} [{}]: {}{}\n", in.Block(), in.size, in.parameter.name, name,
                       *in.unit() ? in.unit() : "1", in.law.Describe(), support);
  }
  return out;
}

std::string InputsJson(const std::vector<AppliedValue>& values) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const AppliedValue& v : values) {
    if (v.value.size() == 1) j[v.parameter] = v.value[0];
    else j[v.parameter] = std::vector<double>(v.value.data(), v.value.data() + v.value.size());
  }
  return j.dump();
}

std::string UJson(const Eigen::VectorXd& u) {
  // nlohmann writes the shortest text that reads back to the same double.
  return nlohmann::json(std::vector<double>(u.data(), u.data() + u.size())).dump();
}

Eigen::VectorXd ParseU(const std::string& json) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_array()) throw std::invalid_argument("u: not a JSON array of numbers: " + json.substr(0, 80));
  Eigen::VectorXd u(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) throw std::invalid_argument(fmt::format("u[{}]: not a number", i));
    u[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return u;
}

}  // namespace dasr
