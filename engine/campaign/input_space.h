#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "campaign/dispersion.h"
#include "campaign/parameters.h"

namespace dasr {

/// A parameter's value as a trial applies it (flat, as parameters.h reads it).
struct AppliedValue {
  std::string parameter;
  Eigen::VectorXd value;
};

/// One input of a campaign: a dispersion bound to its parameter, and its block u[offset, offset +
/// size) of the trial's standard-normal vector.
struct Input {
  Dispersion law;            ///< its name, distribution and how it applies
  BoundParameter parameter;  ///< bound once, at load time
  int offset = 0;            ///< first index of its block in u
  int size = 0;              ///< d_i: how many standard normals it consumes
  int slot = 0;              ///< its parameter's position among the trial's as-applied values
  /// The SI unit of the as-applied value ("kg", "m", "1/s", ...; "" for a pure number).
  const char* unit() const;
  /// Its block of u for people: "u[3]" or "u[3..8]".
  std::string Block() const;
};

/// The campaign's random inputs as one vector: a trial is a function of u in R^d, d = sum of d_i,
/// with independent standard-normal components. Bound at load time; immutable; thread-safe.
class InputSpace {
 public:
  /// Appends an input; its block follows the previous ones.
  void Add(Dispersion law, BoundParameter parameter);
  int dimension() const { return dimension_; }
  const std::vector<Input>& inputs() const { return inputs_; }
  /// Applies u (size dimension()) to `edit`, input by input in file order (dispersions of one
  /// parameter compose: a later one acts on the value an earlier one set), and returns the
  /// as-applied value of each dispersed parameter, in order of first appearance.
  /// Throws std::invalid_argument for a u of the wrong size or with a non-finite entry.
  std::vector<AppliedValue> Apply(const Eigen::VectorXd& u, TrialEdit* edit) const;
  /// One line per input: its block of u, name, parameter, unit, distribution and support.
  std::string Describe() const;

 private:
  std::vector<Input> inputs_;
  std::vector<std::string> parameters_;  ///< distinct parameter names, by slot
  int dimension_ = 0;
};

/// The as-applied values as JSON, {"parameter": value or [values]} (the ledger's `inputs`).
std::string InputsJson(const std::vector<AppliedValue>& values);
/// u as a JSON array of doubles that reads back bit for bit (the ledger's `u`), and back; ParseU
/// throws std::invalid_argument for text that is not an array of numbers.
std::string UJson(const Eigen::VectorXd& u);
Eigen::VectorXd ParseU(const std::string& json);

}  // namespace dasr
