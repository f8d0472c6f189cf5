// The three status vocabularies (docs/design.md, "Status vocabularies"):
// every value has a distinct stable name, and port_linux::Status carries
// its message beside its name.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <string>

#include "auvplan/core/status.h"
#include "auvplan/hal/can_bus.h"
#include "auvplan/port_linux/status.h"

namespace auvplan::port_linux {
namespace {

TEST(StatusNames, CoreStatusNamesAreDistinct) {
  std::set<std::string> names;
  for (int v = 0; v <= static_cast<int>(auvplan::Status::kNotInitialised); ++v) {
    const std::string n = auvplan::status_name(static_cast<auvplan::Status>(v));
    EXPECT_NE(n, "unknown") << v;
    names.insert(n);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(auvplan::Status::kNotInitialised) + 1U);
  EXPECT_STREQ(auvplan::status_name(static_cast<auvplan::Status>(200)), "unknown");
}

TEST(StatusNames, CanStatusNamesAreDistinct) {
  static_assert(hal::can_status_name(hal::CanStatus::kBusOff)[0] == 'b', "usable at compile time");
  std::set<std::string> names;
  for (int v = 0; v <= static_cast<int>(hal::CanStatus::kError); ++v) {
    const std::string n = hal::can_status_name(static_cast<hal::CanStatus>(v));
    EXPECT_NE(n, "unknown") << v;
    names.insert(n);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(hal::CanStatus::kError) + 1U);
  EXPECT_STREQ(hal::can_status_name(hal::CanStatus::kWouldBlock), "would_block");
  EXPECT_STREQ(hal::can_status_name(static_cast<hal::CanStatus>(77)), "unknown");
}

TEST(StatusNames, PortStatusHasANameAndAMessage) {
  const Status ok = Status::ok_status();
  EXPECT_STREQ(ok.name(), "ok");
  EXPECT_STREQ(ok.message(), "");
  const Status e = Status::from_errno("open can0", ENODEV);
  EXPECT_FALSE(e.ok());
  EXPECT_STREQ(e.name(), "error");
  EXPECT_NE(std::strstr(e.message(), "open can0: "), nullptr);
  EXPECT_NE(std::strstr(e.message(), "(errno 19)"), nullptr);
}

}  // namespace
}  // namespace auvplan::port_linux
