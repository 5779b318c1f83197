#include "campaign/campaign.h"

#include <algorithm>
#include <cmath>
#include <fmt/ranges.h>
#include <limits>
#include <regex>

#include "campaign/metrics.h"
#include "campaign/parameters.h"
#include "campaign/sampling_design.h"
#include "common/builtin_files.h"
#include "common/input_error.h"
#include "common/toml_reader.h"
#include "plant/plant.h"
#include "scenario/scenario_file.h"
#include "stl/formula.h"

namespace dasr {

bool Requirement::Holds(double x) const {
  if (op == "<") return x < value;
  if (op == "<=") return x <= value;
  if (op == ">") return x > value;
  return x >= value;  // NaN never holds
}

bool Requirement::Met(const std::vector<double>& metrics, double margin) const {
  return OverTime() ? margin > 0.0 : Holds(metrics[static_cast<std::size_t>(column)]);
}

double Requirement::Margin(double x) const {
  if (std::isnan(x)) return -std::numeric_limits<double>::infinity();
  const bool below = op[0] == '<';
  if (!(value > 0.0)) return below ? value - x : x - value;
  const double decades = std::log10(std::max(x, std::numeric_limits<double>::min()) / value);
  return below ? -decades : decades;
}

std::string HashText(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return fmt::format("{:016x}", h);
}

namespace {

// Integers from the file are range-checked as 64-bit values before they are narrowed.
constexpr long long kIntMax = std::numeric_limits<int>::max();

// A requirement over time: the formula, checked against the base scenario (its anchors exist, its
// windows resolve). Errors name the requirement and the position in it.
Requirement ParseFormula(TomlReader& root, const std::string& key, const std::string& text, const Scenario& base) {
  Requirement r;
  r.text = text;
  try {
    r.formula = std::make_shared<const stl::Formula>(stl::Formula::Parse(text));
  } catch (const stl::ParseError& e) {
    root.Fail(key, fmt::format("'{}': at position {} ('{}'): {}", text, e.position() + 1, text.substr(e.position(), 16), e.what()));
  }
  if (r.formula->UsesPulse() && base.plant.disturbances.empty()) {
    root.Fail(key, "'" + text + "': t_pulse / t_pulse_end, but the scenario has no [[disturbances]]");
  }
  return r;
}

Requirement ParseRequirement(TomlReader& root, const std::string& key, const std::string& text, const Scenario& base) {
  static const std::regex pattern(R"(^\s*([A-Za-z_0-9]+)\s*(<=|>=|<|>)\s*([-+0-9.eE]+)\s*$)");
  std::smatch m;
  const bool scalar = std::regex_match(text, m, pattern);
  if (!scalar || MetricIndex(m[1]) < 0) {
    const bool signal = std::any_of(stl::Signals().begin(), stl::Signals().end(), [&](const stl::Signal& s) { return scalar && m[1] == s.name; });
    if (!scalar || signal) return ParseFormula(root, key, text, base);
    std::vector<std::string> known, signals;
    for (const MetricDef& d : NumericMetrics()) known.emplace_back(d.name);
    for (const stl::Signal& s : stl::Signals()) signals.emplace_back(s.name);
    root.Fail(key, fmt::format("'{}': no metric '{}' (known: {}; or a requirement over time on a signal: {})", text,
                               m[1].str(), fmt::join(known, ", "), fmt::join(signals, ", ")));
  }
  Requirement r{m[1], m[2], 0.0, text, MetricIndex(m[1]), nullptr};
  try {
    r.value = std::stod(m[3]);
  } catch (const std::exception&) {
    root.Fail(key, "'" + text + "': not a number");
  }
  return r;
}

// name, description, trials, seed and the wall-time budget.
// Whether [estimator] asks for subset simulation (read again, in full, by ReadEstimator).
bool SubsetEstimator(TomlReader& root) {
  if (!root.Has("estimator")) return false;
  TomlReader t = root.Table("estimator");
  return t.Has("method") && t.Choice("method", {"monte_carlo", "subset", "importance"}) != "monte_carlo";
}

void ReadHeader(TomlReader& root, Campaign* c) {
  c->name = root.String("name");
  if (!std::regex_match(c->name, std::regex("^[A-Za-z0-9_.-]+$"))) {
    root.Fail("name", "use letters, digits, '_', '-', '.' only (it names the output folder)");
  }
  if (root.Has("description")) c->description = root.String("description");
  if (SubsetEstimator(root)) {
    if (root.Has("trials")) root.Fail("trials", "subset simulation sets its own trials ([estimator] samples_per_level, p0, max_levels): remove it");
  } else {
    const long long trials = root.Integer("trials");
    if (trials <= 0) root.Fail("trials", "must be a positive number of trials");
    if (trials > kMaxTrials) root.Fail("trials", fmt::format("must be at most {} (2^32, the Sobol' design's limit too)", kMaxTrials));
    c->trials = trials;
  }
  c->seed = static_cast<std::uint64_t>(root.Integer("seed", 0, std::numeric_limits<long long>::max()));
  if (root.Has("max_trial_wall_time_s")) c->max_trial_wall_time_s = root.PositiveNumber("max_trial_wall_time_s");
}

// The base scenario, and the hash of everything the rows depend on: the campaign, its scenario and
// the scenario's robot files.
void LoadBaseScenario(TomlReader& root, const std::string& text, const std::string& source, Campaign* c) {
  c->scenario_source = ResolveSource(source, root.String("scenario"));
  std::string scenario_text;
  try {
    scenario_text = ReadSource(c->scenario_source);
    c->base = ParseScenario(scenario_text, c->scenario_source);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (the scenario named by 'scenario' in " + source + ")");
  }
  if (root.Has("plant")) {  // the campaign's plant keys over the scenario's (README "Campaign files")
    TomlReader plant = root.Table("plant");
    ReadPlantTable(plant, &c->base.plant);
    std::string why;
    if (!c->base.IsValid(&why)) throw InputError(source + ": [plant]: " + why);
  }
  if (c->base.plant.model == PlantModel::kDynamic) {  // the nominal robot must compile as a MuJoCo model
    try {
      MakePlant(*c->base.plant_robot, c->base.plant, c->base.initial, c->base.initial_momentum);
    } catch (const InputError& e) {
      throw InputError(source + ": " + e.what());
    }
  }
  std::string hashed = text + '\0' + scenario_text;
  for (const std::string& robot : c->base.robot_texts) hashed += '\0' + robot;
  c->hash = HashText(hashed);
}

// [[dispersions]], each bound to its parameter, as the input space.
void BindInputs(TomlReader& root, Campaign* c) {
  if (!root.Has("dispersions")) return;
  std::vector<std::string> names;
  for (TomlReader& d : root.TableArray("dispersions")) {
    std::string why;
    const std::optional<BoundParameter> parameter = BindParameter(c->base, d.String("parameter"), &why);
    if (!parameter) d.Fail("parameter", "binds to nothing in scenario " + c->base.name + ": " + why);
    std::optional<std::string> declared_unit;  // a planner's option is in the unit its planner declares
    if (parameter->spec->pattern == kPlannerOptionPattern) {
      declared_unit = FindPlanner(c->base.planner.name).options[static_cast<std::size_t>(parameter->index)].unit;
    }
    Dispersion law = ReadDispersion(d, parameter->spec->dimension, parameter->size, declared_unit);
    if (std::find(names.begin(), names.end(), law.name) != names.end()) {
      d.Fail(d.Has("name") ? "name" : "parameter", "another dispersion has the input name '" + law.name +
                                                       "' (its random stream): give this one its own 'name'");
    }
    names.push_back(law.name);
    c->inputs.Add(std::move(law), *parameter);
  }
}

void ReadRequirements(TomlReader& root, Campaign* c) {
  if (!root.Has("requirements")) return;
  for (const std::string& r : root.StringArray("requirements")) c->requirements.push_back(ParseRequirement(root, "requirements", r, c->base));
}

void ReadRetention(TomlReader& root, Retention* r) {
  if (!root.Has("retention")) return;
  TomlReader t = root.Table("retention");
  if (t.Has("failures")) r->failures = t.Boolean("failures");
  if (t.Has("worst_metric")) {
    r->worst_metric = t.String("worst_metric");
    if (FindMetric(r->worst_metric) == nullptr) t.Fail("worst_metric", "no such metric");
    r->worst_count = static_cast<int>(t.Integer("worst_count", 0, kIntMax));
  }
  if (t.Has("series_stride")) r->stride = static_cast<int>(t.Integer("series_stride", 1, kIntMax));
  if (t.Has("random_count")) r->random_count = static_cast<int>(t.Integer("random_count", 0, kIntMax));
  t.Finish();
}

// The index in the campaign's requirements of the one `t`'s key "requirement" names (written the same way).
int RequirementNamed(TomlReader& t, const Campaign& c) {
  const std::string text = t.String("requirement");
  for (std::size_t i = 0; i < c.requirements.size(); ++i) {
    if (c.requirements[i].text == text) return static_cast<int>(i);
  }
  t.Fail("requirement", "must be one of the campaign's requirements, written the same way");
}

// A fraction strictly between 0 and 1 (a confidence, a proportion to prove).
double ReadFraction(TomlReader& t, const std::string& key) {
  const double x = t.PositiveNumber(key);
  if (x >= 1.0) t.Fail(key, "must be below 1");
  return x;
}

// [estimator]: method = "monte_carlo" (the default) or "subset", with the subset options.
void ReadEstimator(TomlReader& root, Campaign* c) {
  if (!root.Has("estimator")) return;
  TomlReader t = root.Table("estimator");
  const std::string method = t.Has("method") ? t.Choice("method", {"monte_carlo", "subset", "importance"}) : "monte_carlo";
  if (method == "monte_carlo") {
    t.Finish();
    return;
  }
  Estimator& e = c->estimator;
  e.method = method == "subset" ? Estimator::Method::kSubset : Estimator::Method::kImportance;
  if (c->requirements.empty()) t.Fail("method", "subset simulation estimates how often a requirement fails: the campaign has no requirements");
  if (c->inputs.dimension() == 0) t.Fail("method", "subset simulation moves through the input space: the campaign has no dispersions");
  if (t.Has("requirement")) {
    e.requirement = RequirementNamed(t, *c);
  } else if (c->requirements.size() == 1) {
    e.requirement = 0;
  } else {
    t.Fail("requirement", "name the requirement whose failure probability to estimate (the campaign has several)");
  }
  SubsetOptions& o = e.subset;
  o.seed = c->seed;
  if (t.Has("p0")) {
    o.p0 = ReadFraction(t, "p0");
    if (std::abs(1.0 / o.p0 - std::round(1.0 / o.p0)) > 1e-9 / o.p0) t.Fail("p0", "1 / p0 must be a whole number (0.1, 0.2, 0.25, 0.5)");
  }
  if (t.Has("samples_per_level")) {
    o.samples_per_level = static_cast<int>(t.Integer("samples_per_level", 2, 1 << 24));
    const double chains = o.p0 * o.samples_per_level;
    if (std::abs(chains - std::round(chains)) > 1e-9 * chains) {
      t.Fail("samples_per_level", fmt::format("p0 samples_per_level (p0 = {}) must be a whole number of chains", o.p0));
    }
  }
  if (t.Has("max_levels")) o.max_levels = static_cast<int>(t.Integer("max_levels", 1, 100));
  if (t.Has("confidence")) o.confidence = ReadFraction(t, "confidence");
  if (t.Has("sampler")) {
    o.sampler = t.Choice("sampler", {"conditional", "metropolis"}) == "conditional" ? SubsetOptions::Sampler::kAdaptiveConditional
                                                                                   : SubsetOptions::Sampler::kModifiedMetropolis;
  }
  CheckSubsetOptions(o, c->inputs.dimension());
  c->trials = SubsetMaxEvaluations(o);
  for (const char* key : {"importance_samples", "components", "defensive"}) {
    if (t.Has(key) && e.method != Estimator::Method::kImportance) t.Fail(key, "is a key of method = \"importance\"");
  }
  if (e.method == Estimator::Method::kImportance) {
    ImportanceOptions& i = e.importance;
    i.samples = 3000;
    if (t.Has("importance_samples")) i.samples = t.Integer("importance_samples", 2, kMaxTrials, "trials' bound");
    if (t.Has("components")) e.components = static_cast<int>(t.Integer("components", 1, 64));
    if (t.Has("defensive")) {
      i.defensive = t.NonNegativeNumber("defensive");
      if (i.defensive >= 1.0) t.Fail("defensive", "must be below 1 (the standard normal's weight in the mixture)");
    }
    i.confidence = o.confidence;
    i.seed = c->seed;
    i.first_index = c->trials;
    c->trials += i.samples;
  }
  if (c->trials > kMaxTrials) t.Fail("max_levels", fmt::format("the levels would take more than {} trials", kMaxTrials));
  if (root.Has("retention")) root.Fail("retention", "a subset campaign keeps no time series (dasr replay reruns any of its rows): remove it");
  c->retention.failures = false;
  t.Finish();
}

void ReadEarlyStop(TomlReader& root, Campaign* c) {
  if (!root.Has("early_stop")) return;
  TomlReader t = root.Table("early_stop");
  EarlyStop& e = c->early_stop;
  e.enabled = true;
  if (t.Has("confidence")) e.confidence = ReadFraction(t, "confidence");
  if (t.Has("pass_rate_interval_width")) e.pass_rate_width = t.PositiveNumber("pass_rate_interval_width");
  if (t.Has("requirement")) {
    e.requirement = RequirementNamed(t, *c);
    e.at_least = ReadFraction(t, "at_least");
  }
  if (e.pass_rate_width == 0.0 && e.requirement < 0) t.Fail("pass_rate_interval_width", "give it, or a requirement to prove");
  if (t.Has("check_every")) {
    e.check_every = t.Integer("check_every", 1, kMaxTrials, "trials' bound");
  }
  t.Finish();
}

// [verdict] or [[verdict]]: each a requirement (any metric's, or "all" / omitted for the whole
// trial), at_least and confidence; one criterion per requirement.
void ReadVerdict(TomlReader& root, Campaign* c) {
  if (!root.Has("verdict")) return;
  for (TomlReader& t : root.TableOrTableArray("verdict")) {
    Criterion k;
    k.text = t.Has("requirement") ? t.String("requirement") : "all";
    if (k.text != "all") k.requirement = ParseRequirement(t, "requirement", k.text, c->base);
    if (k.requirement && k.requirement->OverTime()) k.index = RequirementNamed(t, *c);  // its robustness is the trial's
    for (const Criterion& other : c->verdict) {
      if (other.text == k.text) t.Fail("requirement", "another verdict judges '" + k.text + "': give each requirement one criterion");
    }
    k.at_least = ReadFraction(t, "at_least");
    if (t.Has("confidence")) k.confidence = ReadFraction(t, "confidence");
    t.Finish();
    c->verdict.push_back(std::move(k));
  }
}

// [sampling] design over the input space (default: plain Monte Carlo).
void MakeDesign(TomlReader& root, Campaign* c) {
  DesignKind kind = DesignKind::kRandom;
  if (root.Has("sampling")) {
    TomlReader t = root.Table("sampling");
    if (t.Has("design")) kind = DesignFromName(t.Choice("design", {"random", "sobol", "lhs", "saltelli"}));
    if (kind != DesignKind::kRandom && c->early_stop.enabled) {
      t.Fail("design", "[early_stop] decides on a prefix of independent trials: use design = \"random\" with it");
    }
    if (kind != DesignKind::kRandom && c->estimator.Rare()) {
      t.Fail("design", "subset simulation's first level is plain Monte Carlo: use design = \"random\" with it");
    }
    if (kind != DesignKind::kRandom && !c->verdict.empty()) {
      t.Fail("design", "[verdict] is proved by Clopper-Pearson bounds over independent trials: use design = \"random\" with it");
    }
    t.Finish();
  }
  std::vector<InputBlock> blocks;
  for (const Input& in : c->inputs.inputs()) blocks.push_back({in.law.name, in.size});
  try {
    c->design = std::make_shared<const SamplingDesign>(kind, c->seed, blocks, c->trials);
  } catch (const std::invalid_argument& e) {
    root.Fail("sampling", e.what());
  }
}

// [falsify]: requirement (default: the only one), method, budget, population, sigma_bound, seed
// and stop_at_violation.
void ReadFalsify(TomlReader& root, Campaign* c) {
  Falsify& f = c->falsify;
  f.search.seed = c->seed;
  if (c->requirements.size() == 1) f.requirement = 0;
  if (!root.Has("falsify")) return;
  TomlReader t = root.Table("falsify");
  if (t.Has("requirement")) f.requirement = RequirementNamed(t, *c);
  if (t.Has("method")) {
    const std::string m = t.Choice("method", {"cmaes", "de", "random"});
    f.search.method = MethodNamed(m);
  }
  if (t.Has("budget")) f.search.budget = t.Integer("budget", 1, kMaxTrials, "trials' bound");
  if (t.Has("population")) f.search.population = static_cast<int>(t.Integer("population", 5, 1 << 20));
  if (t.Has("sigma_bound")) f.sigma_bound = t.PositiveNumber("sigma_bound");
  if (t.Has("seed")) f.search.seed = static_cast<std::uint64_t>(t.Integer("seed", 0, std::numeric_limits<long long>::max()));
  if (t.Has("stop_at_violation")) f.search.stop_at_violation = t.Boolean("stop_at_violation");
  t.Finish();
}

}  // namespace

Campaign ParseCampaign(const std::string& text, const std::string& source) {
  TomlReader root = TomlReader::Parse(text, source);
  Campaign c;
  c.source = source;
  c.text = text;
  ReadHeader(root, &c);
  LoadBaseScenario(root, text, source, &c);
  BindInputs(root, &c);
  ReadRequirements(root, &c);
  ReadEstimator(root, &c);
  ReadRetention(root, &c.retention);
  if (c.retention.failures || c.retention.worst_count > 0 || c.retention.random_count > 0) {
    DemandSeriesFits(c.base, source + ": [retention] keeps time series (failures = false keeps none)");
  }
  ReadEarlyStop(root, &c);
  ReadVerdict(root, &c);
  ReadFalsify(root, &c);
  if (c.estimator.Rare() && (c.early_stop.enabled || !c.verdict.empty())) {
    root.Fail(c.early_stop.enabled ? "early_stop" : "verdict",
              "judges independent trials, and a subset campaign's are not: remove it (the estimate has its own interval)");
  }
  MakeDesign(root, &c);
  root.Finish();
  return c;
}

Campaign LoadCampaign(const std::string& path_or_name) {
  const std::string source = SourceFor("campaigns", path_or_name);
  return ParseCampaign(ReadSource(source), source);
}

}  // namespace dasr
