// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/melfa_codec.h"

#include <gtest/gtest.h>

#include <string>

namespace phenoarm::devices {
namespace {

TEST(MelfaEncode, FramesRobotSlotCommandWithCr) {
  auto r = encodeMelfaRequest(1, 9, "EXECMOV P1");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(*r, "1;9;EXECMOV P1\r");
}

TEST(MelfaEncode, LengthLimitIs255BytesWithoutTerminator) {
  // "1;1;" is 4 bytes, so a 251-byte command is exactly at the 255-byte limit [M§3.1].
  EXPECT_TRUE(encodeMelfaRequest(1, 1, std::string(251, 'A')).ok());
  auto r = encodeMelfaRequest(1, 1, std::string(252, 'A'));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("255"), std::string::npos);
}

TEST(MelfaEncode, RefusesBadFields) {
  struct Case {
    int robot, slot;
    std::string cmd;
  };
  const Case cases[] = {{4, 1, "STATE"}, {-1, 1, "STATE"},  {1, 34, "STATE"}, {1, -1, "STATE"},
                        {1, 1, ""},      {1, 1, "STA\rTE"}, {1, 1, "A\nB"},   {1, 1, "\xc3\xa9"}};
  for (const auto& c : cases)
    EXPECT_FALSE(encodeMelfaRequest(c.robot, c.slot, c.cmd).ok()) << c.robot << " " << c.slot;
}

TEST(MelfaRequestDecode, RoundTripsAndRejectsMalformed) {
  auto r = decodeMelfaRequest("1;9;EXECP1=(1,2,3,4,5,6)(7,0)\r");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->robot, 1);
  EXPECT_EQ(r->slot, 9);
  EXPECT_EQ(r->command, "EXECP1=(1,2,3,4,5,6)(7,0)");
  for (const char* s : {"", "STATE", "1;STATE", "a;1;STATE", "1;1;", "1;x;STATE"})
    EXPECT_FALSE(decodeMelfaRequest(s).ok()) << s;
}

struct ReplyCase {
  const char* line;
  bool ok, alarm;
  int error_number;
  const char* answer;
};

TEST(MelfaReplyDecode, Table) {
  // Forms from melfa-r-protocol.md §3: QoK/QeR normal, lower-case third letter = alarm latched.
  const ReplyCase cases[] = {
      {"QoK\r", true, false, 0, ""},
      {"QoK50", true, false, 0, "50"},
      {"Qok4140;2", true, true, 0, "4140;2"},
      {"QeR5640\r", false, false, 5640, "5640"},
      {"Qer2602;14", false, true, 2602, "2602;14"},
      {"QER0061", false, false, 61, "0061"},
      {"qok", true, true, 0, ""},
  };
  for (const auto& c : cases) {
    auto r = decodeMelfaReply(c.line);
    ASSERT_TRUE(r.ok()) << c.line << ": " << r.error().message;
    EXPECT_EQ(r->ok, c.ok) << c.line;
    EXPECT_EQ(r->alarm_latched, c.alarm) << c.line;
    EXPECT_EQ(r->error_number, c.error_number) << c.line;
    EXPECT_EQ(r->answer, c.answer) << c.line;
  }
}

TEST(MelfaReplyDecode, MalformedAndTruncatedAreErrors) {
  const char* cases[] = {"",       "\r",    "Q",   "Qo",  "QeR",     "QeR;2",   "QeRx",
                         "QeR12a", "QeR-5", "XoK", "Q0K", "QoK\x01", "Qo\x80K", "QeR+"};
  for (const char* c : cases) {
    auto r = decodeMelfaReply(c);
    EXPECT_FALSE(r.ok()) << '"' << c << '"';
    if (!r.ok()) {
      // Protocol, not InvalidInput: the controller sent it, so the caller can tell it apart.
      EXPECT_EQ(r.error().code, core::ErrorCode::Protocol) << '"' << c << '"';
      EXPECT_FALSE(r.error().message.empty());
    }
  }
}

TEST(MelfaPposf, ManualExample) {
  // The manual's example answer [M§5.2.87].
  auto r = parsePposfAnswer(
      "X;290.62;Y;-0.09;Z;11.26;A;-179.94;B;-0.26;C;179.93;L1;0.00;;6,0;100;0.00;00000000");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_DOUBLE_EQ(r->position.x_mm, 290.62);
  EXPECT_DOUBLE_EQ(r->position.y_mm, -0.09);
  EXPECT_DOUBLE_EQ(r->position.z_mm, 11.26);
  EXPECT_DOUBLE_EQ(r->position.a_deg, -179.94);
  EXPECT_DOUBLE_EQ(r->position.b_deg, -0.26);
  EXPECT_DOUBLE_EQ(r->position.c_deg, 179.93);
  EXPECT_EQ(r->position.fl1, 6);
  EXPECT_EQ(r->position.fl2, 0);
  EXPECT_EQ(r->override_percent, 100);
  EXPECT_DOUBLE_EQ(r->speed_mm_s, 0.0);
}

TEST(MelfaPposf, MalformedAndTruncated) {
  const char* cases[] = {
      "",
      "X;290.62;Y;-0.09;Z;11.26;A;-179.94;B;-0.26",                    // C missing
      "X;290.62;Y;-0.09;Z;11.26;A;-179.94;B;-0.26;C;179.93",           // no flags
      "X;290.62;Y;-0.09;Z;11.26;A;-179.94;B;-0.26;C;179.93;;6,0;100",  // no speed
      "X;29x;Y;-0.09;Z;11.26;A;-179.94;B;-0.26;C;179.93;;6,0;100;0.00;0",
      "X;1;Y;2;Z;3;A;4;B;5;C;6;;6;100;0.00;0",  // flags without comma
      "X;1;Y;2;Z;3;A;4;B;5;C;6;;6,0;abc;0.00;0",
      "X;1;Y;2;Z;3;A;4;B;5;C",  // value missing
  };
  for (const char* c : cases) {
    auto r = parsePposfAnswer(c);
    ASSERT_FALSE(r.ok()) << c;
    EXPECT_EQ(r.error().code, core::ErrorCode::Protocol) << c;
  }
}

TEST(MelfaJposf, PalatisShape) {
  auto r = parseJposfAnswer(
      "J1;10.00;J2;-20.50;J3;90.00;J4;0.00;J5;45.25;J6;-180.00;****,****;30;12.5;00000000");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const double expect[6] = {10.0, -20.5, 90.0, 0.0, 45.25, -180.0};
  for (std::size_t k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(r->joints_deg[k], expect[k]);
  EXPECT_EQ(r->override_percent, 30);
  EXPECT_DOUBLE_EQ(r->speed_mm_s, 12.5);
  EXPECT_FALSE(parseJposfAnswer("J1;10.00;J2;-20.50;J3;90.00;J4;0.00;J5;45.25").ok());
  EXPECT_FALSE(parseJposfAnswer("J1;1;J2;2;J3;3;J4;4;J5;5;J6;6").ok());
}

TEST(MelfaState, ManualExample) {
  // [M§5.2.70]: run A1 (enabled 0x80, servo 0x20, repeat 0x01), stop 12, error 4220.
  auto r = parseStateAnswer("2.MB5;100;100;5;A1124220;1;1;;;;;;;;;REP;START;1;0");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->program, "2.MB5");
  EXPECT_EQ(r->override_percent, 100);
  EXPECT_EQ(r->run_bits, 0xA1);
  EXPECT_EQ(r->stop_bits, 0x12);
  EXPECT_EQ(r->error_number, 4220);
  EXPECT_TRUE(r->servoOn());
  EXPECT_TRUE(r->operationEnabled());
  EXPECT_FALSE(r->running());  // 0x40 is clear in A1
  for (const char* c : {"", "a;1;2", "p;1;x;5;A1124220", "p;1;100;5;A112", "p;1;100;5;ZZ124220"})
    EXPECT_FALSE(parseStateAnswer(c).ok()) << c;
}

TEST(MelfaError, BareIsNoErrorAndNumberLevelParsed) {
  auto none = parseErrorAnswer("");
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
  auto e = parseErrorAnswer("4140;2");  // [M§5.2.95] example
  ASSERT_TRUE(e.ok());
  ASSERT_TRUE(e->has_value());
  EXPECT_EQ((*e)->number, 4140);
  EXPECT_EQ((*e)->level, 2);
  EXPECT_FALSE(parseErrorAnswer("4140").ok());
  EXPECT_FALSE(parseErrorAnswer("x;2").ok());
}

TEST(MelfaOpen, ManualExampleFields) {
  auto r = parseOpenAnswer(
      "3F;3F;7,0;3,5,A,1E,32,46,64;MB5;PRM;RV-4A;CRn-5xx;MELFA;03-11-19;Ver.J4;ENG;COPYRIGHT;1;1;"
      "8;");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->robot_type, "RV-4A");
  EXPECT_EQ(r->controller, "CRn-5xx");
  EXPECT_EQ(r->task_max, 8);
  EXPECT_FALSE(parseOpenAnswer("3F;3F;7,0").ok());
}

TEST(MelfaOverrideAndHands, Parse) {
  EXPECT_EQ(*parseOverrideAnswer("50"), 50);
  EXPECT_FALSE(parseOverrideAnswer("0").ok());
  EXPECT_FALSE(parseOverrideAnswer("101").ok());
  EXPECT_FALSE(parseOverrideAnswer("").ok());
  auto h = parseHandStatusAnswer("900;2;1;902;1;1;-1;-1;-1");
  ASSERT_TRUE(h.ok()) << h.error().message;
  ASSERT_EQ(h->size(), 3u);
  EXPECT_EQ((*h)[0].signal, 900);
  EXPECT_EQ((*h)[0].state, 2);
  EXPECT_EQ((*h)[1].state, 1);
  EXPECT_EQ((*h)[2].signal, -1);
  EXPECT_FALSE(parseHandStatusAnswer("900;2").ok());
  EXPECT_FALSE(parseHandStatusAnswer("900;x;1").ok());
}

TEST(MelfaLiterals, PositionRoundTripAndErrors) {
  MelfaCartesian p{400, -12.345, 600, 180, 0, -90.5, 6, 1048576};
  const std::string s = formatPositionLiteral(p);
  EXPECT_EQ(s, "(400.00,-12.35,600.00,180.00,0.00,-90.50)(6,1048576)");
  auto back = parsePositionLiteral(s);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_NEAR(back->y_mm, -12.35, 1e-12);
  EXPECT_EQ(back->fl1, 6);
  EXPECT_EQ(back->fl2, 1048576);
  auto noflags = parsePositionLiteral("(1,2,3,4,5,6)");
  ASSERT_TRUE(noflags.ok());
  EXPECT_EQ(noflags->fl1, 7);  // the default R/A/N of the OPEN example
  for (const char* c : {"", "(1,2,3,4,5)", "(1,2,3,4,5,6", "1,2,3,4,5,6", "(1,2,3,4,5,6)(7)",
                        "(1,2,3,4,5,6)(7,0)(1,1)", "(1,2,,4,5,6)", "(1,2,3,4,5,6)x",
                        // found by the fuzzer: 1e66 formatted past the buffer and read back as nan
                        "(1,2,3,4,5,1e66)(7,0)"})
    EXPECT_FALSE(parsePositionLiteral(c).ok()) << c;
  auto j = parseJointLiteral(formatJointLiteral({1, 2, 3, 4, 5, -6}));
  ASSERT_TRUE(j.ok());
  EXPECT_DOUBLE_EQ((*j)[5], -6.0);
  EXPECT_FALSE(parseJointLiteral("(1,2,3,4,5)").ok());
}

TEST(MelfaUnits, PoseIsMetresInside) {
  // 400 mm must become 0.4 m, and back.
  MelfaCartesian p{400, 0, 600, 180, 0, 180, 7, 0};
  const core::Pose T = toPose(p);
  EXPECT_NEAR(T.translation().x(), 0.4, 1e-12);
  EXPECT_NEAR(T.translation().z(), 0.6, 1e-12);
  const MelfaCartesian q = fromPose(T, 5, 0);
  EXPECT_NEAR(q.x_mm, 400, 1e-9);
  EXPECT_NEAR(q.z_mm, 600, 1e-9);
  EXPECT_EQ(q.fl1, 5);
  EXPECT_TRUE(toPose(q).isApprox(T, 1e-12));
}

}  // namespace
}  // namespace phenoarm::devices
