// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/arm_address.h"

#include <gtest/gtest.h>

namespace phenoarm::devices {
namespace {

TEST(ArmAddress, HostAndPort) {
  auto a = parseArmAddress("192.168.0.1:10002");  // the [PB] client's address and port
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a->host, "192.168.0.1");
  EXPECT_EQ(a->port, 10002);
  auto b = parseArmAddress("localhost");
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->port, 10001) << "default: the first R-protocol port";
}

TEST(ArmAddress, BadInputSaysWhatToGive) {
  for (const char* s : {"", ":10001", "host:", "host:0", "host:65536", "host:12x", "a:1:2"}) {
    auto r = parseArmAddress(s);
    ASSERT_FALSE(r.ok()) << s;
    EXPECT_NE(r.error().message.find("HOST:PORT"), std::string::npos);
  }
}

}  // namespace
}  // namespace phenoarm::devices
