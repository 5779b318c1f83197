// The report's data reductions and escapes, each against a closed form or an independent program.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "reports/escape.h"
#include "reports/report_data.h"
#include "support/program.h"

namespace dasr {
namespace {

TEST(Histogram, EveryValueInOneBinWithTheRiceRuleAndLogBins) {
  std::vector<double> x;
  for (int i = 1; i <= 1000; ++i) x.push_back(std::pow(10.0, -12.0 + 6.0 * i / 1000.0));  // 1e-12 .. 1e-6
  ASSERT_TRUE(WantsLogAxis(x));
  const Histogram h = MakeHistogram(x, /*log_x=*/true);
  ASSERT_EQ(h.counts.size(), 20u);  // ceil(2 * 1000^(1/3)) = 20
  EXPECT_EQ(std::accumulate(h.counts.begin(), h.counts.end(), std::int64_t{0}), 1000);
  // Log-uniform values: equal counts in bins equal in log x, and edges a constant factor apart.
  for (std::int64_t c : h.counts) EXPECT_NEAR(c, 50, 1);
  EXPECT_NEAR(h.edges[1] / h.edges[0], std::pow(10.0, (6.0 - 0.006) / 20), 1e-9);
  EXPECT_DOUBLE_EQ(h.edges.back(), x.back());
  EXPECT_FALSE(WantsLogAxis({1.0, 50.0}));
  EXPECT_FALSE(WantsLogAxis({-1.0, 500.0}));
  const Histogram constant = MakeHistogram({3.0, 3.0, 3.0}, false);
  ASSERT_EQ(constant.counts.size(), 1u);
  EXPECT_EQ(constant.counts[0], 3);
}

TEST(EmpiricalCdf, StepsAtEveryOrderStatisticWithTheDkwBand) {
  const std::vector<EcdfVertex> v = EmpiricalCdf({3.0, 1.0, 2.0, 4.0}, 0.9);
  ASSERT_EQ(v.size(), 8u);
  const double eps = std::sqrt(std::log(20.0) / 8.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(v[2 * i].x, i + 1.0);
    EXPECT_DOUBLE_EQ(v[2 * i].f, i / 4.0);  // just before the step
    EXPECT_DOUBLE_EQ(v[2 * i + 1].f, (i + 1) / 4.0);
    EXPECT_DOUBLE_EQ(v[2 * i + 1].upper, std::min(1.0, (i + 1) / 4.0 + eps));
    EXPECT_DOUBLE_EQ(v[2 * i + 1].lower, std::max(0.0, (i + 1) / 4.0 - eps));
  }
  // Thinned to at most 1000 steps, still ending at F = 1 on the largest value.
  std::vector<double> many(10001);
  std::iota(many.begin(), many.end(), 0.0);
  const std::vector<EcdfVertex> thin = EmpiricalCdf(many, 0.9, 1000);
  EXPECT_LE(thin.size(), 2002u);
  EXPECT_EQ(thin.back().x, 10000.0);
  EXPECT_EQ(thin.back().f, 1.0);
}

TEST(Envelope, QuantilesOfKnownTracesAtEveryTime) {
  // Traces y_k(t) = k t for k = 0..20, sampled at different times: at any t the 5%, 50% and 95%
  // quantiles (type 7) are 1 t, 10 t and 19 t.
  std::vector<Trace> traces;
  for (int k = 0; k <= 20; ++k) {
    Trace tr;
    const double h = 0.01 * (1 + k % 3);
    for (int i = 0; i * h < 2.0 - 1e-9; ++i) tr.t.push_back(i * h), tr.y.push_back(k * i * h);
    tr.t.push_back(2.0), tr.y.push_back(2.0 * k);
    traces.push_back(tr);
  }
  const Envelope e = MakeEnvelope(traces, 41);
  ASSERT_EQ(e.t.size(), 41u);
  for (std::size_t i = 0; i < e.t.size(); ++i) {
    EXPECT_NEAR(e.p05[i], 1.0 * e.t[i], 1e-9);
    EXPECT_NEAR(e.median[i], 10.0 * e.t[i], 1e-9);
    EXPECT_NEAR(e.p95[i], 19.0 * e.t[i], 1e-9);
    EXPECT_EQ(e.count[i], 21);
  }
  // A trace that ends early counts only up to its end.
  traces.push_back({{0.0, 1.0}, {0.0, 1000.0}});
  const Envelope late = MakeEnvelope(traces, 41);
  EXPECT_EQ(late.count.front(), 22);
  EXPECT_EQ(late.count.back(), 21);
}

TEST(Escape, HtmlShellMarkdownAndBase64) {
  EXPECT_EQ(HtmlEscape("<a href=\"x\">it's & </a>"), "&lt;a href=&quot;x&quot;&gt;it&#39;s &amp; &lt;/a&gt;");
  // RFC 4648 section 10 test vectors.
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(MarkdownEscape("a|b_c\nd"), "a\\|b\\_c d");
  // The shell itself reads each quoted word back to the original text.
  for (const std::string word : {"runs/default", "it's a dir", "$(touch /tmp/x) `id` \"q\" \\ ; & |", "", "a'b'c"}) {
    const testing::Result r = testing::RunCommand("printf '%s' " + ShellQuote(word));
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.output, word) << ShellQuote(word);
  }
  EXPECT_EQ(ShellQuote("runs/default"), "runs/default");
}

}  // namespace
}  // namespace dasr
