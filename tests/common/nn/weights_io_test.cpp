// PolicyWeights round trips, and the errors a mismatched or corrupt message gives.
#include "common/nn/weights_io.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/io/temp_dir.h"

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

  const qs::io::TempDir tmp;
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

// The shipped form: ToFp16Weights (qs-export weights --fp16) rounds every parameter to fp16
// (nearest, ties to even), halves the file, and the one loader reads it back.
TEST(WeightsIoTest, Fp16WeightsLoadAsTheRoundedValues) {
  const io::TempDir tmp;
  PolicyNet a(Small());
  float* p = a.params();
  // Ties between fp16 neighbours (1 + 2^-11 rounds down to even, 1 + 3 * 2^-11 up), an fp16
  // subnormal, the largest fp16, zero of both signs; the rest stays the initialisation.
  const float special[] = {1.0f + std::ldexp(1.0f, -11), 1.0f + 3 * std::ldexp(1.0f, -11), 3e-7f, -65504.0f, 0.0f,
                           -0.0f, 1e-9f, 0.1f};
  std::copy(std::begin(special), std::end(special), p);
  const std::string in = tmp.path() + "/w.pb", out = tmp.path() + "/w16.pb";
  SaveWeightsFile(in, ToWeightsProto(a, 9));
  SaveWeightsFile(out, ToFp16Weights(LoadWeightsFile(in)));
  EXPECT_LT(std::filesystem::file_size(out), 0.6 * std::filesystem::file_size(in));
  PolicyNet b(Small());
  EXPECT_EQ(LoadWeightsProto(LoadWeightsFile(out), &b), 9u);
  int changed = 0;
  for (int64_t i = 0; i < a.num_params(); ++i) {
    const float want = static_cast<float>(Eigen::half(p[i]));
    ASSERT_EQ(b.params()[i], want) << "parameter " << i << " = " << p[i];
    ASSERT_EQ(std::signbit(b.params()[i]), std::signbit(want)) << "parameter " << i;
    changed += b.params()[i] != p[i];
  }
  EXPECT_EQ(b.params()[0], 1.0f);
  EXPECT_EQ(b.params()[1], 1.0f + std::ldexp(1.0f, -9));
  EXPECT_GT(changed, a.num_params() / 2) << "nothing was rounded";
  // The bit patterns themselves, little-endian: 1.0 is 0x3c00, 0.1 rounds to 0x2e66.
  const PolicyWeights half = ToFp16Weights(ToWeightsProto(a, 9));
  const std::string& bits = half.parameters_fp16();
  EXPECT_EQ(static_cast<unsigned char>(bits[0]), 0x00);
  EXPECT_EQ(static_cast<unsigned char>(bits[1]), 0x3c);
  EXPECT_EQ(static_cast<unsigned char>(bits[14]), 0x66);
  EXPECT_EQ(static_cast<unsigned char>(bits[15]), 0x2e);
  // Beyond fp16's range, or fp16 already: an error naming the parameter or the problem.
  p[5] = 70000.0f;
  try {
    ToFp16Weights(ToWeightsProto(a, 9));
    FAIL() << "70000 became an fp16 infinity";
  } catch (const LayoutError& e) {
    EXPECT_NE(std::string(e.what()).find("weights value 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ToFp16Weights(LoadWeightsFile(out)), LayoutError);
}

TEST(WeightsIoTest, Fp16MessagesWithBothFormsOrOddBytesAreRejected) {
  PolicyNet a(Small()), b(Small());
  b.params()[0] = 123.0f;
  PolicyWeights both = ToWeightsProto(a, 1);
  both.set_parameters_fp16(std::string(2 * static_cast<size_t>(a.num_params()), '\0'));
  EXPECT_NE(ErrorOf(both, &b).find("both"), std::string::npos);
  PolicyWeights odd = ToWeightsProto(a, 1);
  odd.clear_parameters();
  odd.set_parameters_fp16(std::string(2 * static_cast<size_t>(a.num_params()) - 1, '\0'));
  EXPECT_NE(ErrorOf(odd, &b).find("whole number"), std::string::npos);
  PolicyWeights short16 = ToWeightsProto(a, 1);
  short16.clear_parameters();
  short16.set_parameters_fp16(std::string(2 * static_cast<size_t>(a.num_params()) - 2, '\0'));
  EXPECT_NE(ErrorOf(short16, &b).find("fp16 values"), std::string::npos);
  PolicyWeights inf16 = ToWeightsProto(a, 1);
  inf16.clear_parameters();
  std::string bytes(2 * static_cast<size_t>(a.num_params()), '\0');
  bytes[6] = '\x00';
  bytes[7] = '\x7c';  // parameter 3 = +inf (0x7c00)
  inf16.set_parameters_fp16(bytes);
  EXPECT_NE(ErrorOf(inf16, &b).find("not finite"), std::string::npos);
  EXPECT_EQ(b.params()[0], 123.0f);
}

}  // namespace
}  // namespace qs::nn
