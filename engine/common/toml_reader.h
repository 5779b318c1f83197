#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace dasr {

/// Reads one TOML table with the checks every dasr input file needs: each getter demands its key,
/// type and range and throws InputError naming "<file>:<line>: <key path>: <problem> (got <value>)";
/// Finish() rejects keys no getter asked for. Not thread-safe; used only while loading files.
class TomlReader {
 public:
  /// Parses `text`; `source` names it in messages (usually the file path).
  static TomlReader Parse(std::string_view text, const std::string& source);
  /// The largest input file read (robots, scenarios and campaigns are a few kB).
  static constexpr long long kMaxFileBytes = 16 << 20;
  /// Reads a whole file; a missing, unreadable or oversized file, or a folder, is an InputError.
  static std::string ReadFile(const std::string& path);

  TomlReader(const TomlReader&) = delete;
  TomlReader(TomlReader&&) noexcept;
  ~TomlReader();

  bool Has(const std::string& key) const;
  /// The table's keys (in the parser's order), read or not.
  std::vector<std::string> Keys() const;
  std::string String(const std::string& key);
  /// A finite number (integers accepted).
  double Number(const std::string& key);
  double PositiveNumber(const std::string& key);
  double NonNegativeNumber(const std::string& key);
  std::optional<double> OptionalNumber(const std::string& key);
  long long Integer(const std::string& key);
  /// An integer in [min, max], checked as the file's 64-bit value before any narrowing, so a caller
  /// may cast it to any type that holds [min, max]; `limit` (optional) says why max is the bound.
  long long Integer(const std::string& key, long long min, long long max, const std::string& limit = "");
  bool Boolean(const std::string& key);
  /// An array of finite numbers; `size` >= 0 demands that length.
  Eigen::VectorXd Vector(const std::string& key, int size = -1);
  Eigen::Vector3d Vector3(const std::string& key) { return Vector(key, 3); }
  /// A number (every entry equal) or an array of `size` numbers.
  Eigen::VectorXd NumberOrVector(const std::string& key, int size);
  /// An array of strings.
  std::vector<std::string> StringArray(const std::string& key);
  /// One of `choices`.
  std::string Choice(const std::string& key, const std::vector<std::string>& choices);
  /// A 3-vector of non-zero length, returned normalised.
  Eigen::Vector3d Direction(const std::string& key);
  /// An inertia tensor [kg m^2], either { xx, yy, zz, xy, xz, yz } or a 3x3 array; demanded
  /// symmetric, positive definite and within the triangle inequality of its principal moments.
  Eigen::Matrix3d Inertia(const std::string& key);
  TomlReader Table(const std::string& key);
  std::vector<TomlReader> TableArray(const std::string& key);
  /// `[key]` as one table or `[[key]]` as an array of them, in file order.
  std::vector<TomlReader> TableOrTableArray(const std::string& key);
  /// Throws if the table holds a key that no getter read.
  void Finish() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;
  /// Fails (naming key and value) unless `magnitude`, a value read from `key`, is at most `max`;
  /// `unit` follows max in the message ("kg", "m in every component").
  void AtMost(const std::string& key, double magnitude, double max, const std::string& unit) const;
  /// "table.key" as it appears in messages.
  std::string PathOf(const std::string& key) const;
  const std::string& source() const { return *source_; }

 private:
  TomlReader(std::shared_ptr<const void> owner, const toml::table* table, std::shared_ptr<const std::string> source,
             std::string path);
  const toml::node& Require(const std::string& key);
  [[noreturn]] void FailAt(const toml::node* node, const std::string& key, const std::string& problem) const;

  std::shared_ptr<const void> owner_;  // keeps the parsed document alive
  const toml::table* table_;
  std::shared_ptr<const std::string> source_;
  std::string path_;
  std::set<std::string> read_;
};

}  // namespace dasr
