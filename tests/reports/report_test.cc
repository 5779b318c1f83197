// The campaign report as its reader gets it: `dasr run` ends by writing it, user text is escaped,
// the figures are inline and the same as the SVG files, the replay commands reproduce their
// trials, and headless Chromium renders the page with every image.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "reports/escape.h"
#include "support/program.h"

namespace dasr {
namespace {

namespace fs = std::filesystem;
using testing::Dasr;
using testing::ReadAll;
using testing::Result;
using testing::RunCommand;

constexpr const char* kEvil = "<script>alert(\"x\")</script> & 'quoted' @macro $HOME `id`";

// The small test campaign with user text that must be escaped everywhere it appears.
fs::path WriteEvilCampaign(const fs::path& dir) {
  std::string text = testing::TestCampaignText("small", "settle_S1.toml");  // a path at rest: rates to draw
  text.insert(text.find("trials = 40"), "description = '''" + std::string(kEvil) + "'''\n");
  const std::string mass = "parameter = \"robot.base.mass_kg\"\n";
  text.replace(text.find(mass), mass.size(), mass + "name = \"<i>stream</i> & 'x'\"\n");
  fs::create_directories(dir);
  const fs::path path = dir / "evil.toml";
  std::ofstream(path) << text;
  return path;
}

std::string Chromium(const std::string& args) {
  const Result r = RunCommand("timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
                              "--no-first-run --hide-scrollbars --user-data-dir=$(mktemp -d) " + args);
  EXPECT_EQ(r.exit_code, 0) << "headless Chromium failed (install it with scripts/install-deps):\n" << r.output;
  return r.output;
}

TEST(Report, RunEndsWithASelfContainedEscapedReportThatChromiumRendersWhole) {
  const fs::path root = testing::TempDir("report");
  const fs::path campaign = WriteEvilCampaign(root);
  const fs::path out = root / "it's a <report> dir";
  const Result run = Dasr("run " + ShellQuote(campaign.string()) + " --threads 2 --out " + ShellQuote(out.string()));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const fs::path html_path = out / "report" / "report.html";
  EXPECT_NE(run.output.find("report: " + html_path.string()), std::string::npos) << run.output;

  // Files: the page, the Markdown summary, the figures; nothing half-written left beside them.
  const std::string html = ReadAll(html_path), md = ReadAll(out / "report" / "report.md");
  ASSERT_FALSE(html.empty());
  ASSERT_FALSE(md.empty());
  EXPECT_FALSE(fs::exists(out / "report.partial"));
  EXPECT_FALSE(fs::exists(out / "report.old"));
  int figures = 0;
  for (const auto& entry : fs::directory_iterator(out / "report" / "figures")) {
    const std::string svg = ReadAll(entry.path()), name = entry.path().filename().string();
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    // Inline in the page, byte for byte the file; linked from the summary.
    EXPECT_NE(html.find("data:image/svg+xml;base64," + Base64(svg) + "\""), std::string::npos) << name;
    EXPECT_NE(md.find("(figures/" + name + ")"), std::string::npos) << name;
    ++figures;
  }
  EXPECT_GE(figures, 5);  // distributions, envelopes, rates, drivers
  for (const char* f : {"envelopes.svg", "rates.svg", "drivers.svg", "dist_max_position_error_m.svg"}) {
    EXPECT_TRUE(fs::exists(out / "report" / "figures" / f)) << f;
  }
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // nothing fetched from the network

  // User text escaped: the description, a stream name, the output folder.
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_NE(html.find(HtmlEscape(kEvil)), std::string::npos);
  EXPECT_EQ(html.find("<i>stream</i>"), std::string::npos);
  EXPECT_NE(html.find(HtmlEscape("<i>stream</i> & 'x'")), std::string::npos);
  EXPECT_EQ(html.find("<report>"), std::string::npos);

  // Content a reader needs.
  for (const char* heading : {"Requirement verdicts", "What was run", "Metric distributions", "Errors over time",
                              "Convergence rate against gain", "What drives", "Worst trials"}) {
    EXPECT_NE(html.find(heading), std::string::npos) << heading;
  }
  EXPECT_NE(html.find("max_position_error_m &lt; 2e-3"), std::string::npos);
  EXPECT_NE(html.find("claim at 90% confidence"), std::string::npos);
  EXPECT_NE(html.find("seed</th><td>7<"), std::string::npos);

  // The first worst trial's command, as the Markdown prints it, reproduces that trial bit for bit.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(md, m, std::regex("`` (.* replay .* [0-9]+) ``"))) << md;
  const Result replay = RunCommand(m[1].str() + " --output " + ShellQuote((root / "replayed.csv").string()));
  EXPECT_EQ(replay.exit_code, 0) << m[1].str() << "\n" << replay.output;
  EXPECT_NE(replay.output.find("bit-for-bit identical to the stored row"), std::string::npos) << replay.output;

  // Chromium: the page alone (copied away from its figures folder) loads every image and has text.
  const fs::path page = root / "alone.html";
  std::string checked = html;
  checked.insert(checked.rfind("</body>"),
                 "<script>window.addEventListener('load', () => { const all = [...document.images];"
                 " const broken = all.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.alt);"
                 " const p = document.createElement('pre'); p.id = 'dasr-check';"
                 " p.textContent = 'images=' + all.length + ' broken=' + broken.length + ' text=' + document.body.innerText.length"
                 " + ' [' + broken.join('|') + ']'; document.body.appendChild(p); });</script>\n");
  std::ofstream(page) << checked;
  const std::string dom = Chromium("--virtual-time-budget=20000 --dump-dom file://" + page.string());
  std::smatch check;
  ASSERT_TRUE(std::regex_search(dom, check, std::regex("images=([0-9]+) broken=([0-9]+) text=([0-9]+)"))) << dom.substr(0, 2000);
  EXPECT_EQ(std::stoi(check[1].str()), figures);
  EXPECT_EQ(std::stoi(check[2].str()), 0) << check[0].str();
  EXPECT_GT(std::stoi(check[3].str()), 3000);

  // And a screenshot (looked at by people; here: it exists, has the window's size and is not blank).
  const fs::path png = root / "report.png";
  std::ofstream(root / "plain.html") << html;
  Chromium("--window-size=1280,6000 --screenshot=" + png.string() + " file://" + (root / "plain.html").string());
  const std::string bytes = ReadAll(png);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(bytes[at])) << 24) | (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) | std::uint32_t(std::uint8_t(bytes[at + 3]));
  };
  EXPECT_EQ(be32(16), 1280u);
  EXPECT_EQ(be32(20), 6000u);
  EXPECT_GT(bytes.size(), 100000u) << "a blank page compresses to a few kB";
  std::printf("measured: %d figures inline, %zu kB page, %zu kB screenshot at %s\n", figures, html.size() / 1024,
              bytes.size() / 1024, png.c_str());
}

TEST(Report, MissingDatabaseExitsWith2AndRerunReplacesTheReportWhole) {
  const Result missing = Dasr("report /nonexistent/campaign");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent/campaign: no campaign database"), std::string::npos) << missing.output;

  const fs::path dir = testing::TempDir("report_again");
  ASSERT_EQ(Dasr("run " + testing::TestCampaign("failing") + " --no-report --out " + dir.string()).exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / "report"));
  const fs::path custom = dir / "elsewhere";
  const Result first = Dasr("report " + dir.string() + " --out " + custom.string() + " --confidence 0.95");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string html = ReadAll(custom / "report.html");
  EXPECT_NE(html.find("claim at 95% confidence"), std::string::npos);
  // Failing trials: the verdict names violations, the drivers are those of failure, and the worst
  // trials start with the ones that did not pass.
  EXPECT_NE(html.find("banner fail"), std::string::npos);
  EXPECT_NE(html.find("What drives failure"), std::string::npos);
  EXPECT_NE(html.find("numerical_failure"), std::string::npos);
  std::ofstream(custom / "figures" / "stale.svg") << "from before";
  ASSERT_EQ(Dasr("report " + dir.string() + " --out " + custom.string() + "/").exit_code, 0);  // a trailing slash too
  EXPECT_FALSE(fs::exists(custom / "figures" / "stale.svg"));  // replaced whole, not patched
  EXPECT_TRUE(fs::exists(custom / "report.html"));

  // A folder that is not a report is never replaced: not the campaign's, not one with other files.
  for (const fs::path& other : {dir, dir.parent_path()}) {
    const Result refused = Dasr("report " + dir.string() + " --out " + other.string());
    EXPECT_EQ(refused.exit_code, 2) << refused.output;
    EXPECT_NE(refused.output.find("not a report folder"), std::string::npos) << refused.output;
  }
  EXPECT_TRUE(fs::exists(dir / "campaign.sqlite"));
}

TEST(Report, AScenarioChangedSinceTheRunIsRefusedNotReportedWrongly) {
  const fs::path dir = testing::TempDir("report_changed");
  fs::create_directories(dir);
  std::string scenario = ReadAll(std::string(DASR_SOURCE_DIR) + "/tests/data/short_S1.toml");
  const std::string robot = "\"../../campaigns/robots/paper.toml\"";
  scenario.replace(scenario.find(robot), robot.size(), "\"robot.toml\"");
  std::ofstream(dir / "short_S1.toml") << scenario;
  const std::string robot_text = ReadAll(std::string(DASR_SOURCE_DIR) + "/campaigns/robots/paper.toml");
  std::ofstream(dir / "robot.toml") << robot_text;
  std::string campaign = ReadAll(testing::TestCampaign("failing"));
  campaign.replace(campaign.find("../short_S1.toml"), 16, "short_S1.toml");
  std::ofstream(dir / "c.toml") << campaign;
  ASSERT_EQ(Dasr("run " + (dir / "c.toml").string() + " --no-report --out " + (dir / "out").string()).exit_code, 0);
  ASSERT_EQ(Dasr("report " + (dir / "out").string()).exit_code, 0);
  // The robot file edited, then (restored) the scenario file edited: each is refused.
  for (const fs::path& edited : {dir / "robot.toml", dir / "short_S1.toml"}) {
    const std::string before = ReadAll(edited);
    std::ofstream(edited, std::ios::app) << "\n# edited after the run\n";
    for (const std::string command : {"report ", "stats ", "fit "}) {
      const Result r = Dasr(command + (dir / "out").string());
      EXPECT_EQ(r.exit_code, 2) << edited << " " << command << r.output;
      EXPECT_NE(r.output.find("have changed since it ran"), std::string::npos) << command << r.output;
    }
    std::ofstream(edited, std::ios::trunc) << before;
  }
  // Resuming with an edited robot file is refused too (rows would mix two robots).
  std::ofstream(dir / "robot.toml", std::ios::app) << "\n# edited\n";
  const Result resumed = Dasr("run " + (dir / "c.toml").string() + " --no-report --out " + (dir / "out").string());
  EXPECT_EQ(resumed.exit_code, 2) << resumed.output;
  EXPECT_NE(resumed.output.find("holds another campaign"), std::string::npos) << resumed.output;
}

}  // namespace
}  // namespace dasr
