#include "cli/junit.h"

#include <filesystem>
#include <fmt/format.h>

#include "reports/escape.h"

namespace dasr {
namespace {

// `text` as XML character data or a quoted attribute value: escaped, with the control characters
// XML 1.0 forbids (and, in an attribute, line breaks and tabs, which parsers fold) as '?' / ' '.
std::string Xml(const std::string& text, bool attribute) {
  std::string clean;
  for (const char c : text) {
    const bool layout = c == '\n' || c == '\r' || c == '\t';
    if (layout) clean += attribute ? ' ' : c;
    else clean += static_cast<unsigned char>(c) < 0x20 ? '?' : c;
  }
  return HtmlEscape(clean);
}

std::string Attribute(const std::string& text) { return Xml(text, true); }

// <testcase name=... classname=... time="0"> with `failure` (type, message, text) unless its type is empty.
std::string TestCase(const std::string& classname, const std::string& name, const std::string& type, const std::string& message,
                     const std::string& text) {
  std::string out = fmt::format("  <testcase classname=\"{}\" name=\"{}\" time=\"0\"", Attribute(classname), Attribute(name));
  if (type.empty()) return out + "/>\n";
  return out + fmt::format(">\n    <failure type=\"{}\" message=\"{}\">{}</failure>\n  </testcase>\n", Attribute(type),
                           Attribute(message), Xml(text, false));
}

// The manifest's value of `key`, or `fallback` where it is empty.
std::string ManifestOr(const Ledger& ledger, const std::string& key, const std::string& fallback) {
  const std::string value = ledger.Manifest(key);
  return value.empty() ? fallback : value;
}

}  // namespace

std::string CampaignJunitXml(const Campaign& campaign, const Ledger& ledger, const std::vector<Ledger::Row>& rows,
                             const std::vector<analysis::CriterionVerdict>& verdicts, const std::string& program) {
  const std::string dir =
      std::filesystem::absolute(std::filesystem::path(ledger.path()).parent_path()).lexically_normal().string();
  std::string cases, verdict_lines;
  int tests = 0, failures = 0;
  for (const analysis::CriterionVerdict& v : verdicts) {
    const bool proved = v.outcome == analysis::VerdictOutcome::kProved;
    cases += TestCase("dasr." + campaign.name + ".verdict", v.name, proved ? "" : analysis::ToString(v.outcome), v.Brief(), v.Brief());
    verdict_lines += v.Brief() + "\n";
    ++tests;
    failures += proved ? 0 : 1;
  }
  for (const Ledger::Row& r : rows) {
    if (r.outcome == ToString(TrialOutcome::kPass)) continue;
    const std::string replay = ShellQuote(program) + " replay " + ShellQuote(dir) + " " + std::to_string(r.trial);
    const std::string message = r.outcome + (r.detail.empty() ? "" : ": " + r.detail);
    cases += TestCase("dasr." + campaign.name + ".trials", "trial " + std::to_string(r.trial), r.outcome, message,
                      fmt::format("{}\ninputs: {}\nreplay: {}\n", message, r.inputs, replay));
    ++tests;
    ++failures;
  }
  std::string timestamp = ManifestOr(ledger, "start_time", "1970-01-01T00:00:00Z");
  if (timestamp.back() == 'Z') timestamp.pop_back();  // the schema's dateTime carries no zone
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += fmt::format(
      "<testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"0\" time=\"{:.3f}\" timestamp=\"{}\" "
      "hostname=\"{}\">\n",
      Attribute("dasr." + campaign.name), tests, failures, std::stod(ManifestOr(ledger, "run_seconds", "0")), Attribute(timestamp),
      Attribute(ManifestOr(ledger, "host", "localhost")));
  out += "  <properties>\n";
  for (const auto& [name, value] : {std::pair<std::string, std::string>{"campaign_source", campaign.source},
                                    {"campaign_hash", campaign.hash},
                                    {"seed", std::to_string(campaign.seed)},
                                    {"trials", std::to_string(campaign.trials)},
                                    {"recorded", std::to_string(rows.size())},
                                    {"program_version", ledger.Manifest("program_version")},
                                    {"database", ledger.path()}}) {
    out += fmt::format("    <property name=\"{}\" value=\"{}\"/>\n", name, Attribute(value));
  }
  out += "  </properties>\n" + cases;
  out += "  <system-out>" + Xml(verdict_lines, false) + "</system-out>\n  <system-err></system-err>\n</testsuite>\n";
  return out;
}

}  // namespace dasr
