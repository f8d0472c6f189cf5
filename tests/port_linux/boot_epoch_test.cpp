#include "auvplan/port_linux/boot_epoch.h"

#include <unistd.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace auvplan::port_linux {
namespace {

std::string boot_epoch_test_dir() {
  char tmpl[] = "/tmp/auvplan-boot-epoch-XXXXXX";
  const char* d = mkdtemp(tmpl);
  EXPECT_NE(d, nullptr);
  return d != nullptr ? d : "/tmp";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(BootEpoch, PersistedCounterCountsUpAndEveryRunDiffers) {
  const std::string dir = boot_epoch_test_dir();
  const std::string path = dir + "/boot_count";
  std::uint8_t prev = 0xFF;
  for (unsigned run = 1; run <= 40; ++run) {  // missing file first, wraps mod 16 twice
    std::uint8_t e = 0xFF;
    const Status st = boot_epoch(path.c_str(), e);
    ASSERT_TRUE(st.ok()) << st.message();
    EXPECT_EQ(e, run % 16U);
    EXPECT_NE(e, prev);
    EXPECT_EQ(slurp(path), std::to_string(run) + "\n");
    prev = e;
  }
  EXPECT_NE(access((path + ".tmp").c_str(), F_OK), 0);  // no temporary left
  std::remove(path.c_str());
  rmdir(dir.c_str());
}

TEST(BootEpoch, CounterWrapsAt2To32) {
  const std::string dir = boot_epoch_test_dir();
  const std::string path = dir + "/boot_count";
  std::ofstream(path) << "4294967295\n";
  std::uint8_t e = 0xFF;
  ASSERT_TRUE(boot_epoch(path.c_str(), e).ok());
  EXPECT_EQ(e, 0U);
  EXPECT_EQ(slurp(path), "0\n");
  std::remove(path.c_str());
  rmdir(dir.c_str());
}

TEST(BootEpoch, BadCounterFileNamesTheFileAndKeepsIt) {
  const std::string dir = boot_epoch_test_dir();
  const std::string path = dir + "/boot_count";
  for (const char* bad : {"", "\n", "-1\n", "12a\n", "4294967296\n", "1 2\n",
                          "123456789012345678901234567890123456789012345678901234567890123456\n"}) {
    std::ofstream(path) << bad;
    std::uint8_t e = 7;
    const Status st = boot_epoch(path.c_str(), e);
    EXPECT_FALSE(st.ok()) << "content '" << bad << "'";
    EXPECT_NE(std::string(st.message()).find(path), std::string::npos) << st.message();
    EXPECT_NE(std::string(st.message()).find("decimal"), std::string::npos) << st.message();
    EXPECT_EQ(e, 7U);
    EXPECT_EQ(slurp(path), bad);  // untouched
  }
  std::remove(path.c_str());
  // a directory that does not exist: create fails, named
  const std::string missing = dir + "/no/such/dir/boot_count";
  std::uint8_t e = 7;
  const Status st = boot_epoch(missing.c_str(), e);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(std::string(st.message()).find(missing), std::string::npos) << st.message();
  EXPECT_EQ(e, 7U);
  rmdir(dir.c_str());
}

TEST(BootEpoch, UnreadableOrUnwritablePathsFailNamingTheFile) {
  const std::string dir = boot_epoch_test_dir();
  std::uint8_t e = 7;
  // a directory: open succeeds, read fails (EISDIR)
  Status st = boot_epoch(dir.c_str(), e);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(std::string(st.message()).find("read"), std::string::npos) << st.message();
  EXPECT_NE(std::string(st.message()).find(dir), std::string::npos) << st.message();
  // a path too long for the temporary's name (its folder does not exist)
  const std::string longp = dir + "/" + std::string(250, 'x') + "/" + std::string(250, 'y');
  st = boot_epoch(longp.c_str(), e);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(std::string(st.message()).find("too long"), std::string::npos) << st.message();
  // a name too long for the file system
  st = boot_epoch((dir + "/" + std::string(300, 'z')).c_str(), e);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(std::string(st.message()).find("open"), std::string::npos) << st.message();
  EXPECT_EQ(e, 7U);
  rmdir(dir.c_str());
}

TEST(BootEpoch, RandomEpochIsFourBitsAndVaries) {
  unsigned seen = 0;
  for (int i = 0; i < 400; ++i) {
    std::uint8_t e = 0xFF;
    ASSERT_TRUE(boot_epoch(nullptr, e).ok());
    ASSERT_LT(e, 16U);
    seen |= 1U << e;
  }
  // 400 draws of 16 values: every value is missed with probability < 1e-9
  EXPECT_EQ(seen, 0xFFFFU);
}

}  // namespace
}  // namespace auvplan::port_linux
