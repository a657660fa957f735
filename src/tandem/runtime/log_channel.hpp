#pragma once
/// A channel of a run's log and its messages, as MCAP (run.mcap) and the Foxglove WebSocket
/// protocol both carry them: a topic, a schema (name, encoding, text), a message encoding, and
/// messages that are byte strings stamped with the cell clock. The MCAP writer/reader and the
/// live server share these, so a replay streams exactly what a run logged.

#include <cstdint>
#include <string>

namespace tandem::runtime {

struct LogChannel {
  std::uint16_t id = 0;              ///< unique within a log (MCAP channel id)
  std::string topic;                 ///< e.g. "/scene", "/plot/clearance"
  std::string schema_name;           ///< e.g. "foxglove.SceneUpdate"
  std::string schema_encoding = "jsonschema";
  std::string schema;                ///< the schema text (a JSON Schema for JSON messages)
  std::string message_encoding = "json";
};

struct LogMessage {
  std::uint16_t channel = 0;         ///< LogChannel::id
  std::uint64_t log_time_ns = 0;     ///< cell time since the run's start, ns
  std::string data;                  ///< the encoded message (UTF-8 JSON for "json")
};

/// Where a run's channels go: the MCAP writer (run.mcap), the live server, or both (a tee).
/// Not real-time: called from the writer side (after the run, or a non-RT thread fed by the
/// recorder tap). A live sink must not block its caller (a slow client drops messages).
class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void add_channel(const LogChannel& channel) = 0;  ///< before its first message
  virtual void write(const LogMessage& message) = 0;
};

}  // namespace tandem::runtime
