// The MPI wire format: what rank 0 decodes is bit for bit what the computing rank encoded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "cluster/wire.h"

namespace dasr::cluster {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

TEST(Wire, TrialOutputsRoundTripBitForBit) {
  TrialOutput a;
  a.row = {42, "requirement_violated", "max_position_error_m < 2e-3", "{\"x\": [1, 2]}", "[0.5,-1.25]", {}, {"balance_arm_singular", "", "floor"},
           "[-2.5,null]"};
  a.row.metrics = {0.1, -0.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                   std::nextafter(1.0, 2.0), 5e-324};
  a.series = std::string("t_s,e\n0,1\n", 10) + std::string(1, '\0') + "tail";  // any bytes
  TrialOutput b;
  b.row.trial = 7;
  const std::vector<TrialOutput> back = DecodeBatch(EncodeBatch({a, b}));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].row.trial, 42);
  EXPECT_EQ(back[0].row.outcome, a.row.outcome);
  EXPECT_EQ(back[0].row.detail, a.row.detail);
  EXPECT_EQ(back[0].row.inputs, a.row.inputs);
  EXPECT_EQ(back[0].row.u, a.row.u);
  EXPECT_EQ(back[0].row.texts, a.row.texts);
  EXPECT_EQ(back[0].row.margins, a.row.margins);
  EXPECT_EQ(back[0].series, a.series);
  ASSERT_EQ(back[0].row.metrics.size(), a.row.metrics.size());
  for (std::size_t i = 0; i < a.row.metrics.size(); ++i) EXPECT_TRUE(SameBits(back[0].row.metrics[i], a.row.metrics[i])) << i;
  EXPECT_EQ(back[1].row.trial, 7);
  EXPECT_TRUE(back[1].row.metrics.empty());
}

TEST(Wire, TruncatedOrPaddedMessagesAreRefused) {
  TrialOutput a;
  a.row.trial = 1;
  a.row.metrics = {1.0, 2.0};
  const std::string bytes = EncodeBatch({a});
  EXPECT_THROW(DecodeBatch(bytes.substr(0, bytes.size() - 1)), std::runtime_error);
  EXPECT_THROW(DecodeBatch(bytes + "x"), std::runtime_error);
  const std::map<std::string, std::string> texts = {{"/a/campaign.toml", "name = \"x\"\n"}, {"/b/robot.toml", ""}};
  EXPECT_EQ(DecodeTexts(EncodeTexts(texts)), texts);
}

}  // namespace
}  // namespace dasr::cluster
