// The campaign report as an HTML page and as Markdown, from the content gathered in
// campaign_report.cc. Every piece of user text (campaign name, description, file text, paths,
// requirement text, inputs, details) passes through HtmlEscape / MarkdownEscape.
#include <array>
#include <cmath>
#include <fmt/format.h>

#include "campaign/metrics.h"
#include "reports/escape.h"
#include "reports/failure_analysis.h"
#include "reports/report_content.h"
#include "reports/report_figures.h"
#include "reports/report_numbers.h"
#include "reports/search_section.h"
#include "reports/subset_section.h"

namespace dasr {
namespace {

std::string Percent(double p) { return fmt::format("{:.2f}%", 100 * p); }

const char* kStyle = R"(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: #1a202c; background: #f7f8fa; margin: 0; }
main { max-width: 1120px; margin: 0 auto; padding: 24px 32px 48px; background: white; }
h1 { font-size: 28px; margin: 8px 0 4px; } h2 { font-size: 21px; margin-top: 36px; border-bottom: 2px solid #e2e8f0; padding-bottom: 4px; }
h3 { font-size: 16px; margin: 22px 0 6px; }
.desc { color: #4a5568; margin: 0 0 14px; }
.banner { padding: 12px 16px; border-radius: 6px; font-size: 17px; font-weight: bold; }
.banner.pass { background: #e6f4ea; color: #1e6b34; border: 1px solid #a7d7b4; }
.banner.fail { background: #fdecea; color: #9b2c2c; border: 1px solid #f1b0aa; }
table { border-collapse: collapse; margin: 8px 0; font-size: 14px; }
th, td { border: 1px solid #e2e8f0; padding: 4px 8px; text-align: left; vertical-align: top; }
th { background: #edf2f7; } tr:nth-child(even) td { background: #fafbfc; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.badge { display: inline-block; padding: 1px 8px; border-radius: 10px; font-size: 12px; font-weight: bold; }
.badge.pass { background: #c6f6d5; color: #22543d; } .badge.fail { background: #fed7d7; color: #822727; }
figure { margin: 18px 0; } figure img { max-width: 100%; height: auto; border: 1px solid #e2e8f0; }
figcaption { font-size: 13px; color: #4a5568; margin-top: 4px; }
code, pre { font-family: "DejaVu Sans Mono", monospace; font-size: 12.5px; }
pre { background: #f4f5f7; padding: 10px; overflow-x: auto; }
td code { white-space: nowrap; } code.command { white-space: pre-wrap; word-break: break-all; background: #f4f5f7; }
table.worst tr.more td { border-top: none; background: white; } table.worst tr:not(.more) td { border-bottom: none; }
.small { font-size: 12px; color: #4a5568; }
footer { margin-top: 40px; font-size: 12px; color: #718096; }
)";

std::string Row(const std::vector<std::string>& cells, bool header = false) {
  std::string s = "<tr>";
  for (const std::string& c : cells) s += (header ? "<th>" : "<td>") + c + (header ? "</th>" : "</td>");
  return s + "</tr>\n";
}

std::string Figures(const ReportContent& c, const std::map<std::string, std::string>& svg, const std::string& section) {
  std::string s;
  for (const ReportFigure& f : c.figures) {
    if (f.section != section) continue;
    s += fmt::format("<figure id=\"fig-{0}\"><h3>{1}</h3><img alt=\"{1}\" src=\"data:image/svg+xml;base64,{2}\">"
                     "<figcaption>{3} <a href=\"figures/{0}\">SVG file</a></figcaption></figure>\n",
                     HtmlEscape(f.file), HtmlEscape(f.title), Base64(svg.at(f.file)), HtmlEscape(f.caption));
  }
  return s;
}

std::string Manifest(const ReportContent& c) {
  const auto& m = c.manifest;
  std::string s = "<table>\n";
  auto item = [&](const std::string& k, const std::string& v) { s += "<tr><th>" + k + "</th><td>" + HtmlEscape(v) + "</td></tr>\n"; };
  item("campaign", c.campaign.name);
  item("campaign file", m.at("campaign_source"));
  item("base scenario", c.campaign.base.name + " (" + c.campaign.scenario_source + ")");
  item("seed", m.at("seed"));
  item("trials", fmt::format("{} recorded of {}{}", c.stats.n, m.at("trials"),
                             m.at("stopped_at").empty() ? "" : ", stopped early at " + m.at("stopped_at")));
  item("program", m.at("program_version"));
  item("run", m.at("start_time") + " to " + (m.at("finish_time").empty() ? "?" : m.at("finish_time")) +
                  (m.at("run_seconds").empty() ? "" : fmt::format(" ({} s of running)", m.at("run_seconds"))));
  item("host", m.at("host"));
  item("campaign hash", m.at("campaign_hash"));
  s += fmt::format("</table>\n<h3>What was varied</h3>\n<p>The input space: d = {} independent standard normals u; each input maps "
                   "its block of u to the value a trial applies.</p>\n<table>\n", c.campaign.inputs.dimension()) +
       Row({"parameter", "input", "block of u", "distribution"}, true);
  for (const Input& in : c.campaign.inputs.inputs()) {
    const Dispersion& d = in.law;
    s += Row({"<code>" + HtmlEscape(d.parameter) + "</code>", HtmlEscape(d.name == d.parameter ? "" : d.name), in.Block(),
              HtmlEscape(d.Describe())});
  }
  s += "</table>\n<details><summary>The campaign file as run</summary><pre>" + HtmlEscape(c.campaign.text) + "</pre></details>\n";
  return s;
}

// Each requirement's verdict, then the pass rate as the verdict on all of them together.
std::vector<analysis::RequirementVerdict> AllVerdicts(const analysis::CampaignStatistics& s) {
  std::vector<analysis::RequirementVerdict> all = s.requirements;
  all.push_back({"every requirement (trial passes)", s.passed, s.n, s.pass, analysis::LowerBound(s.passed, s.n, s.confidence)});
  return all;
}

// A channel's rate fit as table cells: trials, alpha [interval], beta [interval].
std::array<std::string, 3> RateCells(const analysis::ChannelRates& ch) {
  switch (ch.kind) {
    case analysis::ChannelRates::Kind::kLine:
      return {std::to_string(ch.fit.n), fmt::format("{:.4f} [{:.4f}, {:.4f}]", ch.fit.alpha, ch.fit.alpha_lower, ch.fit.alpha_upper),
              fmt::format("{:+.4f} [{:+.4f}, {:+.4f}]", ch.fit.beta, ch.fit.beta_lower, ch.fit.beta_upper)};
    case analysis::ChannelRates::Kind::kOneGain:
      return {std::to_string(ch.k.size()),
              fmt::format("{:.4f} [{:.4f}, {:.4f}] (one gain k = {:g}: mean k_hat / k)", ch.ratio, ch.ratio_lower, ch.ratio_upper, ch.k[0]),
              "-"};
    case analysis::ChannelRates::Kind::kNoWindows:
      break;
  }
  return {std::to_string(ch.k.size()), "no decay windows (nothing to recover from)", "-"};
}

// What the rate section can show of channels with one gain only, or "" if there are none.
std::string OneGainText(const ReportContent& c) {
  std::string channels;
  for (const analysis::ChannelRates& ch : c.rates) {
    if (ch.kind == analysis::ChannelRates::Kind::kOneGain) {
      channels += fmt::format("{}{} with k = {:g} 1/s", channels.empty() ? "" : ", ", ch.channel, ch.k.front());
    }
  }
  if (channels.empty()) return "";
  return "One gain only (" + channels + " in every trial): one gain cannot give the line k_hat = alpha k + beta or its beta, "
         "so the figure shows how the identified k_hat spread about k, and alpha is estimated as mean k_hat / k.";
}

// A command as a Markdown code span; inside a table its pipes still need escaping.
std::string MarkdownCode(const std::string& command) {
  std::string s;
  for (const char ch : command) s += ch == '|' ? std::string("\\|") : ch == '\n' ? std::string(" ") : std::string(1, ch);
  return "`` " + s + " ``";
}

std::string Verdicts(const ReportContent& c) {
  const analysis::CampaignStatistics& s = c.stats;
  const std::string conf = fmt::format("{:.0f}%", 100 * s.confidence);
  std::string out = "<table>\n" + Row({"requirement", "met", "claim at " + conf + " confidence", "failure rate [" + conf + " interval]", ""}, true);
  for (const analysis::RequirementVerdict& v : AllVerdicts(s)) {
    out += Row({HtmlEscape(v.text), fmt::format("{} / {}", v.met, v.n), "met in &ge; " + Percent(v.lower_bound) + " of cases",
                fmt::format("{} [{}, {}]", Percent(1 - v.rate.estimate), Percent(1 - v.rate.upper), Percent(1 - v.rate.lower)),
                v.met == v.n ? "<span class=\"badge pass\">met in every trial</span>"
                             : fmt::format("<span class=\"badge fail\">{} violations</span>", v.n - v.met)});
  }
  out += "</table>\n";
  out += fmt::format("<p class=\"small\">The claim is the one-sided Clopper-Pearson bound; the failure-rate interval is two-sided "
                     "Clopper-Pearson. With no failures, {} trials prove &ldquo;met in &ge; 99%&rdquo; at {} confidence.</p>\n",
                     analysis::TrialsNeeded(0.99, s.confidence), conf);
  return out;
}

std::string MetricTable(const ReportContent& c) {
  const std::string conf = fmt::format("{:.0f}%", 100 * c.stats.confidence);
  std::string s = "<table>\n" + Row({"metric", "what it is", "unit", "mean [" + conf + "]", "median [" + conf + "]", "95th percentile [" + conf + "]", "min", "max"}, true);
  for (const analysis::MetricSummary& m : c.stats.metrics) {
    const auto [lo, hi] = std::minmax_element(m.values.begin(), m.values.end());
    auto iv = [](double e, double a, double b) { return FormatNumber(e) + " <span class=\"small\">[" + FormatNumber(a) + ", " + FormatNumber(b) + "]</span>"; };
    const MetricDef* def = FindMetric(m.name);
    s += "<tr><td><code>" + m.name + "</code></td><td>" + HtmlEscape(def != nullptr ? def->label : "") + "</td><td>" +
         HtmlEscape(MetricUnit(m.name)) + "</td><td class=\"num\">" +
         iv(m.mean.mean, m.mean.lower, m.mean.upper) + "</td><td class=\"num\">" + iv(m.median.estimate, m.median.lower, m.median.upper) +
         "</td><td class=\"num\">" + iv(m.p95.estimate, m.p95.lower, m.p95.upper) + "</td><td class=\"num\">" + FormatAgainst(*lo, m.name, c.campaign.requirements) +
         "</td><td class=\"num\">" + FormatAgainst(*hi, m.name, c.campaign.requirements) + "</td></tr>\n";
  }
  return s + "</table>\n<p class=\"small\">Mean: Student-t interval; median and 95th percentile: distribution-free order-statistic bounds "
             "(&plusmn;inf where the sample is too small).</p>\n";
}

std::string RateTable(const ReportContent& c) {
  std::string s = "<table>\n" + Row({"channel", "trials", "alpha [interval]", "beta [interval] 1/s", "rates from series fits"}, true);
  for (const analysis::ChannelRates& ch : c.rates) {
    const auto [trials, alpha, beta] = RateCells(ch);
    s += Row({ch.channel, trials, alpha, beta, ch.kind == analysis::ChannelRates::Kind::kNoWindows ? "-" : std::to_string(ch.from_series)});
  }
  return s + "</table>\n";
}

std::string DriverTable(const ReportContent& c) {
  if (c.drivers.empty()) return "<p>No dispersed input varies with " + HtmlEscape(c.drivers_target) + ".</p>\n";
  std::string s = "<table>\n" + Row({"input", "with", "Spearman rho"}, true);
  for (const analysis::InputLink& l : c.drivers) {
    s += Row({"<code>" + HtmlEscape(l.input) + "</code>", HtmlEscape(l.target), fmt::format("{:+.3f}", l.rho)});
  }
  return s + "</table>\n";
}

// The Sobol' indices as rows of cells: requirement, input, first order [interval], total [interval].
std::vector<std::vector<std::string>> SobolRows(const ReportContent& c) {
  std::vector<std::vector<std::string>> rows;
  for (const analysis::SobolIndices& s : c.sobol) {
    if (!s.undefined.empty()) {
      rows.push_back({s.output, "(undefined: " + s.undefined + ")", "", ""});
      continue;
    }
    for (const analysis::SobolIndex& x : s.inputs) {
      rows.push_back({s.output, x.input, fmt::format("{:.3f} [{:.3f}, {:.3f}]", x.first, x.first_lower, x.first_upper),
                      fmt::format("{:.3f} [{:.3f}, {:.3f}]", x.total, x.total_lower, x.total_upper)});
    }
  }
  return rows;
}

const std::vector<std::string> kSobolHeader = {"margin of", "input", "first-order index (Saltelli)", "total index (Jansen)"};

std::string SobolTable(const ReportContent& c) {
  if (c.sobol.empty()) return "";
  std::string s = fmt::format("<h3>Sobol' indices</h3>\n<p>How much of each requirement's margin's variance each input explains alone "
                              "(first order) and with its interactions (total), from the pick-freeze design of {} rows per matrix; "
                              "{:.0f}% bootstrap intervals.</p>\n<table>\n",
                              c.sobol.front().rows, 100 * c.options.confidence);
  std::vector<std::string> head;
  for (const std::string& h : kSobolHeader) head.push_back(HtmlEscape(h));
  s += Row(head, true);
  for (const auto& r : SobolRows(c)) s += Row({HtmlEscape(r[0]), "<code>" + HtmlEscape(r[1]) + "</code>", r[2], r[3]});
  return s + "</table>\n";
}

std::string WorstTable(const ReportContent& c) {
  if (c.worst.empty()) return "<p>No trials recorded.</p>\n";
  std::vector<std::string> head = {"trial", "outcome"};
  for (const auto& [name, v] : c.worst.front().metrics) head.push_back("<code>" + HtmlEscape(WithUnit(name)) + "</code>");
  std::string s = "<table class=\"worst\">\n" + Row(head, true);
  for (const WorstTrial& w : c.worst) {
    std::vector<std::string> cells = {"<b>" + std::to_string(w.trial) + "</b>",
                                      HtmlEscape(w.outcome) + (w.detail.empty() ? "" : "<br><span class=\"small\">" + HtmlEscape(w.detail) + "</span>")};
    for (const auto& [name, v] : w.metrics) cells.push_back(FormatAgainst(v, name, c.campaign.requirements));
    s += Row(cells);
    s += fmt::format("<tr class=\"more\"><td></td><td colspan=\"{}\"><span class=\"small\">{}</span><br><code class=\"command\">{}</code></td></tr>\n",
                     cells.size() - 1, HtmlEscape(w.inputs), HtmlEscape(w.replay));
  }
  return s + "</table>\n";
}

}  // namespace

std::string ReportHtml(const ReportContent& c, const std::map<std::string, std::string>& svg) {
  const analysis::CampaignStatistics& s = c.stats;
  const bool all_pass = s.n > 0 && s.passed == s.n;
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>dasr report: " +
                  HtmlEscape(c.campaign.name) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<main>\n";
  h += "<h1>Campaign " + HtmlEscape(c.campaign.name) + "</h1>\n";
  h += "<p class=\"desc\">" + HtmlEscape(c.campaign.description) +
       fmt::format(" &mdash; {} {} of scenario ", c.search ? c.search->found.search.evaluations : c.campaign.trials,
                   c.search ? "evaluations of a search" : "trials") +
       HtmlEscape(c.campaign.base.name) + "</p>\n";
  h += fmt::format("<div class=\"banner {}\">{}</div>\n", all_pass ? "pass" : "fail",
                   HtmlEscape(c.findings.empty() ? "" : c.findings.front()));
  h += "<h2 id=\"findings\">What this campaign shows</h2>\n<ul>\n";
  for (const std::string& f : c.findings) h += "<li>" + HtmlEscape(f) + "</li>\n";
  h += "</ul>\n" + (c.subset   ? SubsetSectionHtml(c, Figures(c, svg, "rare"))
                    : c.search ? SearchSectionHtml(c, Figures(c, svg, "search"))
                               : "<h2 id=\"verdicts\">Requirement verdicts</h2>\n" + Verdicts(c));
  h += "<h2 id=\"manifest\">What was run</h2>\n" + Manifest(c);
  h += "<h2 id=\"distributions\">Metric distributions</h2>\n" + Figures(c, svg, "metrics");
  h += "<h3>Every metric</h3>\n" + MetricTable(c);
  const std::string others = Figures(c, svg, "other_metrics");
  if (!others.empty()) h += "<details><summary>Distributions of the other metrics</summary>\n" + others + "</details>\n";
  h += "<h2 id=\"envelopes\">Errors over time</h2>\n";
  const std::string env = Figures(c, svg, "envelopes");
  h += env.empty() ? "<p>No time series were retained (see [retention] in the campaign file).</p>\n" : env;
  h += "<h2 id=\"rates\">Convergence rate against gain</h2>\n" + (OneGainText(c).empty() ? "" : "<p>" + HtmlEscape(OneGainText(c)) + "</p>\n") + Figures(c, svg, "rates") + RateTable(c);
  h += "<h2 id=\"drivers\">What drives " + HtmlEscape(c.drivers_target) + "</h2>\n" + DriverTable(c) + SobolTable(c) + Figures(c, svg, "drivers");
  h += FailureSectionHtml(c, Figures(c, svg, "failures"));
  h += "<h2 id=\"worst\">Worst trials</h2>\n<p>" +
       WorstTrialsIntro(c, [](const std::string& x) { return "<code>" + HtmlEscape(x) + "</code>"; }, HtmlEscape) + "</p>\n" +
       WorstTable(c);
  h += "<footer>Written by " + HtmlEscape(c.manifest.at("program_version")) + " <code>dasr report</code> from " +
       HtmlEscape(c.dir) + ". Figures: gnuplot; intervals at " + fmt::format("{:.0f}%", 100 * s.confidence) + " confidence.</footer>\n";
  return h + "</main>\n</body>\n</html>\n";
}

std::string ReportMarkdown(const ReportContent& c) {
  const analysis::CampaignStatistics& s = c.stats;
  const std::string conf = fmt::format("{:.0f}%", 100 * s.confidence);
  auto e = MarkdownEscape;
  std::string m = "# Campaign " + e(c.campaign.name) + "\n\n";
  for (const std::string& f : c.findings) m += "- " + e(f) + "\n";
  if (c.subset) {
    m += SubsetSectionMarkdown(c);
  } else if (c.search) {
    m += SearchSectionMarkdown(c);
  } else {
    m += "\n## Requirement verdicts\n\n| requirement | met | claim at " + conf + " confidence | failure rate [" + conf + " interval] |\n|---|---|---|---|\n";
    for (const analysis::RequirementVerdict& v : AllVerdicts(s)) {
      m += fmt::format("| {} | {} / {} | met in >= {} of cases | {} [{}, {}] |\n", e(v.text), v.met, v.n, Percent(v.lower_bound),
                       Percent(1 - v.rate.estimate), Percent(1 - v.rate.upper), Percent(1 - v.rate.lower));
    }
  }
  m += "\n## What was run\n\n| | |\n|---|---|\n";
  for (const char* key : {"campaign_name", "campaign_source", "seed", "trials", "stopped_at", "program_version", "start_time",
                          "finish_time", "run_seconds", "host", "campaign_hash"}) {
    if (!c.manifest.at(key).empty()) m += fmt::format("| {} | {} |\n", key, e(c.manifest.at(key)));
  }
  m += fmt::format("\nInput space: d = {}.\n\n| parameter | block of u | distribution |\n|---|---|---|\n", c.campaign.inputs.dimension());
  for (const Input& in : c.campaign.inputs.inputs()) m += "| " + e(in.law.parameter) + " | " + in.Block() + " | " + e(in.law.Describe()) + " |\n";
  m += "\n## Metrics\n\n| metric | unit | mean [" + conf + "] | median [" + conf + "] | 95th percentile [" + conf + "] |\n|---|---|---|---|---|\n";
  for (const analysis::MetricSummary& x : s.metrics) {
    m += fmt::format("| {} | {} | {} [{}, {}] | {} [{}, {}] | {} [{}, {}] |\n", e(x.name), e(MetricUnit(x.name)), FormatNumber(x.mean.mean), FormatNumber(x.mean.lower), FormatNumber(x.mean.upper),
                     FormatNumber(x.median.estimate), FormatNumber(x.median.lower), FormatNumber(x.median.upper), FormatNumber(x.p95.estimate), FormatNumber(x.p95.lower), FormatNumber(x.p95.upper));
  }
  m += "\n## Convergence rate against gain (k_hat = alpha k + beta)\n\n" + (OneGainText(c).empty() ? "" : e(OneGainText(c)) + "\n\n") + "| channel | trials | alpha | beta [1/s] |\n|---|---|---|---|\n";
  for (const analysis::ChannelRates& ch : c.rates) {
    const auto [trials, alpha, beta] = RateCells(ch);
    m += fmt::format("| {} | {} | {} | {} |\n", ch.channel, trials, alpha, beta);
  }
  m += "\n## What drives " + e(c.drivers_target) + "\n\n| input | with | Spearman rho |\n|---|---|---|\n";
  for (const analysis::InputLink& l : c.drivers) m += fmt::format("| {} | {} | {:+.3f} |\n", e(l.input), e(l.target), l.rho);
  if (!c.sobol.empty()) {
    m += "\n### Sobol' indices\n\n|";
    for (const std::string& h : kSobolHeader) m += " " + e(h) + " |";
    m += "\n|---|---|---|---|\n";
    for (const auto& r : SobolRows(c)) m += "| " + e(r[0]) + " | " + e(r[1]) + " | " + r[2] + " | " + r[3] + " |\n";
  }
  m += FailureSectionMarkdown(c);
  m += "\n## Worst trials\n\n" + WorstTrialsIntro(c, MarkdownCode, MarkdownEscape) + "\n\n| trial | outcome | ";
  const std::vector<std::pair<std::string, double>> shown = c.worst.empty() ? decltype(shown){} : c.worst.front().metrics;
  for (const auto& [name, v] : shown) m += e(WithUnit(name)) + " | ";
  m += "reproduce with |\n|---|---|";
  for (std::size_t k = 0; k <= shown.size(); ++k) m += "---|";
  m += "\n";
  for (const WorstTrial& w : c.worst) {
    m += fmt::format("| {} | {} | ", w.trial, e(w.outcome + (w.detail.empty() ? "" : ": " + w.detail)));
    for (const auto& [name, v] : w.metrics) m += FormatAgainst(v, name, c.campaign.requirements) + " | ";
    m += MarkdownCode(w.replay) + " |\n";
  }
  m += "\n## Figures\n\n";
  for (const ReportFigure& f : c.figures) m += "![" + e(f.title) + "](figures/" + f.file + ")\n\n" + e(f.caption) + "\n\n";
  return m;
}

}  // namespace dasr
