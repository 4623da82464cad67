// The one websocketpp unit (C++17; see transport.hpp).
#define ASIO_STANDALONE
#include "transport.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>
#include <websocketpp/server.hpp>

namespace hns::serve {

namespace {
using Server = websocketpp::server<websocketpp::config::asio>;
using WsClient = websocketpp::client<websocketpp::config::asio_client>;
// Larger messages are refused by the library (close 1009); the server's own limit,
// with an error reply, is far below it.
constexpr size_t kMaxMessage = 64 * 1024;
}  // namespace

struct Transport::Impl {
  TransportHandlers handlers;
  Server server;
  std::mutex mutex;  // guards connections
  std::map<ConnectionId, websocketpp::connection_hdl> connections;
  std::map<const void*, ConnectionId> ids;
  ConnectionId next = 1;
  // Pings every second: a browser that went away without closing (a dropped network, a
  // sleeping laptop) misses its pongs and is closed, as a closed tab is.
  std::unique_ptr<asio::steady_timer> pinger;
  bool stopped = false;

  void ping_all() {
    if (stopped) return;
    std::map<ConnectionId, websocketpp::connection_hdl> open;
    {
      std::lock_guard<std::mutex> lock(mutex);
      open = connections;
    }
    for (auto& [id, hdl] : open) {
      std::error_code ec;
      server.ping(hdl, "", ec);
    }
    pinger->expires_after(std::chrono::seconds(1));
    pinger->async_wait([this](const std::error_code& ec) {
      if (!ec) ping_all();
    });
  }

  // A handler's exception must not leave run(): one line, and the connection goes.
  template <class Body>
  void guarded(websocketpp::connection_hdl hdl, Body&& body) {
    try {
      body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hns: guide --serve: %s\n", e.what());
      std::error_code ec;
      server.close(hdl, websocketpp::close::status::internal_endpoint_error, "server error", ec);
    }
  }

  Server::connection_ptr find(ConnectionId id) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = connections.find(id);
    if (it == connections.end()) return nullptr;
    std::error_code ec;
    auto con = server.get_con_from_hdl(it->second, ec);
    return ec ? nullptr : con;
  }
  ConnectionId id_of(websocketpp::connection_hdl hdl) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = ids.find(hdl.lock().get());
    return it == ids.end() ? 0 : it->second;
  }
};

Transport::Transport(TransportHandlers handlers) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.handlers = std::move(handlers);
  m.server.clear_access_channels(websocketpp::log::alevel::all);
  m.server.clear_error_channels(websocketpp::log::elevel::all);
  m.server.init_asio();
  m.server.set_reuse_addr(true);
  m.server.set_max_message_size(kMaxMessage);
  m.server.set_http_handler([&m](websocketpp::connection_hdl hdl) {
    auto con = m.server.get_con_from_hdl(hdl);
    try {
      const HttpReply reply = m.handlers.http(con->get_resource());
      con->set_status(static_cast<websocketpp::http::status_code::value>(reply.status));
      con->replace_header("Content-Type", reply.content_type);
      con->replace_header("Cache-Control", "no-store");
      con->set_body(reply.body);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hns: guide --serve: %s\n", e.what());
      con->set_status(websocketpp::http::status_code::internal_server_error);
    }
  });
  m.server.set_validate_handler([&m](websocketpp::connection_hdl hdl) {
    auto con = m.server.get_con_from_hdl(hdl);
    std::string why;
    try {
      why = m.handlers.refuse(con->get_resource());
    } catch (const std::exception& e) {
      why = "server error";
    }
    if (why.empty()) return true;
    con->set_status(websocketpp::http::status_code::forbidden, why);
    return false;
  });
  m.server.set_open_handler([&m](websocketpp::connection_hdl hdl) {
    ConnectionId id;
    {
      std::lock_guard<std::mutex> lock(m.mutex);
      id = m.next++;
      m.connections[id] = hdl;
      m.ids[hdl.lock().get()] = id;
    }
    auto con = m.server.get_con_from_hdl(hdl);
    con->set_pong_timeout(3000);
    m.guarded(hdl, [&] { m.handlers.open(id, con->get_resource()); });
  });
  m.server.set_pong_timeout_handler([&m](websocketpp::connection_hdl hdl, std::string) {
    std::error_code ec;
    m.server.close(hdl, websocketpp::close::status::going_away, "no answer to pings", ec);
  });
  m.server.set_close_handler([&m](websocketpp::connection_hdl hdl) {
    ConnectionId id = m.id_of(hdl);
    {
      std::lock_guard<std::mutex> lock(m.mutex);
      m.connections.erase(id);
      m.ids.erase(hdl.lock().get());
    }
    if (id) m.guarded(hdl, [&] { m.handlers.close(id); });
  });
  m.server.set_fail_handler([](websocketpp::connection_hdl) {});
  m.server.set_message_handler([&m](websocketpp::connection_hdl hdl, Server::message_ptr msg) {
    const ConnectionId id = m.id_of(hdl);
    if (id) m.guarded(hdl, [&] { m.handlers.message(id, msg->get_payload()); });
  });
}

Transport::~Transport() = default;

int Transport::listen(const std::string& host, int port) {
  std::error_code ec;
  const auto address = asio::ip::make_address(host, ec);
  if (ec) throw std::runtime_error("--serve: '" + host + "' is not an IP address");
  impl_->server.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(port)), ec);
  if (ec)
    throw std::runtime_error("--serve: cannot listen on " + host + ":" + std::to_string(port) + ": " + ec.message());
  impl_->server.start_accept(ec);
  if (ec)
    throw std::runtime_error("--serve: cannot accept on " + host + ":" + std::to_string(port) + ": " + ec.message());
  impl_->pinger = std::make_unique<asio::steady_timer>(impl_->server.get_io_service());
  impl_->ping_all();
  return impl_->server.get_local_endpoint(ec).port();
}

void Transport::run() { impl_->server.run(); }

void Transport::stop() {
  asio::post(impl_->server.get_io_service(), [this] {
    std::error_code ec;
    impl_->stopped = true;
    if (impl_->pinger) impl_->pinger->cancel();
    impl_->server.stop_listening(ec);
    std::map<ConnectionId, websocketpp::connection_hdl> open;
    {
      std::lock_guard<std::mutex> lock(impl_->mutex);
      open = impl_->connections;
    }
    for (auto& [id, hdl] : open) impl_->server.close(hdl, websocketpp::close::status::going_away, "server stopped", ec);
    impl_->server.stop();
  });
}

bool Transport::send_text(ConnectionId id, const std::string& text) {
  auto con = impl_->find(id);
  if (!con) return false;
  return !con->send(text, websocketpp::frame::opcode::text);
}

bool Transport::send_binary(ConnectionId id, const std::string& bytes, size_t max_buffered) {
  auto con = impl_->find(id);
  if (!con || con->get_buffered_amount() > max_buffered) return false;
  return !con->send(bytes, websocketpp::frame::opcode::binary);
}

void Transport::close(ConnectionId id, const std::string& reason) {
  auto con = impl_->find(id);
  if (!con) return;
  std::error_code ec;
  con->close(websocketpp::close::status::normal, reason, ec);
}

struct Client::Impl {
  WsClient client;
  websocketpp::connection_hdl hdl;
  std::thread thread;
  std::mutex mutex;
  std::condition_variable cv;
  bool opened = false, failed = false;
  std::string failure;
};

Client::Client(const std::string& host, int port, const std::string& resource, Handlers h)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.client.clear_access_channels(websocketpp::log::alevel::all);
  m.client.clear_error_channels(websocketpp::log::elevel::all);
  m.client.init_asio();
  m.client.set_open_handler([&m](websocketpp::connection_hdl) {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.opened = true;
    m.cv.notify_all();
  });
  m.client.set_fail_handler([&m](websocketpp::connection_hdl hdl) {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.failed = true;
    m.failure = m.client.get_con_from_hdl(hdl)->get_ec().message();
    m.cv.notify_all();
  });
  m.client.set_close_handler([h](websocketpp::connection_hdl) {
    if (h.closed) h.closed();
  });
  m.client.set_message_handler([h](websocketpp::connection_hdl, WsClient::message_ptr msg) {
    if (msg->get_opcode() == websocketpp::frame::opcode::text) {
      if (h.text) h.text(msg->get_payload());
    } else if (h.binary) {
      h.binary(msg->get_payload());
    }
  });
  std::error_code ec;
  const std::string uri = "ws://" + host + ":" + std::to_string(port) + resource;
  auto con = m.client.get_connection(uri, ec);
  if (ec) throw std::runtime_error(uri + ": " + ec.message());
  m.hdl = con->get_handle();
  m.client.connect(con);
  m.thread = std::thread([&m] { m.client.run(); });
  std::unique_lock<std::mutex> lock(m.mutex);
  m.cv.wait(lock, [&m] { return m.opened || m.failed; });
  if (m.failed) {
    lock.unlock();
    m.thread.join();
    throw std::runtime_error(uri + ": " + m.failure);
  }
}

Client::~Client() {
  close();
  if (impl_->thread.joinable()) impl_->thread.join();
}

void Client::send(const std::string& text) {
  std::error_code ec;
  impl_->client.send(impl_->hdl, text, websocketpp::frame::opcode::text, ec);
}

void Client::close() {
  std::error_code ec;
  impl_->client.close(impl_->hdl, websocketpp::close::status::normal, "", ec);
}

}  // namespace hns::serve
