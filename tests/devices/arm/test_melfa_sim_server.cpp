// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/melfa_sim_server.h"

#include <gtest/gtest.h>

#include <boost/asio.hpp>

namespace phenoarm::devices {
namespace {

namespace asio = boost::asio;

MelfaSimServerOptions anyPort() {
  MelfaSimServerOptions o;
  o.port = 0;
  return o;
}

// A blocking loopback connection that sends raw bytes and reads CR-terminated replies.
struct RawClient {
  explicit RawClient(std::uint16_t port) : socket(io) {
    socket.connect({asio::ip::make_address("127.0.0.1"), port});
  }
  void send(const std::string& bytes) { asio::write(socket, asio::buffer(bytes)); }
  std::string readReply() {
    const std::size_t n = asio::read_until(socket, buffer, '\r');
    std::string s(asio::buffers_begin(buffer.data()),
                  asio::buffers_begin(buffer.data()) + static_cast<std::ptrdiff_t>(n) - 1);
    buffer.consume(n);
    return s;
  }
  asio::io_context io;
  asio::ip::tcp::socket socket;
  asio::streambuf buffer;
};

TEST(MelfaSimServer, PortZeroPicksAFreePortAndServes) {
  MelfaSimServer server(anyPort());
  ASSERT_TRUE(server.start().ok());
  ASSERT_NE(server.port(), 0);
  RawClient c(server.port());
  c.send("1;1;CNTLON\r1;1;OVRD\r");  // two requests in one segment are answered in order
  EXPECT_EQ(c.readReply(), "QoK");
  EXPECT_EQ(c.readReply(), "QoK10");
  c.send("1;1;OVRD=20\r\n");  // CR+LF terminator: the LF is ignored
  EXPECT_EQ(c.readReply(), "QoK");
  c.send("1;1;OVRD\r");
  EXPECT_EQ(c.readReply(), "QoK20");
  EXPECT_EQ(server.snapshot().commands, 4);
}

TEST(MelfaSimServer, BusyPortIsAClearError) {
  MelfaSimServer first(anyPort());
  ASSERT_TRUE(first.start().ok());
  MelfaSimServerOptions o;
  o.port = first.port();
  o.bind_address = "127.0.0.1";
  MelfaSimServer second(o);
  // SO_REUSEADDR does not let two listeners share a port on Linux.
  auto s = second.start();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, core::ErrorCode::Io);
  EXPECT_NE(s.error().message.find("--port"), std::string::npos) << s.error().message;
}

TEST(MelfaSimServer, BadBindAddressIsRefused) {
  MelfaSimServerOptions o = anyPort();
  o.bind_address = "not-an-address";
  MelfaSimServer server(o);
  auto s = server.start();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, core::ErrorCode::InvalidInput);
}

TEST(MelfaSimServer, OverlongLineWithoutTerminatorClosesTheConnection) {
  MelfaSimServer server(anyPort());
  ASSERT_TRUE(server.start().ok());
  RawClient c(server.port());
  c.send(std::string(5000, 'A'));  // > 4096-byte line limit, never a CR
  boost::system::error_code ec;
  asio::read_until(c.socket, c.buffer, '\r', ec);
  EXPECT_TRUE(ec == asio::error::eof || ec == asio::error::connection_reset) << ec.message();
}

}  // namespace
}  // namespace phenoarm::devices
