// CRC-32C against the RFC 3720 (iSCSI) test vectors and the standard check value, both code paths,
// incremental extension, and masking.
#include "common/io/crc32c.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "common/random.h"

namespace qs::crc32c {
namespace {

TEST(Crc32cTest, Rfc3720Vectors) {
  std::vector<uint8_t> buf(32, 0x00);
  EXPECT_EQ(Value(buf.data(), buf.size()), 0x8a9136aau);
  std::fill(buf.begin(), buf.end(), 0xff);
  EXPECT_EQ(Value(buf.data(), buf.size()), 0x62a8ab43u);
  for (int i = 0; i < 32; ++i) buf[i] = static_cast<uint8_t>(i);
  EXPECT_EQ(Value(buf.data(), buf.size()), 0x46dd794eu);
  for (int i = 0; i < 32; ++i) buf[i] = static_cast<uint8_t>(31 - i);
  EXPECT_EQ(Value(buf.data(), buf.size()), 0x113fdb5cu);
  // The iSCSI SCSI Read(10) command PDU of RFC 3720 B.4.
  const uint8_t pdu[48] = {0x01, 0xc0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                           0x00, 0x00, 0x00, 0x00, 0x14, 0x00, 0x00, 0x00, 0x00, 0x00, 0x04, 0x00,
                           0x00, 0x00, 0x00, 0x14, 0x00, 0x00, 0x00, 0x18, 0x28, 0x00, 0x00, 0x00,
                           0x00, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(Value(pdu, sizeof pdu), 0xd9963a56u);
}

TEST(Crc32cTest, CheckValue) {
  EXPECT_EQ(Value("123456789", 9), 0xe3069283u);
  EXPECT_EQ(ExtendPortable(0, "123456789", 9), 0xe3069283u);
  EXPECT_EQ(Value("", 0), 0u);
}

TEST(Crc32cTest, PortableAndDispatchedAgreeOnEveryLengthAndAlignment) {
  Rng rng(7);
  std::vector<uint8_t> data(4096 + 16);
  for (auto& b : data) b = static_cast<uint8_t>(rng.NextU64());
  for (size_t offset = 0; offset < 8; ++offset)
    for (size_t n : {0, 1, 3, 7, 8, 9, 15, 16, 17, 63, 64, 65, 255, 1000, 4096}) {
      ASSERT_EQ(Value(data.data() + offset, n), ExtendPortable(0, data.data() + offset, n))
          << "offset " << offset << " length " << n;
    }
  std::printf("crc32c hardware path: %s\n", HardwareAccelerated() ? "yes" : "no");
}

TEST(Crc32cTest, ExtendEqualsValueOfConcatenation) {
  const std::string a = "hello ", b = "world, a longer second part to cross the 8-byte blocks";
  const std::string ab = a + b;
  EXPECT_EQ(Extend(Value(a.data(), a.size()), b.data(), b.size()), Value(ab.data(), ab.size()));
  EXPECT_EQ(ExtendPortable(ExtendPortable(0, a.data(), a.size()), b.data(), b.size()), Value(ab.data(), ab.size()));
  EXPECT_NE(Value("a", 1), Value("foo", 3));
}

TEST(Crc32cTest, MaskChangesTheValueAndUnmaskInvertsIt) {
  const uint32_t crc = Value("foo", 3);
  EXPECT_NE(crc, Mask(crc));
  EXPECT_NE(crc, Mask(Mask(crc)));
  EXPECT_EQ(crc, Unmask(Mask(crc)));
  EXPECT_EQ(crc, Unmask(Unmask(Mask(Mask(crc)))));
  // The formula TFRecord and leveldb use.
  EXPECT_EQ(Mask(0x12345678u), ((0x12345678u >> 15) | (0x12345678u << 17)) + 0xa282ead8u);
  for (uint32_t x : {0u, 1u, 0x80000000u, 0xffffffffu, 0xdeadbeefu}) EXPECT_EQ(Unmask(Mask(x)), x);
}

}  // namespace
}  // namespace qs::crc32c
