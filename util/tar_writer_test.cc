#include "util/tar_writer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight {
namespace {

// GNU tar reads the archive back: names, sizes (one an exact block, one
// empty) and bytes, with no complaint about checksums.
TEST(TarWriter, WritesWhatTarReads) {
  const std::string dir = testing::TempDir("tar");
  std::string exact(512, 'x');
  exact[7] = '\0';
  {
    std::ofstream out(dir + "/a.tar", std::ios::binary);
    TarWriter tar(&out);
    tar.Add("000000001.json", "{\"letter\": \"a\"}");
    tar.Add("000000001.grey.png", exact);
    tar.Add("part/empty.txt", "");
    tar.Finish();
  }
  EXPECT_EQ(ReadFileBytes(dir + "/a.tar").size() % 512, 0u);
  std::string output;
  EXPECT_EQ(testing::RunCommand("tar -tvf " + dir + "/a.tar", &output), 0) << output;
  EXPECT_EQ(output.find("checksum"), std::string::npos) << output;
  ASSERT_EQ(testing::RunCommand(
                "mkdir -p " + dir + "/x && tar -xf " + dir + "/a.tar -C " + dir + "/x",
                &output),
            0)
      << output;
  EXPECT_EQ(ReadFileBytes(dir + "/x/000000001.json"), "{\"letter\": \"a\"}");
  EXPECT_EQ(ReadFileBytes(dir + "/x/000000001.grey.png"), exact);
  EXPECT_EQ(ReadFileBytes(dir + "/x/part/empty.txt"), "");
}

TEST(TarWriter, RefusesNamesTarCannotHold) {
  std::ostringstream out;
  TarWriter tar(&out);
  EXPECT_THROW(tar.Add(std::string(101, 'a'), "x"), OptionError);
  EXPECT_THROW(tar.Add("../escape", "x"), OptionError);
  EXPECT_THROW(tar.Add("/etc/passwd", "x"), OptionError);
  EXPECT_THROW(tar.Add("", "x"), OptionError);
}

}  // namespace
}  // namespace sleight
