// Built as C++17: websocketpp 0.8's headers do not compile as C++20.
#define ASIO_STANDALONE
#include "beatsync/console/web_server.hpp"

#include <spdlog/spdlog.h>

#include <map>
#include <optional>
#include <mutex>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "beatsync/common/error.hpp"

namespace beatsync::console {

using Server = websocketpp::server<websocketpp::config::asio>;
using websocketpp::connection_hdl;

struct WebServer::Impl {
  WebServerOptions options;
  WebServerHandlers handlers;
  Server server;
  std::thread thread;
  int port = 0;
  mutable std::mutex mutex;  // guards the maps and stats below
  std::map<connection_hdl, ClientId, std::owner_less<connection_hdl>> ids;
  std::map<ClientId, connection_hdl> hdls;
  ClientId next_id = 1;
  WebServerStats stats;
  std::atomic<std::size_t> posted_bytes{0};  // handed to Send, not yet to a socket's queue

  std::optional<connection_hdl> Hdl(ClientId id) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = hdls.find(id);
    if (it == hdls.end()) return std::nullopt;
    return it->second;
  }
};

WebServer::WebServer(const WebServerOptions& options, WebServerHandlers handlers) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  m.handlers = std::move(handlers);
  m.server.clear_access_channels(websocketpp::log::alevel::all);
  m.server.clear_error_channels(websocketpp::log::elevel::all);
  m.server.set_error_channels(websocketpp::log::elevel::fatal);
  m.server.init_asio();
  m.server.set_reuse_addr(true);
  m.server.set_validate_handler([&m](connection_hdl hdl) {
    auto con = m.server.get_con_from_hdl(hdl);
    for (const auto& p : con->get_requested_subprotocols()) {
      if (p == m.options.subprotocol) {
        con->select_subprotocol(p);
        return true;
      }
    }
    spdlog::warn("console: refused a WebSocket client from {} that did not ask for subprotocol {}",
                 con->get_remote_endpoint(), m.options.subprotocol);
    return false;
  });
  m.server.set_open_handler([&m](connection_hdl hdl) {
    ClientId id;
    {
      std::lock_guard<std::mutex> lock(m.mutex);
      id = m.next_id++;
      m.ids[hdl] = id;
      m.hdls[id] = hdl;
      ++m.stats.clients_opened;
    }
    if (m.handlers.on_open) m.handlers.on_open(id);
  });
  auto closed = [&m](connection_hdl hdl) {
    ClientId id = 0;
    {
      std::lock_guard<std::mutex> lock(m.mutex);
      auto it = m.ids.find(hdl);
      if (it == m.ids.end()) return;
      id = it->second;
      m.hdls.erase(id);
      m.ids.erase(it);
    }
    if (m.handlers.on_close) m.handlers.on_close(id);
  };
  m.server.set_close_handler(closed);
  m.server.set_fail_handler(closed);
  m.server.set_message_handler([&m](connection_hdl hdl, Server::message_ptr msg) {
    if (msg->get_opcode() != websocketpp::frame::opcode::text) return;  // no client binary ops are served
    ClientId id = 0;
    {
      std::lock_guard<std::mutex> lock(m.mutex);
      auto it = m.ids.find(hdl);
      if (it == m.ids.end()) return;
      id = it->second;
    }
    if (m.handlers.on_text) m.handlers.on_text(id, msg->get_payload());
  });
  m.server.set_http_handler([&m](connection_hdl hdl) {
    auto con = m.server.get_con_from_hdl(hdl);
    HttpReply reply;
    if (m.handlers.on_http)
      reply = m.handlers.on_http(con->get_resource());
    else
      reply = {404, "text/plain; charset=utf-8", "not found\n"};
    con->set_status(static_cast<websocketpp::http::status_code::value>(reply.status));
    con->replace_header("Content-Type", reply.content_type);
    con->replace_header("Cache-Control", "no-store");
    con->set_body(reply.body);
  });

  std::error_code ec;
  const auto address = asio::ip::make_address(options.address, ec);
  if (ec) throw InputError("console: '" + options.address + "' is not an IP address (" + ec.message() + ")");
  m.server.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(options.port)), ec);
  if (ec)
    throw InputError("console: cannot listen on " + options.address + ":" + std::to_string(options.port) + " (" +
                     ec.message() + ")");
  m.server.start_accept(ec);
  if (ec) throw InputError("console: cannot accept on " + options.address + ":" + std::to_string(options.port));
  m.port = m.server.get_local_endpoint(ec).port();
  m.thread = std::thread([&m] {
    try {
      m.server.run();
    } catch (const std::exception& e) {
      spdlog::error("console: the web server stopped: {}", e.what());
    }
  });
}

WebServer::~WebServer() {
  Impl& m = *impl_;
  asio::post(m.server.get_io_service(), [&m] {
    std::error_code ec;
    m.server.stop_listening(ec);
    std::map<ClientId, connection_hdl> all;
    {
      std::lock_guard<std::mutex> lock(m.mutex);
      all = m.hdls;
    }
    for (auto& [id, hdl] : all) m.server.close(hdl, websocketpp::close::status::going_away, "console stopping", ec);
  });
  // Clients that never answer the close handshake do not hold the stop up.
  for (int i = 0; i < 50 && clients() > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  m.server.stop();
  if (m.thread.joinable()) m.thread.join();
}

int WebServer::port() const { return impl_->port; }

void WebServer::Send(ClientId client, std::string message, bool binary, bool is_data) {
  Impl& m = *impl_;
  const std::size_t size = message.size();
  // Posted but not yet queued counts too: a console thread that posts faster than the server
  // thread runs must not grow the posted queue without bound either.
  if (is_data && m.posted_bytes.load() + size > m.options.limits.disconnect_above_bytes) {
    std::lock_guard<std::mutex> lock(m.mutex);
    ++m.stats.data_dropped;
    return;
  }
  m.posted_bytes += size;
  asio::post(m.server.get_io_service(), [&m, client, binary, is_data, size, message = std::move(message)]() mutable {
    m.posted_bytes -= size;
    auto hdl = m.Hdl(client);
    if (!hdl) return;
    std::error_code ec;
    auto con = m.server.get_con_from_hdl(*hdl, ec);
    if (ec || con->get_state() != websocketpp::session::state::open) return;
    switch (DecideSend(con->get_buffered_amount(), size, is_data, m.options.limits)) {
      case SendDecision::kSend:
        con->send(message, binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text);
        {
          std::lock_guard<std::mutex> lock(m.mutex);
          ++m.stats.messages_sent;
          m.stats.bytes_sent += size;
        }
        break;
      case SendDecision::kDrop: {
        std::lock_guard<std::mutex> lock(m.mutex);
        ++m.stats.data_dropped;
        break;
      }
      case SendDecision::kDisconnect: {
        {
          std::lock_guard<std::mutex> lock(m.mutex);
          ++m.stats.clients_dropped;
        }
        spdlog::warn("console: client {} holds {} bytes unsent: dropped", client, con->get_buffered_amount());
        // A client that reads nothing never completes a close handshake: end its socket.
        con->terminate(ec);
        break;
      }
    }
  });
}

void WebServer::Close(ClientId client, const std::string& reason) {
  Impl& m = *impl_;
  asio::post(m.server.get_io_service(), [&m, client, reason] {
    auto hdl = m.Hdl(client);
    if (!hdl) return;
    std::error_code ec;
    m.server.close(*hdl, websocketpp::close::status::policy_violation, reason, ec);
  });
}

WebServerStats WebServer::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->stats;
}

std::size_t WebServer::clients() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->hdls.size();
}

}  // namespace beatsync::console
