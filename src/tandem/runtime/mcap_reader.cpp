#include "tandem/runtime/mcap_reader.hpp"

#include <algorithm>
#include <queue>
#include <stdexcept>
#include <system_error>

#include "tandem/runtime/crc32.hpp"
#include "tandem/runtime/mcap_records.hpp"

namespace tandem::runtime {

using mcap::ByteReader;
using mcap::Opcode;

namespace {

std::string opcode_name(Opcode op) { return "opcode 0x" + std::to_string(static_cast<int>(op)); }

}  // namespace

void McapReader::fail(const std::string& why) const {
  throw std::runtime_error("MCAP file " + path_.string() + ": " + why);
}

std::string McapReader::read_at(std::uint64_t offset, std::uint64_t length, const char* what) const {
  if (offset > size_ || length > size_ - offset)
    fail(std::string(what) + " at byte " + std::to_string(offset) + " (" + std::to_string(length) +
         " bytes) runs past the end of the file (" + std::to_string(size_) + " bytes): truncated or corrupt");
  std::string out(static_cast<std::size_t>(length), '\0');
  file_.clear();
  file_.seekg(static_cast<std::streamoff>(offset));
  file_.read(out.data(), static_cast<std::streamsize>(length));
  if (!file_) fail(std::string("reading ") + what + " at byte " + std::to_string(offset) + " failed");
  bytes_read_ += length;
  return out;
}

McapReader::McapReader(const std::filesystem::path& path) : path_(path) {
  std::error_code ec;
  size_ = std::filesystem::file_size(path_, ec);
  if (ec) fail("cannot read it (" + ec.message() + ")");
  file_.open(path_, std::ios::binary);
  if (!file_) fail("cannot open it");
  constexpr std::uint64_t kFooterAndMagic = mcap::kRecordPrefix + mcap::kFooterContent + mcap::kMagic.size();
  constexpr std::uint64_t kHeaderMin = mcap::kMagic.size() + mcap::kRecordPrefix + 4 + 4;
  if (size_ < kHeaderMin + kFooterAndMagic)
    fail("only " + std::to_string(size_) + " bytes, too short for an MCAP file: truncated or not MCAP");

  // Header.
  const std::string head = read_at(0, mcap::kMagic.size() + mcap::kRecordPrefix, "the header");
  if (std::string_view(head).substr(0, mcap::kMagic.size()) != mcap::kMagic)
    fail("does not start with the MCAP magic: not an MCAP file");
  ByteReader hp(std::string_view(head).substr(mcap::kMagic.size()), path_.string() + " header");
  if (static_cast<Opcode>(hp.u8()) != Opcode::header) fail("the first record is not a Header");
  const std::uint64_t header_length = hp.u64();
  const std::uint64_t header_end = mcap::kMagic.size() + mcap::kRecordPrefix + header_length;
  {
    const std::string content = read_at(mcap::kMagic.size() + mcap::kRecordPrefix, header_length, "the header");
    ByteReader h(content, path_.string() + " header");
    profile_ = h.string();
    library_ = h.string();
  }

  // Footer and the closing magic.
  const std::uint64_t footer_offset = size_ - kFooterAndMagic;
  const std::string tail = read_at(footer_offset, kFooterAndMagic, "the footer");
  if (std::string_view(tail).substr(kFooterAndMagic - mcap::kMagic.size()) != mcap::kMagic)
    fail("does not end with the MCAP magic: truncated (a run still writing, or cut) or corrupt");
  ByteReader fp(tail, path_.string() + " footer");
  if (static_cast<Opcode>(fp.u8()) != Opcode::footer || fp.u64() != mcap::kFooterContent)
    fail("no Footer record before the closing magic: corrupt");
  const std::uint64_t summary_start = fp.u64();
  const std::uint64_t summary_offset_start = fp.u64();
  const std::uint32_t summary_crc = fp.u32();
  if (summary_start == 0) fail("has no summary section (not indexed): cannot seek in it");
  constexpr std::uint64_t kDataEnd = mcap::kRecordPrefix + mcap::kDataEndContent;
  if (summary_start < header_end + kDataEnd || summary_start > footer_offset)
    fail("summary start " + std::to_string(summary_start) + " is outside the file's data: corrupt");
  if (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer_offset))
    fail("summary offset start " + std::to_string(summary_offset_start) + " is outside the summary: corrupt");
  data_end_ = summary_start - kDataEnd;

  // DataEnd, the summary and the summary offsets in one read; the CRC runs over the summary
  // through the footer's summary_offset_start field.
  const std::string summary = read_at(data_end_, footer_offset - data_end_, "the summary");
  if (summary_crc != 0) {
    Crc32 crc;
    crc.update(std::string_view(summary).substr(kDataEnd));
    crc.update(std::string_view(tail).substr(0, mcap::kRecordPrefix + 16));
    if (crc.value() != summary_crc) fail("summary CRC mismatch: corrupt");
  }
  ByteReader in(summary, path_.string() + " summary");
  const mcap::RecordView data_end = mcap::next_record(in);
  if (data_end.opcode != Opcode::data_end) fail("no DataEnd record before the summary: corrupt");

  struct SchemaRec {
    std::string name, encoding, data;
  };
  std::map<std::uint16_t, SchemaRec> schemas;
  struct ChannelRec {
    std::uint16_t id = 0, schema_id = 0;
    std::string topic, message_encoding;
  };
  std::vector<ChannelRec> channel_recs;
  while (in.remaining() > 0) {
    const mcap::RecordView rec = mcap::next_record(in);
    ByteReader r(rec.content, path_.string() + " summary " + opcode_name(rec.opcode) + " record");
    switch (rec.opcode) {
      case Opcode::schema: {
        const std::uint16_t id = r.u16();
        SchemaRec s;
        s.name = r.string();
        s.encoding = r.string();
        s.data = r.string();
        schemas[id] = std::move(s);
        break;
      }
      case Opcode::channel: {
        ChannelRec c;
        c.id = r.u16();
        c.schema_id = r.u16();
        c.topic = r.string();
        c.message_encoding = r.string();
        r.raw(r.u32());  // metadata map
        channel_recs.push_back(std::move(c));
        break;
      }
      case Opcode::statistics: {
        McapStatistics& s = statistics_;
        s.message_count = r.u64();
        s.schema_count = r.u16();
        s.channel_count = r.u32();
        s.attachment_count = r.u32();
        s.metadata_count = r.u32();
        s.chunk_count = r.u32();
        s.message_start_time = r.u64();
        s.message_end_time = r.u64();
        ByteReader m(r.raw(r.u32()), path_.string() + " statistics channel counts");
        while (m.remaining() > 0) {
          const std::uint16_t id = m.u16();
          s.channel_message_counts[id] = m.u64();
        }
        break;
      }
      case Opcode::chunk_index: {
        McapChunkInfo c;
        c.message_start_time = r.u64();
        c.message_end_time = r.u64();
        c.offset = r.u64();
        c.length = r.u64();
        r.raw(r.u32());  // message index offsets: the chunk's records are parsed whole
        r.u64();         // message index length
        c.compression = r.string();
        r.u64();  // compressed size
        c.uncompressed_size = r.u64();
        if (c.offset < header_end || c.offset > data_end_ || c.length > data_end_ - c.offset)
          fail("chunk index points to bytes " + std::to_string(c.offset) + "+" + std::to_string(c.length) +
               " outside the data section: corrupt");
        chunks_.push_back(std::move(c));
        break;
      }
      case Opcode::metadata_index: {
        MetadataIndex m;
        m.offset = r.u64();
        m.length = r.u64();
        m.name = r.string();
        metadata_.push_back(std::move(m));
        break;
      }
      case Opcode::summary_offset:
      case Opcode::attachment_index:
        break;
      case Opcode::header:
      case Opcode::footer:
      case Opcode::message:
      case Opcode::chunk:
      case Opcode::message_index:
      case Opcode::attachment:
      case Opcode::metadata:
      case Opcode::data_end:
        fail("a " + opcode_name(rec.opcode) + " record in the summary section: corrupt");
      default:
        break;  // records of later spec versions are skipped, as the spec asks
    }
  }
  for (const ChannelRec& c : channel_recs) {
    LogChannel ch;
    ch.id = c.id;
    ch.topic = c.topic;
    ch.message_encoding = c.message_encoding;
    if (c.schema_id != 0) {
      auto it = schemas.find(c.schema_id);
      if (it == schemas.end())
        fail("channel " + c.topic + " names schema " + std::to_string(c.schema_id) + ", which is not in the summary");
      ch.schema_name = it->second.name;
      ch.schema_encoding = it->second.encoding;
      ch.schema = it->second.data;
    } else {
      ch.schema_encoding.clear();
    }
    channels_.push_back(std::move(ch));
  }
  // Seek order: by start time (our chunks are already in it; another writer's may not be).
  std::stable_sort(chunks_.begin(), chunks_.end(), [](const McapChunkInfo& a, const McapChunkInfo& b) {
    return a.message_start_time < b.message_start_time;
  });
}

const LogChannel* McapReader::find_channel(const std::string& topic) const {
  for (const auto& c : channels_)
    if (c.topic == topic) return &c;
  return nullptr;
}

std::map<std::string, std::string> McapReader::metadata(const std::string& name) const {
  for (const auto& m : metadata_) {
    if (m.name != name) continue;
    if (m.offset > data_end_ || m.length > data_end_ - m.offset)
      fail("metadata index '" + name + "' points outside the data section: corrupt");
    const std::string bytes = read_at(m.offset, m.length, "a metadata record");
    ByteReader in(bytes, path_.string() + " metadata '" + name + "'");
    const mcap::RecordView rec = mcap::next_record(in);
    if (rec.opcode != Opcode::metadata) fail("metadata index '" + name + "' does not point to a Metadata record");
    ByteReader r(rec.content, path_.string() + " metadata '" + name + "'");
    if (r.string() != name) fail("metadata index '" + name + "' points to another Metadata record");
    ByteReader map(r.raw(r.u32()), path_.string() + " metadata '" + name + "' map");
    std::map<std::string, std::string> out;
    while (map.remaining() > 0) {
      std::string key = map.string();
      out[std::move(key)] = map.string();
    }
    return out;
  }
  fail("has no metadata record '" + name + "'");
}

std::vector<LogMessage> McapReader::chunk_messages(const McapChunkInfo& chunk, std::uint64_t start_ns,
                                                   std::uint64_t end_ns) const {
  const std::string bytes = read_at(chunk.offset, chunk.length, "a chunk");
  const std::string where = path_.string() + " chunk at byte " + std::to_string(chunk.offset);
  ByteReader in(bytes, where);
  const mcap::RecordView rec = mcap::next_record(in);
  if (rec.opcode != Opcode::chunk) fail("the chunk index points to a non-Chunk record at byte " + std::to_string(chunk.offset));
  ByteReader c(rec.content, where);
  c.u64();  // start time
  c.u64();  // end time
  const std::uint64_t uncompressed_size = c.u64();
  const std::uint32_t crc = c.u32();
  const std::string compression = c.string();
  if (!compression.empty())
    fail("chunk at byte " + std::to_string(chunk.offset) + " is compressed (" + compression + "), which this reader does not support");
  const std::string_view records = c.raw(c.u64());
  if (records.size() != uncompressed_size)
    fail("chunk at byte " + std::to_string(chunk.offset) + ": records length differs from its uncompressed size: corrupt");
  if (crc != 0 && crc32(records) != crc) fail("chunk at byte " + std::to_string(chunk.offset) + ": CRC mismatch: corrupt");
  std::vector<LogMessage> out;
  ByteReader r(records, where);
  while (r.remaining() > 0) {
    const mcap::RecordView m = mcap::next_record(r);
    if (m.opcode != Opcode::message) continue;  // Schema/Channel records in a chunk: the summary has them
    ByteReader f(m.content, where + " message");
    LogMessage msg;
    msg.channel = f.u16();
    f.u32();  // sequence
    msg.log_time_ns = f.u64();
    f.u64();  // publish time
    msg.data = std::string(f.raw(f.remaining()));
    if (msg.log_time_ns >= start_ns && msg.log_time_ns <= end_ns) out.push_back(std::move(msg));
  }
  return out;
}

void McapReader::read_messages(std::uint64_t start_ns, std::uint64_t end_ns,
                               const std::function<bool(const LogMessage&)>& visit) const {
  // A merge over the overlapping chunks in start-time order: a loaded message is handed out
  // once no chunk still to load can hold an earlier one.
  struct Pending {
    std::uint64_t time;
    std::uint64_t order;  // file order within the merge, for equal times
    LogMessage message;
  };
  auto later = [](const Pending& a, const Pending& b) { return a.time != b.time ? a.time > b.time : a.order > b.order; };
  std::priority_queue<Pending, std::vector<Pending>, decltype(later)> heap(later);
  std::uint64_t order = 0;
  // The chunks that overlap [start, end], by their first message's time (a file from another
  // writer may list them in any order): a message earlier than the next chunk's start is final.
  std::vector<const McapChunkInfo*> overlapping;
  for (const auto& c : chunks_)
    if (c.message_end_time >= start_ns && c.message_start_time <= end_ns) overlapping.push_back(&c);
  std::stable_sort(overlapping.begin(), overlapping.end(), [](const McapChunkInfo* a, const McapChunkInfo* b) {
    return a->message_start_time < b->message_start_time;
  });
  for (std::size_t i = 0; i <= overlapping.size(); ++i) {
    const bool last = i == overlapping.size();
    if (!last) {
      for (auto& m : chunk_messages(*overlapping[i], start_ns, end_ns)) {
        const std::uint64_t t = m.log_time_ns;
        heap.push({t, order++, std::move(m)});
      }
    }
    const std::uint64_t next_start = (i + 1 < overlapping.size()) ? overlapping[i + 1]->message_start_time : 0;
    while (!heap.empty() && (last || i + 1 == overlapping.size() || heap.top().time < next_start)) {
      if (!visit(heap.top().message)) return;
      heap.pop();
    }
  }
}

std::vector<LogMessage> McapReader::messages(std::uint64_t start_ns, std::uint64_t end_ns) const {
  std::vector<LogMessage> out;
  read_messages(start_ns, end_ns, [&](const LogMessage& m) {
    out.push_back(m);
    return true;
  });
  return out;
}

}  // namespace tandem::runtime
