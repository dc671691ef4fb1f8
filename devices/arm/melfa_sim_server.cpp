// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/arm/melfa_sim_server.h"

#include <boost/asio.hpp>

#include <mutex>
#include <thread>

namespace phenoarm::devices {

namespace asio = boost::asio;
using asio::ip::tcp;
using Clock = MelfaControllerSim::Clock;

namespace {
// A request longer than this without a CR is not the R-protocol (the limit is 255 bytes).
constexpr std::size_t kMaxLineBytes = 4096;
}  // namespace

struct MelfaSimServer::Impl {
  explicit Impl(MelfaSimServerOptions o) : options(std::move(o)), sim(options.sim) {}

  MelfaSimServerOptions options;
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::thread thread;
  mutable std::mutex mutex;  // guards sim: the io thread and pose() callers
  MelfaControllerSim sim;
  std::uint16_t bound_port = 0;
  bool started = false;
  int next_session_id = 1;

  void accept();
};

namespace {

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, MelfaControllerSim& sim, std::mutex& mutex, int id)
      : socket_(std::move(socket)),
        timer_(socket_.get_executor()),
        buffer_(kMaxLineBytes),
        sim_(sim),
        mutex_(mutex),
        id_(id) {}

  void read() {
    asio::async_read_until(
        socket_, buffer_, '\r',
        [self = shared_from_this()](boost::system::error_code ec, std::size_t n) {
          if (ec) return self->close();
          std::string line(
              asio::buffers_begin(self->buffer_.data()),
              asio::buffers_begin(self->buffer_.data()) + static_cast<std::ptrdiff_t>(n));
          self->buffer_.consume(n);
          self->handle(line);
        });
  }

 private:
  void handle(const std::string& line) {
    MelfaControllerSim::Response r;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      r = sim_.handle(line, Clock::now(), id_);
    }
    if (r.action == MelfaControllerSim::Action::Stall) return read();  // never answered
    reply_ = r.reply + "\r";
    close_after_ = r.close_after;
    timer_.expires_at(r.send_at);
    timer_.async_wait([self = shared_from_this()](boost::system::error_code ec) {
      if (ec) return self->close();
      asio::async_write(self->socket_, asio::buffer(self->reply_),
                        [self](boost::system::error_code wec, std::size_t) {
                          if (wec || self->close_after_) return self->close();
                          self->read();
                        });
    });
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
    std::lock_guard<std::mutex> lock(mutex_);
    sim_.connectionClosed(Clock::now(), id_);
  }

  tcp::socket socket_;
  asio::steady_timer timer_;
  asio::streambuf buffer_;
  std::string reply_;
  bool close_after_ = false;
  bool closed_ = false;
  MelfaControllerSim& sim_;
  std::mutex& mutex_;
  int id_;
};

}  // namespace

void MelfaSimServer::Impl::accept() {
  acceptor.async_accept([this](boost::system::error_code ec, tcp::socket socket) {
    if (ec) return;  // acceptor closed: stopping
    socket.set_option(tcp::no_delay(true), ec);
    std::make_shared<Session>(std::move(socket), sim, mutex, next_session_id++)->read();
    accept();
  });
}

MelfaSimServer::MelfaSimServer(MelfaSimServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}

MelfaSimServer::~MelfaSimServer() {
  stop();
}

core::Status MelfaSimServer::start() {
  if (impl_->started)
    return core::makeError(core::ErrorCode::InvalidInput, "The simulator is already running.");
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(impl_->options.bind_address, ec);
  if (ec)
    return core::makeError(core::ErrorCode::InvalidInput,
                           "Bind address \"" + impl_->options.bind_address +
                               "\" is not an IP address; give e.g. 127.0.0.1.");
  const tcp::endpoint ep(address, impl_->options.port);
  const std::string where = impl_->options.bind_address + ":" + std::to_string(impl_->options.port);
  impl_->acceptor.open(ep.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(ep, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    return core::makeError(core::ErrorCode::Io, "Cannot listen on " + where + ": " + ec.message() +
                                                    ". Is another simulator running? Try --port.");
  impl_->bound_port = impl_->acceptor.local_endpoint().port();
  impl_->started = true;
  impl_->accept();
  impl_->thread = std::thread([this] { impl_->io.run(); });
  return core::Ok{};
}

void MelfaSimServer::stop() {
  if (!impl_ || !impl_->started) return;
  impl_->io.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->started = false;
}

std::uint16_t MelfaSimServer::port() const {
  return impl_->bound_port;
}

core::Pose MelfaSimServer::pose() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->sim.pose(Clock::now());
}

JointVector MelfaSimServer::joints() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->sim.joints(Clock::now());
}

MelfaControllerSim::Snapshot MelfaSimServer::snapshot() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->sim.snapshot(Clock::now());
}

}  // namespace phenoarm::devices
