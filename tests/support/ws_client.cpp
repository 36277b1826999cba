#define ASIO_STANDALONE
#include "ws_client.hpp"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

namespace beatsync::testing {

using Client = websocketpp::client<websocketpp::config::asio_client>;

struct WsClient::Impl {
  Client client;
  websocketpp::connection_hdl hdl;
  std::thread thread;
  mutable std::mutex mutex;
  std::condition_variable cv;
  std::deque<Message> inbox;
  bool opened = false, closed = false, stalled = false;
  std::string failure, selected;
};

WsClient::WsClient(const std::string& url, const std::string& subprotocol, std::chrono::milliseconds timeout,
                   int receive_buffer_bytes)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (receive_buffer_bytes > 0)
    m.client.set_tcp_post_init_handler([&m, receive_buffer_bytes](websocketpp::connection_hdl h) {
      std::error_code ec;
      m.client.get_con_from_hdl(h)->get_socket().set_option(asio::socket_base::receive_buffer_size(receive_buffer_bytes), ec);
    });
  m.client.clear_access_channels(websocketpp::log::alevel::all);
  m.client.clear_error_channels(websocketpp::log::elevel::all);
  m.client.init_asio();
  m.client.set_open_handler([&m](websocketpp::connection_hdl h) {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.opened = true;
    m.selected = m.client.get_con_from_hdl(h)->get_response_header("Sec-WebSocket-Protocol");
    m.cv.notify_all();
  });
  m.client.set_fail_handler([&m](websocketpp::connection_hdl h) {
    std::lock_guard<std::mutex> lock(m.mutex);
    auto con = m.client.get_con_from_hdl(h);
    m.failure = con->get_ec().message() + " (HTTP " + std::to_string(con->get_response_code()) + ")";
    m.closed = true;
    m.cv.notify_all();
  });
  m.client.set_close_handler([&m](websocketpp::connection_hdl) {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.closed = true;
    m.cv.notify_all();
  });
  m.client.set_message_handler([&m](websocketpp::connection_hdl, Client::message_ptr msg) {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.inbox.push_back({msg->get_opcode() == websocketpp::frame::opcode::binary, msg->get_payload()});
    m.cv.notify_all();
  });
  std::error_code ec;
  auto con = m.client.get_connection(url, ec);
  if (ec) throw std::runtime_error("WebSocket " + url + ": " + ec.message());
  if (!subprotocol.empty()) con->add_subprotocol(subprotocol);
  m.hdl = con->get_handle();
  m.client.connect(con);
  m.thread = std::thread([&m] { m.client.run(); });
  std::unique_lock<std::mutex> lock(m.mutex);
  m.cv.wait_for(lock, timeout, [&] { return m.opened || m.closed; });
  if (!m.opened) {
    const std::string why = m.failure.empty() ? "no answer in " + std::to_string(timeout.count()) + " ms" : m.failure;
    lock.unlock();
    m.client.stop();
    m.thread.join();
    throw std::runtime_error("WebSocket " + url + ": " + why);
  }
}

WsClient::~WsClient() {
  Resume();
  std::error_code ec;
  impl_->client.close(impl_->hdl, websocketpp::close::status::normal, "done", ec);
  {
    std::unique_lock<std::mutex> lock(impl_->mutex);
    impl_->cv.wait_for(lock, std::chrono::seconds(2), [&] { return impl_->closed; });
  }
  impl_->client.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

void WsClient::SendText(const std::string& text) {
  std::error_code ec;
  impl_->client.send(impl_->hdl, text, websocketpp::frame::opcode::text, ec);
  if (ec) throw std::runtime_error("WebSocket send: " + ec.message());
}

std::optional<WsClient::Message> WsClient::Receive(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->cv.wait_for(lock, timeout, [&] { return !impl_->inbox.empty() || impl_->closed; });
  if (impl_->inbox.empty()) return std::nullopt;
  Message m = std::move(impl_->inbox.front());
  impl_->inbox.pop_front();
  return m;
}

bool WsClient::open() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->opened && !impl_->closed;
}

std::string WsClient::subprotocol() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->selected;
}

void WsClient::Stall() {
  Impl& m = *impl_;
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    if (m.stalled) return;
    m.stalled = true;
  }
  // The client's only thread waits here: nothing is read from the socket meanwhile.
  asio::post(m.client.get_io_service(), [&m] {
    std::unique_lock<std::mutex> lock(m.mutex);
    m.cv.wait(lock, [&] { return !m.stalled; });
  });
}

void WsClient::Resume() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->stalled = false;
  impl_->cv.notify_all();
}

}  // namespace beatsync::testing
