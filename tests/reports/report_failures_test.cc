// The report tells the truth about failures (issue 15), checked against the trial table that
// `dasr export` writes: every failure listed, or the count shown and the command that lists them;
// the failures summarised by outcome, detail and base_hold_end; the violating trials' traces drawn
// against the requirement they violate; one gain shown as what it is; integers and failing values
// printed so that they read right.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "reports/campaign_report.h"
#include "reports/escape.h"
#include "support/program.h"

namespace dasr {
namespace {

namespace fs = std::filesystem;
using testing::Dasr;
using testing::ReadAll;

constexpr double kRequirement = 4.645e-7;  // many_failures.toml: max_position_error_m < 4.645e-7

// x read back from four significant digits, as the report printed every value before issue 15.
double FourDigits(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4g", x);
  return std::strtod(s, nullptr);
}

// The rows of a CSV text (RFC 4180 quoting), each as column name -> field.
std::vector<std::map<std::string, std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> records(1, std::vector<std::string>(1));
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') records.back().back() += '"', ++i;
      else if (ch == '"') quoted = false;
      else records.back().back() += ch;
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      records.back().emplace_back();
    } else if (ch == '\n') {
      records.emplace_back(1);
    } else {
      records.back().back() += ch;
    }
  }
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t r = 1; r < records.size(); ++r) {
    if (records[r].size() != records[0].size()) continue;  // the empty record after the last newline
    std::map<std::string, std::string>& row = rows.emplace_back();
    for (std::size_t c = 0; c < records[0].size(); ++c) row[records[0][c]] = records[r][c];
  }
  return rows;
}

// The Markdown text between the heading `title` and the next heading of its level or above.
std::string Section(const std::string& md, const std::string& title) {
  const std::size_t start = md.find("\n## " + title + "\n");
  if (start == std::string::npos) return "";
  const std::size_t end = md.find("\n## ", start + 4);
  return md.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

// The cells of each Markdown table row of `text` whose first cell matches `first`, with the
// escapes (\_ \| \[ ...) undone.
std::vector<std::vector<std::string>> TableRows(const std::string& text, const std::regex& first) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.size() < 2 || line[0] != '|') continue;
    std::vector<std::string> cells(1);
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '\\' && i + 1 < line.size()) cells.back() += line[++i];
      else if (line[i] == '|') cells.emplace_back();
      else cells.back() += line[i];
    }
    cells.pop_back();  // after the closing pipe
    for (std::string& c : cells) c = std::regex_replace(c, std::regex("^ +| +$"), "");
    if (!cells.empty() && std::regex_match(cells[0], first)) rows.push_back(cells);
  }
  return rows;
}

// The many_failures campaign run once for the suite, its report written by `dasr report` and its
// trial table by `dasr export`, in a folder of this process's own (ctest runs each test in a process
// of its own, two at a time).
class ReportManyFailures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::TempDir("report_failures_" + std::to_string(getpid())));
    const testing::Result run = Dasr("run " + testing::TestCampaign("many_failures") + " --threads 2 --no-report --out " + dir_->string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const testing::Result report = Dasr("report " + dir_->string());
    ASSERT_EQ(report.exit_code, 0) << report.output;
    const testing::Result exported = Dasr("export " + dir_->string() + " --output " + (*dir_ / "trials.csv").string());
    ASSERT_EQ(exported.exit_code, 0) << exported.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::vector<std::map<std::string, std::string>> Trials() { return ParseCsv(ReadAll(*dir_ / "trials.csv")); }
  static std::string Markdown() { return ReadAll(*dir_ / "report" / "report.md"); }
  static std::string Html() { return ReadAll(*dir_ / "report" / "report.html"); }
  static std::string Figure(const std::string& name) { return ReadAll(*dir_ / "report" / "figures" / name); }
  static std::set<std::string> Failing(const std::string& outcome = "") {
    std::set<std::string> out;
    for (const auto& t : Trials()) {
      if (t.at("outcome") != "pass" && (outcome.empty() || t.at("outcome") == outcome)) out.insert(t.at("trial"));
    }
    return out;
  }
  static fs::path* dir_;
};
fs::path* ReportManyFailures::dir_ = nullptr;

TEST_F(ReportManyFailures, WorstTrialsListsEveryTrialThatDidNotPass) {
  const std::set<std::string> failing = Failing();
  ASSERT_EQ(failing.size(), 12u) << "many_failures.toml is meant to give 12 failures";
  const std::string worst = Section(Markdown(), "Worst trials");
  std::set<std::string> listed;
  for (const auto& row : TableRows(worst, std::regex("[0-9]+"))) listed.insert(row[0]);
  EXPECT_EQ(listed, failing) << worst;
  EXPECT_NE(worst.find("All 12 trials that did not pass"), std::string::npos) << worst;
  // The page lists them too: one replay command per trial.
  const std::string html = Html();
  for (const std::string& t : failing) EXPECT_NE(html.find(" " + t + "</code>"), std::string::npos) << "trial " << t;
}

TEST_F(ReportManyFailures, FailuresAreSummarisedByOutcomeDetailAndBaseHoldEnd) {
  std::map<std::tuple<std::string, std::string, std::string>, int> expected;
  for (const auto& t : Trials()) {
    if (t.at("outcome") != "pass") ++expected[{t.at("outcome"), t.at("detail").empty() ? "-" : t.at("detail"), t.at("base_hold_end")}];
  }
  ASSERT_EQ(expected.size(), 2u);  // the negative masses, the violations
  const std::string section = Section(Markdown(), "Failure analysis");
  ASSERT_FALSE(section.empty()) << Markdown();
  std::map<std::tuple<std::string, std::string, std::string>, int> shown;
  for (const auto& row : TableRows(section, std::regex("numerical_failure|requirement_violated|timed_out"))) {
    ASSERT_EQ(row.size(), 5u);
    shown[{row[0], row[1], row[2]}] = std::stoi(row[3]);
  }
  EXPECT_EQ(shown, expected) << section;
  EXPECT_NE(section.find(MarkdownEscape("12 of 30 trials did not pass: 6 numerical_failure, 6 requirement_violated.")),
            std::string::npos)
      << section;
  // The violated requirement, with its worst value beside it, in its unit.
  double worst = 0.0;
  for (const auto& t : Trials()) {
    if (t.at("outcome") == "requirement_violated") worst = std::max(worst, std::stod(t.at("max_position_error_m")));
  }
  const auto violated = TableRows(section, std::regex("max_position_error_m < 4.645e-7"));
  ASSERT_EQ(violated.size(), 1u) << section;
  EXPECT_EQ(violated[0][1], "6 trials");
  EXPECT_EQ(std::stod(violated[0][2]), FourDigits(worst)) << violated[0][2];
  EXPECT_NE(violated[0][2].find(" m"), std::string::npos) << violated[0][2];
  EXPECT_EQ(violated[0][3], "ee_position_error_m");
  EXPECT_EQ(violated[0][4], "6 of 6 (retained traces)");
}

TEST_F(ReportManyFailures, ViolatingTracesAreDrawnAgainstTheRequirementTheyViolate) {
  const std::string svg = Figure("failures.svg");
  ASSERT_NE(svg.find("<svg"), std::string::npos) << "no failures.svg";
  EXPECT_NE(Html().find("data:image/svg+xml;base64," + Base64(svg) + "\""), std::string::npos);
  EXPECT_NE(svg.find("max_position_error_m &lt; 4.645e-7: 6 of 6 violating trials"), std::string::npos);
  EXPECT_NE(svg.find("requirement max_position_error_m &lt; 4.645e-7"), std::string::npos);  // the line's key
  EXPECT_NE(svg.find("ee_position_error_m [m]"), std::string::npos);
  for (const std::string& t : Failing("requirement_violated")) EXPECT_NE(svg.find(">trial " + t + "<"), std::string::npos) << t;
  for (const std::string& t : Failing("numerical_failure")) EXPECT_EQ(svg.find(">trial " + t + "<"), std::string::npos) << t;
  // The drivers of failure are drawn against the violated requirement's metric, with its value,
  // not against retention.worst_metric (max_base_attitude_error_deg).
  const std::string drivers = Figure("drivers.svg");
  EXPECT_NE(drivers.find("max_position_error_m [m]"), std::string::npos);
  EXPECT_NE(drivers.find("requirement &lt; 4.645e-07"), std::string::npos);
  EXPECT_EQ(drivers.find("max_base_attitude_error_deg"), std::string::npos);
}

TEST_F(ReportManyFailures, AFailingValueIsPrintedWithTheDigitsThatShowItFails) {
  std::map<std::string, double> value;  // trial -> max_position_error_m, of the violations
  for (const auto& t : Trials()) {
    if (t.at("outcome") == "requirement_violated") value[t.at("trial")] = std::stod(t.at("max_position_error_m"));
  }
  ASSERT_EQ(value.size(), 6u);
  // One of them rounds to the requirement's value at four digits: the case this test is about.
  int rounds_onto_the_value = 0;
  for (const auto& [t, v] : value) rounds_onto_the_value += FourDigits(v) == kRequirement;
  ASSERT_EQ(rounds_onto_the_value, 1);
  const std::string worst = Section(Markdown(), "Worst trials");
  const auto header = TableRows(worst, std::regex("trial"));
  ASSERT_EQ(header.size(), 1u) << worst;
  const auto column = std::find(header[0].begin(), header[0].end(), "max_position_error_m [m]");  // with its unit
  ASSERT_NE(column, header[0].end()) << worst;
  const std::size_t c = column - header[0].begin();
  int checked = 0;
  for (const auto& row : TableRows(worst, std::regex("[0-9]+"))) {
    if (!value.count(row[0])) continue;
    EXPECT_GT(std::stod(row[c]), kRequirement) << "trial " << row[0] << " shown as " << row[c] << ", is " << value[row[0]];
    EXPECT_NEAR(std::stod(row[c]), value[row[0]], 5e-4 * value[row[0]]) << row[c];
    ++checked;
  }
  EXPECT_EQ(checked, 6);
  EXPECT_NE(Html().find("<code>max_position_error_m [m]</code>"), std::string::npos);
  // The momentum residual is the norm of the linear [N s] and angular [N m s] parts together.
  EXPECT_NE(Html().find("<code>momentum_residual</code></td><td>largest |momentum summed body by body - (initial + impulses)|</td>"
                        "<td>N s, N m s</td>"),
            std::string::npos);
}

TEST_F(ReportManyFailures, BeyondTheFailuresListedThePageSaysHowManyAndHowToListThemAll) {
  ReportOptions options;
  options.failures_listed = 5;
  options.program = DASR_BINARY;
  options.out_dir = (*dir_ / "five").string();
  const ReportSummary summary = WriteCampaignReport(dir_->string(), options);
  const std::string worst = Section(ReadAll(summary.markdown), "Worst trials");
  EXPECT_NE(worst.find("5 of the 12 trials that did not pass are shown"), std::string::npos) << worst;
  std::vector<std::string> listed;
  for (const auto& row : TableRows(worst, std::regex("[0-9]+"))) listed.push_back(row[0]);
  const std::set<std::string> failing = Failing();
  std::vector<std::string> first5(failing.begin(), failing.end());
  std::sort(first5.begin(), first5.end(), [](const std::string& a, const std::string& b) { return std::stoi(a) < std::stoi(b); });
  first5.resize(5);
  EXPECT_EQ(listed, first5) << worst;
  // The command the page gives writes every trial, the 12 that did not pass among them.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(worst, m, std::regex("`` ([^`]* export [^`]*) ``"))) << worst;
  fs::remove(*dir_ / "trials.csv");
  const testing::Result exported = testing::RunCommand(m[1].str());
  ASSERT_EQ(exported.exit_code, 0) << m[1].str() << "\n" << exported.output;
  EXPECT_EQ(Failing().size(), 12u);
  EXPECT_EQ(Trials().size(), 30u);
}

TEST(ReportOneGain, TheRateSectionShowsTheRatesSpreadAboutTheOneGainAndSaysSo) {
  const fs::path dir = testing::TempDir("report_one_gain");
  const testing::Result run = Dasr("run " + testing::TestCampaign("one_gain") + " --threads 2 --out " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string html = ReadAll(dir / "report" / "report.html"), md = ReadAll(dir / "report" / "report.md");
  const std::string rates = html.substr(html.find("<h2 id=\"rates\">"), html.find("<h2 id=\"drivers\">") - html.find("<h2 id=\"rates\">"));
  EXPECT_NE(rates.find("One gain only (end-effector position with k = 2 1/s, end-effector attitude with k = 2 1/s"),
            std::string::npos) << rates;
  EXPECT_EQ(rates.find("least-squares line"), std::string::npos) << "a caption describing a line that is not drawn";
  EXPECT_NE(rates.find("histogram"), std::string::npos) << rates;
  const std::string svg = ReadAll(dir / "report" / "figures" / "rates.svg");
  EXPECT_NE(svg.find("k_hat = k = 2 1/s"), std::string::npos);
  EXPECT_NE(svg.find("6 trials, k_hat - k per bin"), std::string::npos);
  // The panel's ratio is the one dasr fit computes: alpha = mean k_hat / k.
  const testing::Result fit = Dasr("fit " + dir.string());
  std::smatch alpha, title;
  ASSERT_TRUE(std::regex_search(fit.output, alpha, std::regex("end-effector position +6 +([0-9.]+) "))) << fit.output;
  ASSERT_TRUE(std::regex_search(svg, title, std::regex("end-effector position: one gain k = 2 1/s, mean k_hat / k = ([0-9.]+)")));
  EXPECT_EQ(title[1].str(), alpha[1].str());
  // No axis of chosen gains: one gain is not a range of gains (the old figure's, padded, reached
  // gains the campaign never chose).
  EXPECT_EQ(svg.find("chosen gain k [1/s]"), std::string::npos);
  // A count prints as an integer: 10000 control periods, not 1e+04.
  const auto steps = TableRows(md, std::regex("steps"));
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0][2], "10000 [10000, 10000]");
  EXPECT_EQ(md.find("e+04"), std::string::npos);
  EXPECT_EQ(html.find("e+04"), std::string::npos);
}

}  // namespace
}  // namespace dasr
