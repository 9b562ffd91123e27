#include "tools/station/web_server.hpp"

#include <chrono>
#include <deque>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace tools::station {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

// Messages waiting for one slow page: beyond this the oldest droppable ones go.
constexpr std::size_t kMaxQueuedMessages = 256;
constexpr std::size_t kMaxMessageBytes = 64 * 1024;     // from the page: input is a few dozen bytes
constexpr std::size_t kMaxRequestBodyBytes = 4 * 1024;  // GETs only
constexpr std::size_t kMaxFileBytes = 64u * 1024u * 1024u;

}  // namespace

class WsSession;

struct WebServer::State {
  State(asio::io_context& io_context, std::string root, WebHandlers h)
      : io(io_context), acceptor(io_context), web_root(std::move(root)), handlers(std::move(h)) {}
  asio::io_context& io;
  tcp::acceptor acceptor;
  std::string web_root;
  WebHandlers handlers;
  std::set<WsSession*> clients;
  std::uint64_t next_id = 1;
};

class WsSession : public WebClient, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, std::shared_ptr<WebServer::State> state)
      : ws_(std::move(socket)), state_(std::move(state)), id_(state_->next_id++) {}

  void Run(http::request<http::string_body> request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(kMaxMessageBytes);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->open_ = true;
      self->state_->clients.insert(self.get());
      if (self->state_->handlers.on_open) self->state_->handlers.on_open(*self);
      self->Read();
    });
  }

  void Send(std::string text, bool droppable) override {
    if (!open_) return;
    if (queue_.size() >= kMaxQueuedMessages) {
      // The front one may be on the wire: never drop it.
      for (auto it = queue_.begin() + (writing_ ? 1 : 0); it != queue_.end(); ++it) {
        if (it->second) {
          queue_.erase(it);
          break;
        }
      }
      if (queue_.size() >= kMaxQueuedMessages && droppable) return;
    }
    queue_.emplace_back(std::move(text), droppable);
    if (!writing_) Write();
  }

  std::uint64_t id() const override { return id_; }

 private:
  void Read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->Close();
        return;
      }
      const std::string text = beast::buffers_to_string(self->buffer_.data());
      self->buffer_.consume(self->buffer_.size());
      if (self->state_->handlers.on_message) self->state_->handlers.on_message(*self, text);
      self->Read();
    });
  }

  void Write() {
    writing_ = true;
    ws_.text(true);
    ws_.async_write(asio::buffer(queue_.front().first), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      if (!self->queue_.empty()) self->queue_.pop_front();
      if (ec) {
        self->Close();
        return;
      }
      if (!self->queue_.empty() && self->open_) self->Write();
    });
  }

  void Close() {
    if (!open_) return;
    open_ = false;
    state_->clients.erase(this);
    queue_.clear();
    if (state_->handlers.on_close) state_->handlers.on_close(*this);
  }

  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<WebServer::State> state_;
  std::uint64_t id_;
  beast::flat_buffer buffer_;
  std::deque<std::pair<std::string, bool>> queue_;
  bool writing_ = false;
  bool open_ = false;
};

namespace {

http::response<http::string_body> Reply(const http::request<http::string_body>& req, http::status status,
                                        const std::string& type, std::string body) {
  http::response<http::string_body> res{status, req.version()};
  res.set(http::field::server, "stickslip-station");
  res.set(http::field::content_type, type);
  // The page and its data change with every build and run: never cached.
  res.set(http::field::cache_control, "no-store");
  res.keep_alive(req.keep_alive());
  const std::size_t size = body.size();
  const bool head = req.method() == http::verb::head;
  res.body() = head ? std::string() : std::move(body);
  res.prepare_payload();
  if (head) res.content_length(size);
  return res;
}

std::optional<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return std::nullopt;
  const std::streamoff size = in.tellg();
  if (size < 0 || static_cast<std::uint64_t>(size) > kMaxFileBytes) return std::nullopt;
  in.seekg(0);
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), size);
  if (!in) return std::nullopt;
  return text;
}

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, std::shared_ptr<WebServer::State> state)
      : stream_(std::move(socket)), state_(std::move(state)) {}

  void Read() {
    parser_.emplace();
    parser_->body_limit(kMaxRequestBodyBytes);
    stream_.expires_after(std::chrono::seconds(60));
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->Handle(self->parser_->release());
    });
  }

 private:
  void Handle(http::request<http::string_body> req) {
    if (websocket::is_upgrade(req)) {
      stream_.expires_never();
      std::make_shared<WsSession>(stream_.release_socket(), state_)->Run(std::move(req));
      return;
    }
    Write(Respond(req));
  }

  http::response<http::string_body> Respond(const http::request<http::string_body>& req) {
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      return Reply(req, http::status::method_not_allowed, "text/plain", "only GET and HEAD\n");
    }
    std::string target(req.target());
    const std::size_t query = target.find('?');
    if (query != std::string::npos) target.resize(query);
    if (target.rfind("/api/", 0) == 0) {
      std::optional<HttpReply> reply;
      if (state_->handlers.api) reply = state_->handlers.api(target.substr(5));
      if (!reply) return Reply(req, http::status::not_found, "text/plain", "no such data: " + target + "\n");
      return Reply(req, http::status::ok, reply->content_type, std::move(reply->body));
    }
    const std::optional<std::string> path = StaticPath(state_->web_root, target);
    std::optional<std::string> body = path ? ReadFile(*path) : std::nullopt;
    if (!body) return Reply(req, http::status::not_found, "text/plain", "not found: " + target + "\n");
    return Reply(req, http::status::ok, ContentType(*path), std::move(*body));
  }

  void Write(http::response<http::string_body> response) {
    auto res = std::make_shared<http::response<http::string_body>>(std::move(response));
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec || res->need_eof()) {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->Read();
    });
  }

  beast::tcp_stream stream_;
  std::shared_ptr<WebServer::State> state_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

void Accept(const std::shared_ptr<WebServer::State>& state) {
  state->acceptor.async_accept([state](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (!ec) std::make_shared<HttpSession>(std::move(socket), state)->Read();
    Accept(state);
  });
}

}  // namespace

std::optional<std::string> StaticPath(const std::string& web_root, const std::string& target) {
  if (target.empty() || target[0] != '/' || target.size() > 512) return std::nullopt;
  for (const char c : target) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '/' ||
                       c == '.' || c == '_' || c == '-';
    if (!plain) return std::nullopt;
  }
  if (target.find("..") != std::string::npos || target.find("//") != std::string::npos) return std::nullopt;
  if (target == "/") return web_root + "/app/index.html";
  // three.js from the npm package the lock file pins, served as it was installed.
  const std::string vendor = "/vendor/three/";
  if (target.rfind(vendor, 0) == 0) {
    const std::string rest = target.substr(vendor.size());
    if (rest.rfind("build/", 0) != 0 && rest.rfind("examples/jsm/", 0) != 0) return std::nullopt;
    return web_root + "/node_modules/three/" + rest;
  }
  return web_root + "/app" + target;
}

std::string ContentType(const std::string& path) {
  const auto ends = [&](const char* ext) {
    const std::string e(ext);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js") || ends(".mjs")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".json")) return "application/json";
  if (ends(".png")) return "image/png";
  if (ends(".svg")) return "image/svg+xml";
  return "application/octet-stream";
}

WebServer::WebServer(asio::io_context& io, std::uint16_t port, std::string web_root, WebHandlers handlers)
    : state_(std::make_shared<State>(io, std::move(web_root), std::move(handlers))) {
  const tcp::endpoint local(asio::ip::make_address_v4("127.0.0.1"), port);
  beast::error_code ec;
  state_->acceptor.open(local.protocol(), ec);
  if (!ec) state_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) state_->acceptor.bind(local, ec);
  if (!ec) state_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("cannot serve the page on 127.0.0.1:" + std::to_string(port) + ": " + ec.message() +
                             " (another station running? pick a free port with --http-port, or 0)");
  }
  Accept(state_);
}

WebServer::~WebServer() {
  beast::error_code ignored;
  state_->acceptor.close(ignored);
  state_->handlers = {};
}

std::uint16_t WebServer::port() const { return state_->acceptor.local_endpoint().port(); }

void WebServer::Broadcast(const std::string& text, bool droppable) {
  const std::set<WsSession*> clients = state_->clients;
  for (WsSession* c : clients) c->Send(text, droppable);
}

std::size_t WebServer::client_count() const { return state_->clients.size(); }

}  // namespace tools::station
