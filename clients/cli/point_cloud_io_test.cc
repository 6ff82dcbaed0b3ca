#include "clients/cli/point_cloud_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::cli {
namespace {

using ::testing::HasSubstr;

PointCloud Sample(bool extras) {
  PointCloud c;
  c.xyz = {0.1f, -2.5f, 3e-7f, 1e6f, 0.333333343f, -0.0f};
  if (extras) {
    c.normals = {0, 0, 1, 1, 0, 0};
    c.intensity = {0.5f, 17.25f};
    c.labels = {3, 4000000000u};
  }
  return c;
}

void ExpectSame(const PointCloud& a, const PointCloud& b) {
  EXPECT_EQ(a.xyz, b.xyz);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.intensity, b.intensity);
  EXPECT_EQ(a.labels, b.labels);
}

TEST(PointCloudIo, EveryFormatReadsBackWhatItWrote) {
  for (bool extras : {false, true}) {
    for (CloudFormat f : {CloudFormat::kPly, CloudFormat::kPcd}) {
      for (bool ascii : {true, false}) {
        const PointCloud c = Sample(extras);
        auto back = ReadCloud(WriteCloud(c, f, ascii), f, "test");
        ASSERT_TRUE(back.ok()) << back.status();
        ExpectSame(c, *back);
      }
    }
  }
  PointCloud c = Sample(true);
  c.intensity.clear();
  c.labels.clear();
  auto back = ReadCloud(WriteCloud(c, CloudFormat::kXyz, true), CloudFormat::kXyz, "t.xyz");
  ASSERT_TRUE(back.ok()) << back.status();
  ExpectSame(c, *back);
}

TEST(PointCloudIo, BigEndianPlyWithOtherPropertiesAndFaces) {
  std::string ply =
      "ply\nformat binary_big_endian 1.0\ncomment from elsewhere\n"
      "element vertex 2\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nproperty int label\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto be = [](double d) {  // big-endian bytes of d
    std::string b(8, '\0');
    std::memcpy(b.data(), &d, 8);
    std::reverse(b.begin(), b.end());
    return b;
  };
  for (int i = 0; i < 2; ++i) {
    ply += be(1.5 * i) + be(-2.0) + be(4.0 + i);
    ply += std::string(1, char(200));
    ply += std::string("\x00\x00\x00", 3) + char(7 + i);
  }
  ply += std::string(1, char(3)) + std::string(12, '\0');
  auto c = ReadCloud(ply, CloudFormat::kPly, "be.ply");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->xyz, (std::vector<float>{0, -2, 4, 1.5, -2, 5}));
  EXPECT_EQ(c->labels, (std::vector<uint32_t>{7, 8}));
  EXPECT_TRUE(c->normals.empty());
}

TEST(PointCloudIo, BadFilesNameTheLine) {
  auto bad = [](const std::string& text, CloudFormat f, const std::string& words) {
    auto c = ReadCloud(text, f, "f");
    EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument) << text;
    EXPECT_THAT(c.status().message(), HasSubstr(words)) << text;
  };
  bad("1 2 3\n4 5\n", CloudFormat::kXyz, "f:2: expected 'x y z'");
  bad("1 2 3\n4 5 x\n", CloudFormat::kXyz, "f:2: 'x' is not a number");
  bad("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n", CloudFormat::kPly, "the file ends");
  bad("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
      CloudFormat::kPly, "no x, y and z");
  bad("plx\n", CloudFormat::kPly, "f:1: not a PLY file");
  bad("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 1\n"
      "DATA binary_compressed\n", CloudFormat::kPcd, "binary_compressed is not supported");
  bad("VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n",
      CloudFormat::kPcd, "as many fields");
  EXPECT_EQ(CloudFormatOf("scan.bin", "").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(*CloudFormatOf("scan.PLY", ""), CloudFormat::kPly);
  // NaN in a PCD (an organised cloud's missing points): no point.
  auto nan = ReadCloud(
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\nDATA ascii\nnan 1 2\n1 2 3\n",
      CloudFormat::kPcd, "f");
  ASSERT_TRUE(nan.ok()) << nan.status();
  EXPECT_EQ(nan->xyz, (std::vector<float>{1, 2, 3}));
  // Headers that say less than the file holds.
  bad("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 5 6\n", CloudFormat::kPly,
      "more lines than the header's");
  bad(WriteCloud(Sample(false), CloudFormat::kPly, false) + "xx", CloudFormat::kPly,
      "2 bytes after the elements");
  bad(WriteCloud(Sample(false), CloudFormat::kPcd, false) + "x", CloudFormat::kPcd,
      "1 bytes after the POINTS");
}

}  // namespace
}  // namespace qstrr::cli
