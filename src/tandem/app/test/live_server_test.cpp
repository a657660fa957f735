#include "tandem/app/live_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tandem/core/config.hpp"

namespace tandem::app {
namespace {

/// A minimal WebSocket client on a plain socket, so a test can stop reading on purpose.
class RawClient {
 public:
  explicit RawClient(int port) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    timeval tv{5, 0};  // no test hangs on a read
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    ok_ = connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawClient() { close(fd_); }
  bool ok() const { return ok_; }

  /// The upgrade request; returns the response head.
  std::string handshake(const std::string& protocol = "foxglove.websocket.v1") {
    const std::string req =
        "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
        "Sec-WebSocket-Protocol: " +
        protocol + "\r\n\r\n";
    send_all(req);
    std::string head;
    char c;
    while (head.find("\r\n\r\n") == std::string::npos && recv(fd_, &c, 1, 0) == 1) head += c;
    return head;
  }
  /// A masked text frame (clients must mask).
  void send_text(const std::string& s) {
    std::string f;
    f += static_cast<char>(0x81);
    if (s.size() < 126) {
      f += static_cast<char>(0x80 | s.size());
    } else if (s.size() < 65536) {
      f += static_cast<char>(0x80 | 126);
      for (int k = 1; k >= 0; --k) f += static_cast<char>((s.size() >> (8 * k)) & 0xff);
    } else {
      f += static_cast<char>(0x80 | 127);
      for (int k = 7; k >= 0; --k) f += static_cast<char>((s.size() >> (8 * k)) & 0xff);
    }
    const char mask[4] = {1, 2, 3, 4};
    f.append(mask, 4);
    for (std::size_t i = 0; i < s.size(); ++i) f += static_cast<char>(s[i] ^ mask[i % 4]);
    send_all(f);
  }
  struct Frame {
    int opcode = -1;
    std::string payload;
  };
  /// The next message from the server (unmasked; fragments joined), opcode -1 on error or
  /// timeout.
  Frame read_frame() {
    Frame f;
    for (bool first = true;; first = false) {
      unsigned char h[2];
      if (!read_exact(h, 2)) return {};
      std::uint64_t n = h[1] & 0x7f;
      if (n == 126) {
        unsigned char e[2];
        if (!read_exact(e, 2)) return {};
        n = (std::uint64_t{e[0]} << 8) | e[1];
      } else if (n == 127) {
        unsigned char e[8];
        if (!read_exact(e, 8)) return {};
        n = 0;
        for (unsigned char b : e) n = (n << 8) | b;
      }
      if (first) f.opcode = h[0] & 0x0f;
      const std::size_t at = f.payload.size();
      f.payload.resize(at + n);
      if (n > 0 && !read_exact(reinterpret_cast<unsigned char*>(f.payload.data() + at), n)) return {};
      if (h[0] & 0x80) return f;  // FIN
    }
  }

 private:
  void send_all(const std::string& s) {
    std::size_t off = 0;
    while (off < s.size()) {
      const ssize_t k = ::send(fd_, s.data() + off, s.size() - off, MSG_NOSIGNAL);
      if (k <= 0) return;
      off += static_cast<std::size_t>(k);
    }
  }
  bool read_exact(unsigned char* p, std::uint64_t n) {
    std::uint64_t got = 0;
    while (got < n) {
      const ssize_t k = recv(fd_, p + got, n - got, 0);
      if (k <= 0) return false;
      got += static_cast<std::uint64_t>(k);
    }
    return true;
  }
  int fd_ = -1;
  bool ok_ = false;
};

template <class F>
bool wait_for(F f) {
  for (int i = 0; i < 500; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

runtime::LogChannel channel(std::uint16_t id, const std::string& topic) {
  runtime::LogChannel c;
  c.id = id;
  c.topic = topic;
  c.schema_name = "tandem.Test";
  c.schema = R"({"type":"object"})";
  return c;
}

std::uint64_t log_time_of(const std::string& payload) {
  std::uint64_t t = 0;
  for (int i = 0; i < 8; ++i)
    t |= std::uint64_t{static_cast<unsigned char>(payload[5 + static_cast<std::size_t>(i)])}
         << (8 * i);
  return t;
}

TEST(LiveServer, GreetsSubscribesAndSendsMessageData) {
  LiveServer server({});
  server.add_channel(channel(3, "/plot/safety"));
  RawClient c(server.port());
  ASSERT_TRUE(c.ok());
  EXPECT_NE(c.handshake().find("Sec-WebSocket-Protocol: foxglove.websocket.v1"), std::string::npos);
  const nlohmann::json info = nlohmann::json::parse(c.read_frame().payload);
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_TRUE(info["capabilities"].is_array());
  const nlohmann::json adv = nlohmann::json::parse(c.read_frame().payload);
  ASSERT_EQ(adv["op"], "advertise");
  EXPECT_EQ(adv["channels"][0]["id"], 3);
  EXPECT_EQ(adv["channels"][0]["encoding"], "json");
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "jsonschema");
  c.send_text(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":3}]})");
  ASSERT_TRUE(wait_for([&] { return server.subscribed() == 1; }));
  server.write({3, 123456789012ull, R"({"t":1})"});
  const RawClient::Frame f = c.read_frame();
  ASSERT_EQ(f.opcode, 2);  // binary
  ASSERT_EQ(f.payload.size(), 13u + 7u);
  EXPECT_EQ(f.payload[0], 1);
  EXPECT_EQ(f.payload[1], 7);  // subscription id, u32 LE
  EXPECT_EQ(log_time_of(f.payload), 123456789012ull);
  EXPECT_EQ(f.payload.substr(13), R"({"t":1})");
}

TEST(LiveServer, RefusesAClientWithoutTheSubprotocol) {
  LiveServer server({});
  RawClient c(server.port());
  EXPECT_NE(c.handshake("other.v1").find("400"), std::string::npos);
  EXPECT_EQ(server.counters().clients_accepted, 0u);
}

TEST(LiveServer, AStalledClientDropsFramesWithinItsBoundAndTheOthersGetEverything) {
  LiveServerOptions o;
  o.client_queue_bytes = 1u << 20;  // 1 MB per client
  LiveServer server(o);
  server.add_channel(channel(1, "/scene"));
  RawClient stalled(server.port()), reader(server.port());
  for (RawClient* c : {&stalled, &reader}) {
    ASSERT_TRUE(c->ok());
    c->handshake();
    c->read_frame();  // serverInfo
    c->read_frame();  // advertise
    c->send_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":1}]})");
  }
  ASSERT_TRUE(wait_for([&] { return server.subscribed() == 2; }));
  // 200 MB for each client: far past the socket buffers. The stalled client never reads; the
  // reader reads on its own thread. Every write() returns (else this test would hang).
  const std::string payload(50'000, 'x');
  constexpr std::uint64_t kMessages = 4000;
  std::uint64_t last_seen = 0, received = 0;
  std::thread read_thread([&] {
    while (last_seen != kMessages) {
      const RawClient::Frame f = reader.read_frame();
      if (f.opcode != 2) return;
      last_seen = log_time_of(f.payload);
      ++received;
    }
  });
  for (std::uint64_t i = 1; i <= kMessages; ++i) {
    server.write({1, i, payload});
    if (i % 100 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // a 1 kHz-ish feed
  }
  read_thread.join();
  EXPECT_EQ(last_seen, kMessages);  // the reader saw the last message
  const std::vector<LiveClientStats> st = server.clients();
  ASSERT_EQ(st.size(), 2u);
  const LiveClientStats& s = st[0];  // the stalled one connected first
  EXPECT_GT(s.dropped, 0u);
  EXPECT_LE(s.max_queued_bytes, o.client_queue_bytes);
  EXPECT_LT(s.sent, kMessages);
  EXPECT_EQ(server.counters().messages_written, kMessages);
  EXPECT_EQ(received + st[1].dropped, kMessages);  // what the reader missed was counted
}

TEST(LiveServer, IgnoresAndCountsBadMessagesAndClosesOnlyAnOversizedClient) {
  LiveServer server({});
  server.add_channel(channel(1, "/events"));
  RawClient bad(server.port()), good(server.port());
  for (RawClient* c : {&bad, &good}) {
    c->handshake();
    c->read_frame();
    c->read_frame();
  }
  good.send_text("not json");
  good.send_text(R"({"op":"frobnicate"})");
  good.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})");
  good.send_text(R"({"op":"unsubscribe","subscriptionIds":[5]})");
  for (int i = 0; i < 4; ++i) EXPECT_EQ(nlohmann::json::parse(good.read_frame().payload)["op"], "status");
  const LiveServerCounters n = server.counters();
  EXPECT_EQ(n.malformed, 1u);
  EXPECT_EQ(n.unknown_ops, 1u);
  EXPECT_EQ(n.unknown_channels, 1u);
  EXPECT_EQ(n.unknown_subscriptions, 1u);
  // Over 1 MB: that client is closed (close frame 1009), the other one stays.
  bad.send_text(std::string((1u << 20) + 10, 'a'));
  const RawClient::Frame closing = bad.read_frame();  // the close frame, or a reset
  EXPECT_TRUE(closing.opcode == 8 || closing.opcode == -1) << closing.opcode;
  ASSERT_TRUE(wait_for([&] { return server.connected() == 1; }));
  EXPECT_EQ(server.counters().oversized_closed, 1u);
  good.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  ASSERT_TRUE(wait_for([&] { return server.subscribed() == 1; }));
  server.write({1, 42, "{}"});
  EXPECT_EQ(log_time_of(good.read_frame().payload), 42u);
}

TEST(LiveServer, ABadBindIsAConfigError) {
  LiveServerOptions o;
  o.bind = "not-an-address";
  EXPECT_THROW(LiveServer{o}, ConfigError);
}

}  // namespace
}  // namespace tandem::app
