#include "tandem/runtime/mcap_writer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "tandem/runtime/mcap_records.hpp"

namespace tandem::runtime {

using mcap::ByteWriter;
using mcap::Opcode;

McapWriter::McapWriter(const std::filesystem::path& path, Options options)
    : path_(path), options_(std::move(options)) {
  file_.open(path_, std::ios::binary | std::ios::trunc);
  if (!file_) fail("cannot create the file");
  std::string head(mcap::kMagic);
  ByteWriter w(head);
  const auto r = w.begin_record(Opcode::header);
  w.string("");  // profile: none of the well-known ones (ros1, ros2) fits JSON channels
  w.string(options_.library);
  w.end_record(r);
  emit(head);
}

McapWriter::~McapWriter() {
  if (!closed_) {
    try {
      close();
    } catch (...) {  // a destructor must not throw; close() reports errors to callers who call it
    }
  }
}

void McapWriter::fail(const std::string& why) const {
  throw std::runtime_error("MCAP file " + path_.string() + ": " + why);
}

void McapWriter::emit(const std::string& bytes) {
  file_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!file_) fail("write failed after " + std::to_string(offset_) + " bytes");
  (in_summary_ ? summary_crc_ : data_crc_).update(bytes);
  offset_ += bytes.size();
}

void McapWriter::add_channel(const LogChannel& channel) {
  if (closed_) fail("add_channel after close");
  if (channels_.count(channel.id) != 0)
    fail("channel id " + std::to_string(channel.id) + " (" + channel.topic + ") added twice");
  flush_chunk();  // Schema and Channel records stay outside chunks, before their messages
  std::string out;
  ByteWriter w(out);
  // Schema id 0 means "no schema" in MCAP, so ids start at 1.
  const std::string key = channel.schema_name + '\0' + channel.schema_encoding + '\0' + channel.schema;
  auto it = std::find(schema_keys_.begin(), schema_keys_.end(), key);
  std::uint16_t schema_id = 0;
  if (it != schema_keys_.end()) {
    schema_id = static_cast<std::uint16_t>(it - schema_keys_.begin() + 1);
  } else {
    if (schema_keys_.size() >= std::numeric_limits<std::uint16_t>::max()) fail("too many schemas");
    schema_keys_.push_back(key);
    schema_id = static_cast<std::uint16_t>(schema_keys_.size());
    std::string rec;
    ByteWriter s(rec);
    const auto r = s.begin_record(Opcode::schema);
    s.u16(schema_id);
    s.string(channel.schema_name);
    s.string(channel.schema_encoding);
    s.string(channel.schema);  // bytes with a uint32 length, the same layout as a string
    s.end_record(r);
    schema_records_ += rec;
    out += rec;
  }
  std::string rec;
  ByteWriter c(rec);
  const auto r = c.begin_record(Opcode::channel);
  c.u16(channel.id);
  c.u16(schema_id);
  c.string(channel.topic);
  c.string(channel.message_encoding);
  const auto m = c.begin_prefix32();  // metadata: none
  c.end_prefix32(m);
  c.end_record(r);
  channel_records_ += rec;
  out += rec;
  emit(out);
  channels_[channel.id].schema_id = schema_id;
}

void McapWriter::write(const LogMessage& message) {
  if (closed_) fail("write after close");
  auto it = channels_.find(message.channel);
  if (it == channels_.end()) fail("message on channel " + std::to_string(message.channel) + ", which was not added");
  Channel& ch = it->second;
  const std::uint64_t t = message.log_time_ns;
  if (chunk_.empty()) {
    chunk_start_ = t;
    chunk_end_ = t;
  }
  chunk_start_ = std::min(chunk_start_, t);
  chunk_end_ = std::max(chunk_end_, t);
  chunk_index_[message.channel].emplace_back(t, chunk_.size());
  ByteWriter w(chunk_);
  const auto r = w.begin_record(Opcode::message);
  w.u16(message.channel);
  w.u32(ch.next_sequence++);
  w.u64(t);  // log time
  w.u64(t);  // publish time: the same cell clock
  w.raw(message.data);
  w.end_record(r);
  if (message_count_ == 0) message_start_ = message_end_ = t;
  message_start_ = std::min(message_start_, t);
  message_end_ = std::max(message_end_, t);
  ++message_count_;
  ++ch.message_count;
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index;
  index.start_time = chunk_start_;
  index.end_time = chunk_end_;
  index.offset = offset_;
  index.uncompressed_size = chunk_.size();
  std::string rec;
  rec.reserve(chunk_.size() + 64);
  ByteWriter w(rec);
  const auto r = w.begin_record(Opcode::chunk);
  w.u64(chunk_start_);
  w.u64(chunk_end_);
  w.u64(chunk_.size());  // uncompressed size
  w.u32(crc32(chunk_));  // uncompressed CRC
  w.string("");          // compression: none
  w.u64(chunk_.size());
  w.raw(chunk_);
  w.end_record(r);
  index.length = rec.size();
  emit(rec);
  // One MessageIndex per channel with messages in this chunk, in channel-id order.
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    index.message_index_offsets[channel] = offset_;
    std::string mi;
    ByteWriter m(mi);
    const auto rr = m.begin_record(Opcode::message_index);
    m.u16(channel);
    const auto p = m.begin_prefix32();
    for (const auto& [t, at] : entries) {
      m.u64(t);
      m.u64(at);
    }
    m.end_prefix32(p);
    m.end_record(rr);
    emit(mi);
  }
  index.message_index_length = offset_ - index_start;
  chunks_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::add_metadata(const std::string& name, const std::map<std::string, std::string>& entries) {
  if (closed_) fail("add_metadata after close");
  flush_chunk();
  std::string rec;
  ByteWriter w(rec);
  const auto r = w.begin_record(Opcode::metadata);
  w.string(name);
  const auto p = w.begin_prefix32();
  for (const auto& [k, v] : entries) {
    w.string(k);
    w.string(v);
  }
  w.end_prefix32(p);
  w.end_record(r);
  metadata_.push_back({offset_, rec.size(), name});
  emit(rec);
}

void McapWriter::close() {
  if (closed_) return;
  flush_chunk();
  closed_ = true;
  {
    std::string rec;
    ByteWriter w(rec);
    const auto r = w.begin_record(Opcode::data_end);
    w.u32(data_crc_.value());  // everything before this record, the first magic included
    w.end_record(r);
    emit(rec);
  }
  const std::uint64_t summary_start = offset_;
  in_summary_ = true;
  struct Group {
    Opcode opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, const std::string& records) {
    if (records.empty()) return;
    groups.push_back({op, offset_, records.size()});
    emit(records);
  };
  group(Opcode::schema, schema_records_);
  group(Opcode::channel, channel_records_);
  {
    std::string rec;
    ByteWriter w(rec);
    const auto r = w.begin_record(Opcode::statistics);
    w.u64(message_count_);
    w.u16(static_cast<std::uint16_t>(schema_keys_.size()));
    w.u32(static_cast<std::uint32_t>(channels_.size()));
    w.u32(0);  // attachments
    w.u32(static_cast<std::uint32_t>(metadata_.size()));
    w.u32(static_cast<std::uint32_t>(chunks_.size()));
    w.u64(message_start_);
    w.u64(message_end_);
    const auto p = w.begin_prefix32();
    for (const auto& [id, ch] : channels_) {
      w.u16(id);
      w.u64(ch.message_count);
    }
    w.end_prefix32(p);
    w.end_record(r);
    group(Opcode::statistics, rec);
  }
  {
    std::string recs;
    ByteWriter w(recs);
    for (const auto& m : metadata_) {
      const auto r = w.begin_record(Opcode::metadata_index);
      w.u64(m.offset);
      w.u64(m.length);
      w.string(m.name);
      w.end_record(r);
    }
    group(Opcode::metadata_index, recs);
  }
  {
    std::string recs;
    ByteWriter w(recs);
    for (const auto& c : chunks_) {
      const auto r = w.begin_record(Opcode::chunk_index);
      w.u64(c.start_time);
      w.u64(c.end_time);
      w.u64(c.offset);
      w.u64(c.length);
      const auto p = w.begin_prefix32();
      for (const auto& [id, at] : c.message_index_offsets) {
        w.u16(id);
        w.u64(at);
      }
      w.end_prefix32(p);
      w.u64(c.message_index_length);
      w.string("");              // compression
      w.u64(c.uncompressed_size);  // compressed size: the same, uncompressed
      w.u64(c.uncompressed_size);
      w.end_record(r);
    }
    group(Opcode::chunk_index, recs);
  }
  const std::uint64_t summary_offset_start = offset_;
  {
    std::string recs;
    ByteWriter w(recs);
    for (const auto& g : groups) {
      const auto r = w.begin_record(Opcode::summary_offset);
      w.u8(static_cast<std::uint8_t>(g.opcode));
      w.u64(g.start);
      w.u64(g.length);
      w.end_record(r);
    }
    emit(recs);
  }
  {
    // The summary CRC covers the footer up to and including summary_offset_start.
    std::string rec;
    ByteWriter w(rec);
    w.u8(static_cast<std::uint8_t>(Opcode::footer));
    w.u64(mcap::kFooterContent);
    w.u64(summary_start);
    w.u64(summary_offset_start);
    emit(rec);
    rec.clear();
    w.u32(summary_crc_.value());
    rec += mcap::kMagic;
    emit(rec);
  }
  file_.close();
  if (!file_) fail("closing the file failed");
}

}  // namespace tandem::runtime
