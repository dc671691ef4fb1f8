// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/gphoto2_dslr.h"

#include <gtest/gtest.h>

using phenoarm::devices::Gphoto2Dslr;

// No camera is attached in CI. Without the backend open() must say how to get it; with it,
// open() must either find a camera (a hardware run: skip, nothing to assert here) or fail
// with NotFound and the advice to connect one, never crash or hang.
TEST(Gphoto2Dslr, OpenWithoutCameraFailsClearly) {
  auto r = Gphoto2Dslr::open();
  if (!Gphoto2Dslr::available()) {
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, phenoarm::core::ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find("libgphoto2-dev"), std::string::npos);
    return;
  }
  if (r.ok())
    GTEST_SKIP() << "a camera is attached (" << (*r)->describe() << "); hardware not tested here";
  EXPECT_EQ(r.error().code, phenoarm::core::ErrorCode::NotFound) << r.error().message;
  EXPECT_NE(r.error().message.find("connect it"), std::string::npos);
}
