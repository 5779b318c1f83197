#include "common/toml_reader.h"

#include <array>
#include <charconv>
#include <algorithm>
#include <cmath>
#include <fmt/ranges.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "common/input_error.h"
#include "math/inertia.h"

namespace dasr {
namespace {

// Shortest text that reads back as the same double: "0.26", not "0.26000000000000001".
std::string Show(double x) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  std::string text(buffer.data(), result.ptr);
  if (text.find_first_of(".eni") == std::string::npos) text += ".0";  // as TOML writes a float
  return text;
}

std::string ShowNode(const toml::node& node) {
  if (const auto* s = node.as_string()) return "\"" + s->get() + "\"";
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* f = node.as_floating_point()) return Show(f->get());
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  std::string text;
  if (const auto* a = node.as_array()) {
    for (const toml::node& item : *a) text += (text.empty() ? "" : ", ") + ShowNode(item);
    return "[" + text + "]";
  }
  if (const auto* t = node.as_table()) {
    for (auto&& [k, v] : *t) text += (text.empty() ? "" : ", ") + std::string(k.str()) + " = " + ShowNode(v);
    return "{ " + text + " }";
  }
  std::ostringstream out;  // dates and times
  node.visit([&out](const auto& value) { out << value; });
  return out.str();
}

std::string Show(const toml::node& node) {
  std::string text = ShowNode(node);
  if (text.size() > 120) text = text.substr(0, 117) + "...";
  return text;
}

}  // namespace

TomlReader::TomlReader(std::shared_ptr<const void> owner, const toml::table* table,
                       std::shared_ptr<const std::string> source, std::string path)
    : owner_(std::move(owner)), table_(table), source_(std::move(source)), path_(std::move(path)) {}
TomlReader::TomlReader(TomlReader&&) noexcept = default;
TomlReader::~TomlReader() = default;

TomlReader TomlReader::Parse(std::string_view text, const std::string& source) {
  auto src = std::make_shared<const std::string>(source);
  try {
    auto doc = std::make_shared<toml::table>(toml::parse(text, source));
    const toml::table* root = doc.get();
    return TomlReader(std::move(doc), root, std::move(src), "");
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) + ": not valid TOML: " +
                     std::string(e.description()));
  }
}

std::string TomlReader::ReadFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size > kMaxFileBytes) {
    throw InputError(path + ": " + std::to_string(size) + " bytes; an input file is at most " + std::to_string(kMaxFileBytes) +
                     " bytes");
  }
  in.seekg(0);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read file");
  return text.str();
}

std::string TomlReader::PathOf(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

bool TomlReader::Has(const std::string& key) const { return table_->contains(key); }

std::vector<std::string> TomlReader::Keys() const {
  std::vector<std::string> keys;
  for (const auto& [key, node] : *table_) keys.emplace_back(key.str());
  return keys;
}

void TomlReader::FailAt(const toml::node* node, const std::string& key, const std::string& problem) const {
  std::string where = *source_;
  const toml::source_region& region = node != nullptr ? node->source() : table_->source();
  if (region.begin.line > 0 && (node != nullptr || !path_.empty())) where += ":" + std::to_string(region.begin.line);
  std::string message = where + ": " + PathOf(key) + ": " + problem;
  if (node != nullptr) message += " (got " + Show(*node) + ")";
  throw InputError(message);
}

void TomlReader::Fail(const std::string& key, const std::string& problem) const {
  FailAt(table_->get(key), key, problem);
}

void TomlReader::AtMost(const std::string& key, double magnitude, double max, const std::string& unit) const {
  if (!(magnitude <= max)) Fail(key, "must be at most " + Show(max) + " " + unit);
}

const toml::node& TomlReader::Require(const std::string& key) {
  read_.insert(key);
  const toml::node* node = table_->get(key);
  if (node == nullptr) FailAt(nullptr, key, "missing required key");
  return *node;
}

std::string TomlReader::String(const std::string& key) {
  const toml::node& node = Require(key);
  if (!node.is_string()) FailAt(&node, key, "expected a string");
  return std::string(*node.value<std::string_view>());
}

double TomlReader::Number(const std::string& key) {
  const toml::node& node = Require(key);
  if (!node.is_number()) FailAt(&node, key, "expected a number");
  const double x = *node.value<double>();
  if (!std::isfinite(x)) FailAt(&node, key, "must be finite");
  return x;
}

double TomlReader::PositiveNumber(const std::string& key) {
  const double x = Number(key);
  if (!(x > 0.0)) FailAt(table_->get(key), key, "must be > 0");
  return x;
}

double TomlReader::NonNegativeNumber(const std::string& key) {
  const double x = Number(key);
  if (!(x >= 0.0)) FailAt(table_->get(key), key, "must be >= 0");
  return x;
}

std::optional<double> TomlReader::OptionalNumber(const std::string& key) {
  if (!Has(key)) return std::nullopt;
  return Number(key);
}

long long TomlReader::Integer(const std::string& key) {
  const toml::node& node = Require(key);
  if (!node.is_integer()) FailAt(&node, key, "expected an integer");
  return *node.value<long long>();
}

long long TomlReader::Integer(const std::string& key, long long min, long long max, const std::string& limit) {
  const long long k = Integer(key);
  if (k < min) FailAt(table_->get(key), key, "must be >= " + std::to_string(min));
  if (k > max) FailAt(table_->get(key), key, "must be at most " + std::to_string(max) + (limit.empty() ? "" : " (" + limit + ")"));
  return k;
}

bool TomlReader::Boolean(const std::string& key) {
  const toml::node& node = Require(key);
  if (!node.is_boolean()) FailAt(&node, key, "expected true or false");
  return *node.value<bool>();
}

Eigen::VectorXd TomlReader::Vector(const std::string& key, int size) {
  const toml::node& node = Require(key);
  const toml::array* array = node.as_array();
  if (array == nullptr) FailAt(&node, key, "expected an array of numbers");
  if (size >= 0 && static_cast<int>(array->size()) != size) {
    FailAt(&node, key, "expected " + std::to_string(size) + " numbers, found " + std::to_string(array->size()));
  }
  Eigen::VectorXd out(static_cast<Eigen::Index>(array->size()));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& item = *array->get(i);
    if (!item.is_number()) FailAt(&node, key, "element " + std::to_string(i) + " is not a number");
    out[static_cast<Eigen::Index>(i)] = *item.value<double>();
    if (!std::isfinite(out[static_cast<Eigen::Index>(i)])) {
      FailAt(&node, key, "element " + std::to_string(i) + " must be finite");
    }
  }
  return out;
}

Eigen::VectorXd TomlReader::NumberOrVector(const std::string& key, int size) {
  const toml::node& node = Require(key);
  if (node.is_number()) return Eigen::VectorXd::Constant(size, Number(key));
  if (!node.is_array()) FailAt(&node, key, "expected a number or an array of " + std::to_string(size) + " numbers");
  return Vector(key, size);
}

std::vector<std::string> TomlReader::StringArray(const std::string& key) {
  const toml::node& node = Require(key);
  const toml::array* array = node.as_array();
  if (array == nullptr) FailAt(&node, key, "expected an array of strings");
  std::vector<std::string> out;
  for (const toml::node& item : *array) {
    if (!item.is_string()) FailAt(&node, key, "expected an array of strings");
    out.emplace_back(*item.value<std::string_view>());
  }
  return out;
}

std::string TomlReader::Choice(const std::string& key, const std::vector<std::string>& choices) {
  const std::string value = String(key);
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return value;
  FailAt(table_->get(key), key, fmt::format("expected one of: {}", fmt::join(choices, ", ")));
}

Eigen::Vector3d TomlReader::Direction(const std::string& key) {
  const Eigen::Vector3d v = Vector3(key);
  if (!(v.norm() > 1e-9)) FailAt(table_->get(key), key, "must have non-zero length");
  return v.normalized();
}

Eigen::Matrix3d TomlReader::Inertia(const std::string& key) {
  const toml::node& node = Require(key);
  Eigen::Matrix3d I;
  if (node.is_table()) {
    TomlReader t = Table(key);
    const double xx = t.Number("xx"), yy = t.Number("yy"), zz = t.Number("zz");
    const double xy = t.Number("xy"), xz = t.Number("xz"), yz = t.Number("yz");
    t.Finish();
    I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  } else if (const toml::array* rows = node.as_array(); rows != nullptr && rows->size() == 3) {
    for (int r = 0; r < 3; ++r) {
      const toml::array* row = rows->get(r)->as_array();
      if (row == nullptr || row->size() != 3) FailAt(&node, key, "expected a 3x3 array of numbers");
      for (int c = 0; c < 3; ++c) {
        const toml::node& item = *row->get(c);
        if (!item.is_number()) FailAt(&node, key, "expected a 3x3 array of numbers");
        I(r, c) = *item.value<double>();
      }
    }
    if (!I.allFinite()) FailAt(&node, key, "must be finite");
  } else {
    FailAt(&node, key, "expected { xx, yy, zz, xy, xz, yz } or a 3x3 array");
  }
  const double scale = I.cwiseAbs().maxCoeff();
  Eigen::Index r = 0, c = 0;
  if ((I - I.transpose()).cwiseAbs().maxCoeff(&r, &c) > 1e-12 * scale) {
    FailAt(&node, key, "not symmetric: row " + std::to_string(r + 1) + " column " + std::to_string(c + 1) + " is " +
                           Show(I(r, c)) + " but row " + std::to_string(c + 1) + " column " + std::to_string(r + 1) +
                           " is " + Show(I(c, r)));
  }
  Eigen::Vector3d l;
  const InertiaProblem problem = CheckInertia(I, &l);
  const std::string moments = "principal moments " + Show(l[0]) + ", " + Show(l[1]) + ", " + Show(l[2]);
  if (problem == InertiaProblem::kNotPositiveDefinite) FailAt(&node, key, "not positive definite (" + moments + ")");
  if (problem == InertiaProblem::kTriangleInequality) {
    FailAt(&node, key, "breaks the triangle inequality (" + moments + ": " + Show(l[0]) + " + " + Show(l[1]) +
                           " < " + Show(l[2]) + ")");
  }
  return I;
}

TomlReader TomlReader::Table(const std::string& key) {
  const toml::node& node = Require(key);
  const toml::table* table = node.as_table();
  if (table == nullptr) FailAt(&node, key, "expected a table");
  return TomlReader(owner_, table, source_, PathOf(key));
}

std::vector<TomlReader> TomlReader::TableArray(const std::string& key) {
  const toml::node& node = Require(key);
  const toml::array* array = node.as_array();
  if (array == nullptr) FailAt(&node, key, "expected an array of tables ([[" + PathOf(key) + "]])");
  std::vector<TomlReader> out;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::table* table = array->get(i)->as_table();
    if (table == nullptr) FailAt(&node, key, "element " + std::to_string(i) + " is not a table");
    out.push_back(TomlReader(owner_, table, source_, PathOf(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<TomlReader> TomlReader::TableOrTableArray(const std::string& key) {
  if (Require(key).as_table() == nullptr) return TableArray(key);
  std::vector<TomlReader> one;
  one.push_back(Table(key));
  return one;
}

void TomlReader::Finish() const {
  for (auto&& [k, v] : *table_) {
    const std::string key(k.str());
    if (read_.count(key) == 0) FailAt(&v, key, "unknown key");
  }
}

}  // namespace dasr
