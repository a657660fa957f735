#include "tandem/app/live_server.hpp"

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <utility>  // before Asio: Boost 1.74's awaitable.hpp uses std::exchange without it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tandem/app/frame_queue.hpp"
#include "tandem/core/config.hpp"

namespace tandem::app {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

namespace {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";

std::uint64_t steady_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

json channel_json(const runtime::LogChannel& c) {
  return {{"id", c.id},
          {"topic", c.topic},
          {"encoding", c.message_encoding},
          {"schemaName", c.schema_name},
          {"schema", c.schema},
          {"schemaEncoding", c.schema_encoding}};
}

OutFrame text_frame(const json& j) {
  OutFrame f;
  f.control = true;
  f.payload = std::make_shared<const std::string>(j.dump());
  return f;
}

/// The Sec-WebSocket-Protocol list of the upgrade request holds ours.
bool asks_for_subprotocol(std::string_view header) {
  std::size_t start = 0;
  while (start <= header.size()) {
    const std::size_t comma = header.find(',', start);
    std::string_view item =
        header.substr(start, comma == std::string_view::npos ? header.npos : comma - start);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item == kSubprotocol) return true;
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return false;
}

}  // namespace

struct LiveServer::Impl {
  struct Client : std::enable_shared_from_this<Client> {
    Client(Impl& owner, tcp::socket socket, std::string addr, std::size_t stats_index)
        : impl(owner),
          ws(std::move(socket)),
          address(std::move(addr)),
          index(stats_index),
          queue(owner.options.client_queue_frames, owner.options.client_queue_bytes) {}

    Impl& impl;
    websocket::stream<beast::tcp_stream> ws;
    beast::flat_buffer buffer;
    std::string address;
    std::size_t index;  ///< into Impl::stats
    // Guarded by Impl::mutex:
    FrameQueue queue;
    std::unordered_map<std::uint32_t, std::uint16_t> subscriptions;  ///< sub id -> channel
    std::unordered_map<std::uint16_t, std::uint32_t> by_channel;     ///< channel -> sub id
    bool writing = false, pump_posted = false, open = false;
    OutFrame in_flight;
    std::array<net::const_buffer, 2> buffers;
  };

  explicit Impl(LiveServerOptions o) : options(std::move(o)), ioc(1), acceptor(ioc) {}

  LiveServerOptions options;
  net::io_context ioc;
  tcp::acceptor acceptor;
  std::thread thread;
  int port = 0;
  std::string session_id = std::to_string(wall_ns());

  mutable std::mutex mutex;  // everything below
  std::map<std::uint16_t, runtime::LogChannel> channels;
  std::vector<std::shared_ptr<Client>> clients;  ///< open ones
  std::vector<LiveClientStats> stats;            ///< every client seen
  LiveServerCounters counters;
  std::function<void(const ReplayControl&)> replay_handler;
  std::vector<TapTime> taps;

  // --- queueing (any thread, mutex held) ---

  void push_locked(const std::shared_ptr<Client>& c, OutFrame f) {
    const std::uint64_t dropped_before = c->queue.counters().dropped;
    c->queue.push(std::move(f));
    const FrameQueueCounters& q = c->queue.counters();
    counters.frames_dropped += q.dropped - dropped_before;
    LiveClientStats& s = stats[c->index];
    s.dropped = q.dropped;
    s.max_queued_bytes = q.max_bytes_seen;
    s.max_queued_frames = q.max_frames_seen;
    if (!c->writing && !c->pump_posted) {
      c->pump_posted = true;
      net::post(ioc, [c] { c->impl.pump(c); });
    }
  }

  void status_locked(const std::shared_ptr<Client>& c, int level, const std::string& text) {
    push_locked(c, text_frame({{"op", "status"}, {"level", level}, {"message", text}}));
  }

  // --- io thread ---

  void pump(const std::shared_ptr<Client>& c) {
    std::unique_lock lock(mutex);
    c->pump_posted = false;
    if (c->writing || !c->open) return;
    std::optional<OutFrame> f = c->queue.pop();
    if (!f) return;
    c->writing = true;
    c->in_flight = std::move(*f);
    lock.unlock();
    const OutFrame& out = c->in_flight;
    c->ws.binary(out.binary);
    c->buffers = {net::const_buffer(out.header.data(), out.header_size),
                  net::const_buffer(out.payload->data(), out.payload->size())};
    c->ws.async_write(c->buffers, [this, c](beast::error_code ec, std::size_t) {
      {
        std::lock_guard g(mutex);
        c->writing = false;
        c->in_flight = OutFrame{};
        if (!ec) {
          ++counters.frames_sent;
          ++stats[c->index].sent;
        }
      }
      if (ec) return drop(c);
      pump(c);
    });
  }

  void drop(const std::shared_ptr<Client>& c) {
    std::lock_guard g(mutex);
    if (!c->open) return;
    c->open = false;
    stats[c->index].open = false;
    std::erase(clients, c);
    beast::error_code ignored;
    beast::get_lowest_layer(c->ws).socket().close(ignored);
  }

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec) return;  // acceptor closed (shutdown)
      std::make_shared<HttpSession>(*this, std::move(socket))->read();
      accept();
    });
  }

  struct HttpSession : std::enable_shared_from_this<HttpSession> {
    HttpSession(Impl& owner, tcp::socket socket) : impl(owner), stream(std::move(socket)) {}
    Impl& impl;
    beast::tcp_stream stream;
    beast::flat_buffer buffer;
    std::optional<http::request_parser<http::string_body>> parser;

    void read() {
      parser.emplace();
      parser->header_limit(16 * 1024);
      parser->body_limit(64 * 1024);  // we take no uploads
      stream.expires_after(std::chrono::seconds(30));
      http::async_read(stream, buffer, *parser,
                       [self = shared_from_this()](beast::error_code ec, std::size_t) {
                         if (ec) return;  // closed, timed out or not HTTP: just drop it
                         self->handle();
                       });
    }

    void handle() {
      http::request<http::string_body> req = parser->release();
      if (websocket::is_upgrade(req)) return upgrade(std::move(req));
      {
        std::lock_guard g(impl.mutex);
        ++impl.counters.http_requests;
      }
      const bool keep = req.keep_alive();
      if (req.method() != http::verb::get && req.method() != http::verb::head)
        return reply_text(http::status::method_not_allowed, "only GET and HEAD\n", keep,
                          req.version());
      const std::optional<std::filesystem::path> file =
          resolve_static_path(std::string_view(req.target().data(), req.target().size()),
                              impl.options.roots);
      beast::error_code ec;
      http::file_body::value_type body;
      if (file) body.open(file->c_str(), beast::file_mode::scan, ec);
      if (!file || ec) {
        {
          std::lock_guard g(impl.mutex);
          ++impl.counters.http_not_found;
        }
        return reply_text(http::status::not_found, "not found\n", keep, req.version());
      }
      const std::uint64_t size = body.size();
      if (req.method() == http::verb::head) {  // the headers a GET would get, no body
        auto res = std::make_shared<http::response<http::empty_body>>(http::status::ok,
                                                                      req.version());
        set_file_headers(*res, *file, size, keep);
        return send(res);
      }
      auto res = std::make_shared<http::response<http::file_body>>(
          std::piecewise_construct, std::make_tuple(std::move(body)),
          std::make_tuple(http::status::ok, req.version()));
      set_file_headers(*res, *file, size, keep);
      send(res);
    }

    template <class Response>
    static void set_file_headers(Response& res, const std::filesystem::path& file,
                                 std::uint64_t size, bool keep) {
      res.set(http::field::server, "tandem");
      res.set(http::field::content_type, content_type_of(file));
      res.set(http::field::cache_control, "no-store");
      res.set("X-Content-Type-Options", "nosniff");
      res.content_length(size);
      res.keep_alive(keep);
    }

    template <class Response>
    void send(std::shared_ptr<Response> res) {
      http::async_write(stream, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
        if (ec || !res->keep_alive()) {
          beast::error_code ignored;
          self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
          return;
        }
        self->read();
      });
    }

    void reply_text(http::status status, const std::string& text, bool keep, unsigned version) {
      auto res = std::make_shared<http::response<http::string_body>>(status, version);
      res->set(http::field::server, "tandem");
      res->set(http::field::content_type, "text/plain; charset=utf-8");
      res->body() = text;
      res->prepare_payload();
      res->keep_alive(keep);
      send(res);
    }

    void upgrade(http::request<http::string_body> req) {
      const auto proto = req[http::field::sec_websocket_protocol];
      if (!asks_for_subprotocol(std::string_view(proto.data(), proto.size())))
        return reply_text(http::status::bad_request,
                          std::string("WebSocket clients must ask for subprotocol ") +
                              kSubprotocol + "\n",
                          false, req.version());
      beast::error_code ec;
      const tcp::endpoint peer = stream.socket().remote_endpoint(ec);
      const std::string addr =
          ec ? std::string("?") : fmt::format("{}:{}", peer.address().to_string(), peer.port());
      std::shared_ptr<Client> c;
      {
        std::lock_guard g(impl.mutex);
        impl.stats.push_back({addr, 0, 0, 0, 0, false});
        c = std::make_shared<Client>(impl, stream.release_socket(), addr, impl.stats.size() - 1);
      }
      stream.expires_never();
      c->ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      c->ws.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
        res.set(http::field::server, "tandem");
        res.set(http::field::sec_websocket_protocol, kSubprotocol);
      }));
      c->ws.read_message_max(impl.options.max_client_message);
      c->ws.auto_fragment(false);  // one frame per message: fewer writes for the big /scene ones
      Impl& owner = impl;
      c->ws.async_accept(req, [&owner, c](beast::error_code accept_ec) {
        if (accept_ec) return;
        owner.opened(c);
      });
    }
  };

  void opened(const std::shared_ptr<Client>& c) {
    {
      std::lock_guard g(mutex);
      c->open = true;
      stats[c->index].open = true;
      ++counters.clients_accepted;
      clients.push_back(c);
      json meta = json::object();
      for (const auto& [k, v] : options.metadata) meta[k] = v;
      push_locked(c, text_frame({{"op", "serverInfo"},
                                 {"name", options.name},
                                 {"capabilities", json::array()},
                                 {"supportedEncodings", json::array()},
                                 {"metadata", meta},
                                 {"sessionId", session_id}}));
      if (!channels.empty()) {
        json list = json::array();
        for (const auto& [id, ch] : channels) list.push_back(channel_json(ch));
        push_locked(c, text_frame({{"op", "advertise"}, {"channels", list}}));
      }
    }
    read(c);
  }

  void read(const std::shared_ptr<Client>& c) {
    c->ws.async_read(c->buffer, [this, c](beast::error_code ec, std::size_t) {
      if (ec) {
        if (ec == websocket::error::message_too_big) {
          std::lock_guard g(mutex);
          ++counters.oversized_closed;
        }
        return drop(c);  // Beast has sent the close frame (1009) where it could
      }
      const bool text = c->ws.got_text();
      std::string message = beast::buffers_to_string(c->buffer.data());
      c->buffer.consume(c->buffer.size());
      if (text)
        handle_text(c, message);
      else {
        std::lock_guard g(mutex);
        ++counters.binary_ignored;
        status_locked(c, 1, "binary client messages are not supported (no clientPublish); ignored");
      }
      read(c);
    });
  }

  static bool as_u32(const json& v, std::uint32_t& out) {
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
      return false;
    const std::uint64_t x = v.get<std::uint64_t>();
    if (x > 0xffffffffu) return false;
    out = static_cast<std::uint32_t>(x);
    return true;
  }

  void handle_text(const std::shared_ptr<Client>& c, const std::string& text) {
    const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
    std::function<void(const ReplayControl&)> handler;
    ReplayControl control;
    {
      std::lock_guard g(mutex);
      if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) {
        ++counters.malformed;
        return status_locked(c, 1, "malformed message ignored (expected a JSON object with op)");
      }
      const std::string op = j["op"].get<std::string>();
      if (op == "subscribe") {
        if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) {
          ++counters.malformed;
          return status_locked(c, 1, "subscribe without a subscriptions array ignored");
        }
        for (const json& s : j["subscriptions"]) {
          std::uint32_t id = 0, channel = 0;
          if (!s.is_object() || !s.contains("id") || !s.contains("channelId") ||
              !as_u32(s["id"], id) || !as_u32(s["channelId"], channel)) {
            ++counters.malformed;
            status_locked(c, 1, "subscription without integer id and channelId ignored");
            continue;
          }
          if (channel > 0xffff || !channels.contains(static_cast<std::uint16_t>(channel))) {
            ++counters.unknown_channels;
            status_locked(c, 1, fmt::format("subscribe to unknown channel {} ignored", channel));
            continue;
          }
          const auto ch = static_cast<std::uint16_t>(channel);
          if (c->subscriptions.contains(id) || c->by_channel.contains(ch)) {
            ++counters.malformed;
            status_locked(c, 1,
                          fmt::format("subscription {} to channel {}: id or channel already "
                                      "subscribed; ignored",
                                      id, channel));
            continue;
          }
          c->subscriptions[id] = ch;
          c->by_channel[ch] = id;
        }
        return;
      }
      if (op == "unsubscribe") {
        if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array()) {
          ++counters.malformed;
          return status_locked(c, 1, "unsubscribe without a subscriptionIds array ignored");
        }
        for (const json& s : j["subscriptionIds"]) {
          std::uint32_t id = 0;
          if (!as_u32(s, id)) {
            ++counters.malformed;
            continue;
          }
          const auto it = c->subscriptions.find(id);
          if (it == c->subscriptions.end()) {
            ++counters.unknown_subscriptions;
            status_locked(c, 1, fmt::format("unsubscribe of unknown subscription {} ignored", id));
            continue;
          }
          c->by_channel.erase(it->second);
          c->subscriptions.erase(it);
        }
        return;
      }
      if (op == "tandem.replay" && replay_handler) {
        const std::string action = j.value("action", std::string());
        if (action == "pause")
          control.action = ReplayControl::Action::pause;
        else if (action == "resume")
          control.action = ReplayControl::Action::resume;
        else if (action == "step")
          control.action = ReplayControl::Action::step;
        else if (action == "seek" && j.contains("time") && j["time"].is_number() &&
                 j["time"].get<double>() >= 0.0)
          control.action = ReplayControl::Action::seek, control.time_s = j["time"].get<double>();
        else {
          ++counters.malformed;
          return status_locked(
              c, 1, "tandem.replay: action pause|resume|step|seek (seek with time >= 0 s); ignored");
        }
        handler = replay_handler;
      } else {
        ++counters.unknown_ops;
        return status_locked(c, 1, "unsupported op '" + op + "' ignored");
      }
    }
    handler(control);  // outside the lock: the replay may write() from here
  }

  void shutdown() {
    net::post(ioc, [this] {
      beast::error_code ignored;
      acceptor.close(ignored);
      {
        std::lock_guard g(mutex);
        for (const auto& c : clients) beast::get_lowest_layer(c->ws).socket().close(ignored);
      }
      ioc.stop();
    });
    if (thread.joinable()) thread.join();
    std::lock_guard g(mutex);
    clients.clear();
  }
};

LiveServer::LiveServer(LiveServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& m = *impl_;
  beast::error_code ec;
  const net::ip::address address = net::ip::make_address(m.options.bind, ec);
  if (ec)
    throw ConfigError("command line", "--bind", m.options.bind,
                      "an IP address to listen on (127.0.0.1, 0.0.0.0, ::1, ...)");
  if (m.options.port < 0 || m.options.port > 65535)
    throw ConfigError("command line", "--port", std::to_string(m.options.port),
                      "0 (any free port) to 65535");
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(m.options.port));
  m.acceptor.open(endpoint.protocol(), ec);
  if (!ec) m.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(endpoint, ec);
  if (!ec) m.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw ConfigError("command line", "--port",
                      fmt::format("{} on {}", m.options.port, m.options.bind),
                      "a port this process may listen on (" + ec.message() + ")");
  m.port = m.acceptor.local_endpoint().port();
  if (m.options.keep_tap_times) m.taps.reserve(1u << 20);
  m.accept();
  m.thread = std::thread([&m] { m.ioc.run(); });
}

LiveServer::~LiveServer() { impl_->shutdown(); }

int LiveServer::port() const { return impl_->port; }

std::string LiveServer::url() const {
  const bool v6 = impl_->options.bind.find(':') != std::string::npos;
  return fmt::format("http://{}{}{}:{}/", v6 ? "[" : "", impl_->options.bind, v6 ? "]" : "",
                     impl_->port);
}

void LiveServer::add_channel(const runtime::LogChannel& channel) {
  Impl& m = *impl_;
  std::lock_guard g(m.mutex);
  if (const auto it = m.channels.find(channel.id);
      it != m.channels.end() && it->second.topic == channel.topic &&
      it->second.schema == channel.schema && it->second.schema_name == channel.schema_name)
    return;  // the same channel again (a live run advertises its channels before it starts)
  m.channels[channel.id] = channel;
  const OutFrame f =
      text_frame({{"op", "advertise"}, {"channels", json::array({channel_json(channel)})}});
  for (const auto& c : m.clients) m.push_locked(c, f);
}

void LiveServer::write(const runtime::LogMessage& message) {
  Impl& m = *impl_;
  const std::uint64_t tap = steady_ns();
  std::lock_guard g(m.mutex);
  ++m.counters.messages_written;
  if (m.options.keep_tap_times)
    m.taps.push_back({message.channel, message.log_time_ns, wall_ns()});
  std::shared_ptr<const std::string> payload;  // one copy for every subscriber
  for (const auto& c : m.clients) {
    const auto it = c->by_channel.find(message.channel);
    if (it == c->by_channel.end()) continue;
    if (!payload) payload = std::make_shared<const std::string>(message.data);
    OutFrame f;
    f.binary = true;
    f.payload = payload;
    f.tap_ns = tap;
    f.header_size = 13;
    f.header[0] = 0x01;  // message data
    for (int i = 0; i < 4; ++i) f.header[1 + i] = static_cast<unsigned char>(it->second >> (8 * i));
    for (int i = 0; i < 8; ++i)
      f.header[5 + i] = static_cast<unsigned char>(message.log_time_ns >> (8 * i));
    m.push_locked(c, std::move(f));
  }
}

void LiveServer::on_replay_control(std::function<void(const ReplayControl&)> handler) {
  std::lock_guard g(impl_->mutex);
  impl_->replay_handler = std::move(handler);
}

std::size_t LiveServer::connected() const {
  std::lock_guard g(impl_->mutex);
  return impl_->clients.size();
}

std::size_t LiveServer::subscribed() const {
  std::lock_guard g(impl_->mutex);
  std::size_t n = 0;
  for (const auto& c : impl_->clients) n += c->subscriptions.empty() ? 0 : 1;
  return n;
}

LiveServerCounters LiveServer::counters() const {
  std::lock_guard g(impl_->mutex);
  return impl_->counters;
}

std::vector<LiveClientStats> LiveServer::clients() const {
  std::lock_guard g(impl_->mutex);
  return impl_->stats;
}

std::vector<TapTime> LiveServer::tap_times() const {
  std::lock_guard g(impl_->mutex);
  return impl_->taps;
}

std::string listening_line(const LiveServer& server, bool json_line, const std::string& what) {
  if (json_line) return json{{"port", server.port()}, {"url", server.url()}}.dump();
  return fmt::format("serving {} at {} (Ctrl-C to stop)", what, server.url());
}

std::string live_stats_json(const LiveServer& server) {
  const LiveServerCounters n = server.counters();
  json clients = json::array();
  for (const LiveClientStats& c : server.clients())
    clients.push_back({{"address", c.address},
                       {"sent", c.sent},
                       {"dropped", c.dropped},
                       {"max_queued_bytes", c.max_queued_bytes},
                       {"max_queued_frames", c.max_queued_frames}});
  return json{{"server",
               {{"clients_accepted", n.clients_accepted},
                {"malformed", n.malformed},
                {"unknown_ops", n.unknown_ops},
                {"unknown_channels", n.unknown_channels},
                {"unknown_subscriptions", n.unknown_subscriptions},
                {"binary_ignored", n.binary_ignored},
                {"oversized_closed", n.oversized_closed},
                {"http_requests", n.http_requests},
                {"http_not_found", n.http_not_found},
                {"messages_written", n.messages_written},
                {"frames_sent", n.frames_sent},
                {"frames_dropped", n.frames_dropped},
                {"clients", clients}}}}
      .dump();
}

}  // namespace tandem::app
