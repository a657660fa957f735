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

}  // namespace tandem::runtime
