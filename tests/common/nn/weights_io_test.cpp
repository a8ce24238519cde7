// PolicyWeights round trips, and the errors a mismatched or corrupt message gives.
#include "common/nn/weights_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "common/error.h"
#include "tests/temp_dir.h"

namespace qs::nn {
namespace {

PolicyNetConfig Small(int64_t hidden = 8) {
  PolicyNetConfig c;
  c.image_size = 36;
  c.conv1_channels = 2;
  c.conv2_channels = 2;
  c.conv3_channels = 2;
  c.encoder_features = 4;
  c.action_features = 4;
  c.lstm_hidden = hidden;
  c.head_hidden = 4;
  return c;
}

std::string ErrorOf(const PolicyWeights& msg, PolicyNet* net) {
  try {
    LoadWeightsProto(msg, net);
  } catch (const LayoutError& e) {
    return e.what();
  }
  return "";
}

TEST(WeightsIoTest, RoundTripThroughMessageAndFile) {
  PolicyNet a(Small());
  PolicyNetConfig other = Small();
  other.init_seed = 5;
  PolicyNet b(other);
  const PolicyWeights msg = ToWeightsProto(a, 42);
  EXPECT_EQ(msg.layout_size(), static_cast<int>(a.layout().tensors().size()));
  EXPECT_EQ(LoadWeightsProto(msg, &b), 42u);
  EXPECT_TRUE(std::equal(a.params(), a.params() + a.num_params(), b.params()));

  const qs::testing::TempDir tmp;
  const std::string path = tmp / "weights.pb";
  SaveWeightsFile(path, msg);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const PolicyWeights back = LoadWeightsFile(path);
  EXPECT_EQ(back.version(), 42u);
  EXPECT_EQ(back.parameters_size(), a.num_params());
  std::filesystem::remove(path);
  EXPECT_THROW(LoadWeightsFile(path), IoError);
}

TEST(WeightsIoTest, DifferentLayoutIsAClearError) {
  PolicyNet a(Small(8)), b(Small(6));
  const std::string err = ErrorOf(ToWeightsProto(a, 1), &b);
  EXPECT_NE(err.find("layout hash"), std::string::npos) << err;
  EXPECT_NE(err.find("lstm.weight_ih"), std::string::npos) << err;  // the first tensor that differs
  EXPECT_NE(err.find("[32, 16]"), std::string::npos) << err;        // 4H x concat in the weights
}

// Weights of the full network are refused by an ablated one (and back), naming the first tensor
// that the other network lacks or shapes differently; nothing is written.
TEST(WeightsIoTest, AblatedAndFullLayoutsRefuseEachOther) {
  PolicyNetConfig no_depth_cfg = Small();
  no_depth_cfg.inputs.image[0] = false;
  PolicyNet full(Small()), no_depth(no_depth_cfg);
  const std::vector<float> before(no_depth.params(), no_depth.params() + no_depth.num_params());
  const std::string err = ErrorOf(ToWeightsProto(full, 1), &no_depth);
  EXPECT_NE(err.find("layout hash"), std::string::npos) << err;
  EXPECT_NE(err.find("depth.conv1.weight"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;  // one line
  EXPECT_TRUE(std::equal(before.begin(), before.end(), no_depth.params()));
  EXPECT_NE(ErrorOf(ToWeightsProto(no_depth, 1), &full).find("layout hash"), std::string::npos);
}

TEST(WeightsIoTest, CorruptMessagesAreRejectedWithoutTouchingTheWeights) {
  PolicyNet a(Small()), b(Small());
  b.params()[0] = 123.0f;
  PolicyWeights short_msg = ToWeightsProto(a, 1);
  short_msg.mutable_parameters()->RemoveLast();
  EXPECT_NE(ErrorOf(short_msg, &b).find("values"), std::string::npos);
  PolicyWeights nan_msg = ToWeightsProto(a, 1);
  nan_msg.set_parameters(3, std::nanf(""));
  EXPECT_NE(ErrorOf(nan_msg, &b).find("not finite"), std::string::npos);
  PolicyWeights renamed = ToWeightsProto(a, 1);
  renamed.mutable_layout(0)->set_name("depth.conv0.weight");  // hash still claims the right layout
  EXPECT_NE(ErrorOf(renamed, &b).find("does not match"), std::string::npos);
  EXPECT_EQ(b.params()[0], 123.0f);
}

}  // namespace
}  // namespace qs::nn
