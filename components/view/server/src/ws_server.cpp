#include "tandem/view/ws_server.hpp"

#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

namespace tandem::view {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

std::string mime_type(const std::filesystem::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json") return "application/json";
  if (e == ".png") return "image/png";
  if (e == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

bool offers_subprotocol(const std::string& header) {
  std::stringstream ss(header);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b != std::string::npos && item.substr(b, e - b + 1) == kSubprotocol) return true;
  }
  return false;
}

}  // namespace

class WsSession;

struct WsServer::Impl : std::enable_shared_from_this<WsServer::Impl> {
  ServerOptions options;
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::thread thread;

  mutable std::mutex mu;  // guards everything below and every session's queue and subscriptions
  std::vector<Channel> channels;
  std::map<uint64_t, std::shared_ptr<WsSession>> sessions;
  uint64_t next_client = 1;
  ServerStats stats;
  std::vector<ClientMessageIn> client_in;

  void accept();
  void serve_http(std::shared_ptr<beast::tcp_stream> stream, std::shared_ptr<beast::flat_buffer> buffer);
  void respond(std::shared_ptr<beast::tcp_stream> stream, std::shared_ptr<beast::flat_buffer> buffer,
               const http::request<http::string_body>& req);
  void start_ws(std::shared_ptr<beast::tcp_stream> stream, http::request<http::string_body> req);
  void push_locked(WsSession& s, Frame f);
};

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(std::shared_ptr<WsServer::Impl> server, tcp::socket socket, uint64_t id)
      : server_(std::move(server)), ws_(std::move(socket)), id_(id), queue_(server_->options.client_queue_bytes) {}

  // Guarded by server_->mu:
  ClientQueue& queue() { return queue_; }
  std::multimap<uint32_t, uint32_t> subs_by_channel;  // channel id -> subscription id
  std::map<uint32_t, uint32_t> channel_by_sub;        // subscription id -> channel id
  std::map<uint32_t, ClientChannel> client_channels;
  bool writing = false;
  bool open = false;
  std::chrono::steady_clock::time_point last_drop_status{};

  uint64_t id() const { return id_; }

  /// Tells the client about drops since the last report: at most once a second, or `now` (its
  /// queue ran empty, so the last drops are not left untold).
  void drop_status_locked(bool now) {
    const auto t = std::chrono::steady_clock::now();
    if (queue_.dropped_total() == 0 || (!now && t - last_drop_status < std::chrono::seconds(1))) return;
    const uint64_t fresh = queue_.take_new_drops();
    if (!fresh) return;
    last_drop_status = t;
    queue_.push({status_json(StatusLevel::Warning,
                             "dropped " + std::to_string(fresh) + " messages (" + std::to_string(queue_.dropped_total()) +
                                 " in all): this client reads slower than the run writes; its queue holds " +
                                 std::to_string(queue_.max_bytes()) + " bytes",
                             "drops"),
                 false, false});
  }

  void accept(http::request<http::string_body> req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, "tandem-view");
    }));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->close();
      self->on_open();
    });
  }

  /// Starts sending if nothing is in flight (call with server_->mu held, from any thread).
  void kick_locked() {
    if (writing || !open) return;
    writing = true;
    asio::post(ws_.get_executor(), [self = shared_from_this()] { self->write_next(); });
  }

  void close() {
    {
      std::lock_guard<std::mutex> lk(server_->mu);
      if (closed_) return;
      closed_ = true;
      open = false;
      server_->stats.data_dropped += queue_.dropped_total();
      server_->sessions.erase(id_);
    }
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  void on_open() {
    {
      std::lock_guard<std::mutex> lk(server_->mu);
      open = true;
      // A client that connects late gets the server's info and every channel at once.
      ServerInfo info = server_->options.info;
      info.session_id = info.session_id.empty() ? "tandem" : info.session_id;
      queue_.push({server_info_json(info), false, false});
      if (!server_->channels.empty()) queue_.push({advertise_json(server_->channels), false, false});
      kick_locked();
    }
    read_next();
  }

  void write_next() {
    std::optional<Frame> f;
    {
      std::lock_guard<std::mutex> lk(server_->mu);
      f = queue_.pop();
      if (!f) {
        drop_status_locked(true);
        f = queue_.pop();
      }
      if (!f) {
        writing = false;
        return;
      }
    }
    current_ = std::move(*f);
    ws_.binary(current_.binary);
    ws_.async_write(asio::buffer(current_.bytes), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        std::lock_guard<std::mutex> lk(self->server_->mu);
        self->writing = false;
        return;  // the read side closes the session
      }
      {
        std::lock_guard<std::mutex> lk(self->server_->mu);
        ++self->server_->stats.frames_sent;
      }
      self->write_next();
    });
  }

  void read_next() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->close();
      self->on_message();
      self->in_.consume(self->in_.size());
      self->read_next();
    });
  }

  void on_message() {
    const auto data = in_.data();
    const auto* p = static_cast<const uint8_t*>(data.data());
    std::lock_guard<std::mutex> lk(server_->mu);
    try {
      if (ws_.got_binary()) {
        ClientMessage m = parse_client_binary(p, data.size());
        const auto it = client_channels.find(m.channel_id);
        if (it == client_channels.end()) {
          error_locked("clientMessageData for channel " + std::to_string(m.channel_id) + ", which this client did not advertise (or which was refused)");
          return;
        }
        server_->client_in.push_back({id_, it->second, std::move(m.payload)});
        return;
      }
      const ClientOp op = parse_client_text(std::string(reinterpret_cast<const char*>(p), data.size()));
      switch (op.kind) {
        case ClientOp::Kind::Subscribe:
          for (const auto& [sub, ch] : op.subscribe) {
            const bool known = std::any_of(server_->channels.begin(), server_->channels.end(), [&](const Channel& c) { return c.id == ch; });
            if (!known) {
              error_locked("subscribe: channel " + std::to_string(ch) + " is not advertised");
              continue;
            }
            if (channel_by_sub.count(sub)) {
              error_locked("subscribe: subscription id " + std::to_string(sub) + " is in use");
              continue;
            }
            channel_by_sub[sub] = ch;
            subs_by_channel.emplace(ch, sub);
          }
          break;
        case ClientOp::Kind::Unsubscribe:
          for (uint32_t sub : op.ids) {
            const auto it = channel_by_sub.find(sub);
            if (it == channel_by_sub.end()) continue;
            for (auto r = subs_by_channel.equal_range(it->second); r.first != r.second; ++r.first)
              if (r.first->second == sub) {
                subs_by_channel.erase(r.first);
                break;
              }
            channel_by_sub.erase(it);
          }
          break;
        case ClientOp::Kind::Advertise:
          for (const auto& c : op.advertise) {
            const std::string why = server_->options.accept_client_topic
                                        ? server_->options.accept_client_topic(c)
                                        : std::string("client publishing is off (start tandem view with --allow-publish)");
            if (!why.empty()) {
              error_locked("advertise of '" + c.topic + "' refused: " + why);
              continue;
            }
            client_channels[c.id] = c;
          }
          break;
        case ClientOp::Kind::Unadvertise:
          for (uint32_t id : op.ids) client_channels.erase(id);
          break;
        case ClientOp::Kind::Other:
          error_locked("op '" + op.op + "' is not supported by this server");
          break;
      }
    } catch (const ProtocolError& e) {
      error_locked(std::string("bad client message: ") + e.what());
    }
  }

  void error_locked(const std::string& text) {
    queue_.push({status_json(StatusLevel::Error, text), false, false});
    kick_locked();
  }

  std::shared_ptr<WsServer::Impl> server_;
  websocket::stream<beast::tcp_stream> ws_;
  uint64_t id_;
  ClientQueue queue_;
  beast::flat_buffer in_;
  Frame current_;
  bool closed_ = false;
};

void WsServer::Impl::push_locked(WsSession& s, Frame f) {
  s.queue().push(std::move(f));
  s.drop_status_locked(false);
  s.kick_locked();
}

void WsServer::Impl::accept() {
  acceptor.async_accept([self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec == asio::error::operation_aborted) return;
    } else {
      // A small kernel send buffer keeps what a slow client has not read in its ClientQueue, where
      // it is bounded, dropped oldest first and reported, rather than in megabytes of socket
      // buffer that hide a stalled client (512 KiB still fills a 100 Mbit/s link at 40 ms RTT).
      beast::error_code opt_ec;
      socket.set_option(asio::socket_base::send_buffer_size(512 * 1024), opt_ec);
      socket.set_option(tcp::no_delay(true), opt_ec);
      auto stream = std::make_shared<beast::tcp_stream>(std::move(socket));
      self->serve_http(stream, std::make_shared<beast::flat_buffer>());
    }
    self->accept();
  });
}

void WsServer::Impl::serve_http(std::shared_ptr<beast::tcp_stream> stream, std::shared_ptr<beast::flat_buffer> buffer) {
  auto req = std::make_shared<http::request<http::string_body>>();
  stream->expires_after(std::chrono::seconds(30));
  http::async_read(*stream, *buffer, *req, [self = shared_from_this(), stream, buffer, req](beast::error_code ec, std::size_t) {
    if (ec) return;
    if (websocket::is_upgrade(*req)) {
      if (!offers_subprotocol(std::string((*req)[http::field::sec_websocket_protocol]))) {
        auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request, req->version());
        res->set(http::field::content_type, "text/plain");
        res->body() = std::string("this server speaks the WebSocket subprotocol ") + kSubprotocol + " only\n";
        res->prepare_payload();
        http::async_write(*stream, *res, [stream, res](beast::error_code, std::size_t) {
          beast::error_code e;
          stream->socket().shutdown(tcp::socket::shutdown_both, e);
        });
        return;
      }
      stream->expires_never();
      self->start_ws(stream, std::move(*req));
      return;
    }
    self->respond(stream, buffer, *req);
  });
}

void WsServer::Impl::respond(std::shared_ptr<beast::tcp_stream> stream, std::shared_ptr<beast::flat_buffer> buffer,
                             const http::request<http::string_body>& req) {
  auto res = std::make_shared<http::response<http::string_body>>(http::status::ok, req.version());
  res->set(http::field::server, "tandem-view");
  res->keep_alive(req.keep_alive());
  std::string target(req.target());
  if (const auto q = target.find('?'); q != std::string::npos) target.resize(q);
  namespace fs = std::filesystem;
  std::optional<fs::path> file;
  if (req.method() == http::verb::get && !options.page_dir.empty() && target.find("..") == std::string::npos) {
    const fs::path p = fs::path(options.page_dir) / (target == "/" ? std::string("index.html") : target.substr(1));
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) file = p;
  }
  if (file) {
    std::ifstream f(*file, std::ios::binary);
    res->body().assign(std::istreambuf_iterator<char>(f), {});
    res->set(http::field::content_type, mime_type(*file));
    res->set(http::field::cache_control, "no-store");
  } else {
    res->result(req.method() == http::verb::get ? http::status::not_found : http::status::method_not_allowed);
    res->set(http::field::content_type, "text/plain");
    res->body() = options.page_dir.empty() ? std::string("no live page here; connect a Foxglove client to ws://this-address\n")
                                           : std::string("not found\n");
  }
  res->prepare_payload();
  http::async_write(*stream, *res, [self = shared_from_this(), stream, buffer, res](beast::error_code ec, std::size_t) {
    if (ec) return;
    if (res->need_eof()) {
      beast::error_code e;
      stream->socket().shutdown(tcp::socket::shutdown_send, e);
      return;
    }
    self->serve_http(stream, buffer);
  });
}

void WsServer::Impl::start_ws(std::shared_ptr<beast::tcp_stream> stream, http::request<http::string_body> req) {
  std::shared_ptr<WsSession> s;
  {
    std::lock_guard<std::mutex> lk(mu);
    const uint64_t id = next_client++;
    s = std::make_shared<WsSession>(shared_from_this(), stream->release_socket(), id);
    sessions[id] = s;
    ++stats.clients_total;
  }
  s->accept(std::move(req));
}

WsServer::WsServer(ServerOptions options) : impl_(std::make_shared<Impl>()) {
  impl_->options = std::move(options);
  beast::error_code ec;
  const auto addr = asio::ip::make_address(impl_->options.bind, ec);
  if (ec) throw std::runtime_error("view: --bind '" + impl_->options.bind + "' is no IP address: " + ec.message());
  const tcp::endpoint ep(addr, impl_->options.port);
  const std::string where = impl_->options.bind + ":" + std::to_string(impl_->options.port);
  impl_->acceptor.open(ep.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(ep, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("view: cannot listen on " + where + ": " + ec.message());
  port_ = impl_->acceptor.local_endpoint().port();
  impl_->accept();
  impl_->thread = std::thread([impl = impl_] { impl->io.run(); });
}

WsServer::~WsServer() {
  asio::post(impl_->io, [impl = impl_] {
    beast::error_code ec;
    impl->acceptor.close(ec);
    std::map<uint64_t, std::shared_ptr<WsSession>> s;
    {
      std::lock_guard<std::mutex> lk(impl->mu);
      s = impl->sessions;
    }
    for (auto& [id, session] : s) session->close();
    impl->io.stop();
  });
  if (impl_->thread.joinable()) impl_->thread.join();
}

void WsServer::add_channels(const std::vector<Channel>& channels) {
  std::lock_guard<std::mutex> lk(impl_->mu);
  impl_->channels.insert(impl_->channels.end(), channels.begin(), channels.end());
  const std::string ad = advertise_json(channels);
  for (auto& [id, s] : impl_->sessions)
    if (s->open) {
      s->queue().push({ad, false, false});
      s->kick_locked();
    }
}

void WsServer::publish(uint32_t channel_id, uint64_t log_time_ns, const uint8_t* data, std::size_t size) {
  std::lock_guard<std::mutex> lk(impl_->mu);
  for (auto& [id, s] : impl_->sessions) {
    if (!s->open) continue;
    for (auto r = s->subs_by_channel.equal_range(channel_id); r.first != r.second; ++r.first)
      impl_->push_locked(*s, {message_data(r.first->second, log_time_ns, data, size), true, true});
  }
}

void WsServer::publish_time(uint64_t time_ns) {
  std::lock_guard<std::mutex> lk(impl_->mu);
  for (auto& [id, s] : impl_->sessions)
    if (s->open) impl_->push_locked(*s, {time_message(time_ns), true, true});
}

void WsServer::status(StatusLevel level, const std::string& message, const std::string& id) {
  std::lock_guard<std::mutex> lk(impl_->mu);
  for (auto& [cid, s] : impl_->sessions)
    if (s->open) {
      s->queue().push({status_json(level, message, id), false, false});
      s->kick_locked();
    }
}

void WsServer::status_to(uint64_t client, StatusLevel level, const std::string& message) {
  std::lock_guard<std::mutex> lk(impl_->mu);
  const auto it = impl_->sessions.find(client);
  if (it == impl_->sessions.end() || !it->second->open) return;
  it->second->queue().push({status_json(level, message), false, false});
  it->second->kick_locked();
}

bool WsServer::subscribed(uint32_t channel_id) const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  for (const auto& [id, s] : impl_->sessions)
    if (s->open && s->subs_by_channel.count(channel_id)) return true;
  return false;
}

std::size_t WsServer::clients() const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  return impl_->sessions.size();
}

ServerStats WsServer::stats() const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  ServerStats s = impl_->stats;
  for (const auto& [id, session] : impl_->sessions) s.data_dropped += session->queue().dropped_total();
  return s;
}

bool WsServer::drained() const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  for (const auto& [id, s] : impl_->sessions)
    if (s->open && (s->writing || !s->queue().empty())) return false;
  return true;
}

std::vector<ClientMessageIn> WsServer::take_client_messages() {
  std::lock_guard<std::mutex> lk(impl_->mu);
  std::vector<ClientMessageIn> v;
  v.swap(impl_->client_in);
  return v;
}

}  // namespace tandem::view
