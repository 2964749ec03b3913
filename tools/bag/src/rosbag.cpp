// SPDX-License-Identifier: MIT
// ROS bag 2.0 reader (format: http://wiki.ros.org/Bags/Format/2.0; summary in docs/recordings.md).
//
// A bag is the magic line followed by records. A record is
//   u32 header_len, header (fields: u32 field_len, "name=value"), u32 data_len, data
// and its header's `op` field says what it is. Chunks (op 0x05) hold connection (0x07) and message
// (0x02) records, possibly bz2-compressed; after each chunk come its index records (0x04); an
// indexed (cleanly closed) bag ends with a summary: connection records and chunk infos (0x06),
// starting at the bag header's index_pos. We read everything front to back and cross-check the
// summary against what we read, so a damaged file is an error, never a silent partial read.
#include "pks_tools/rosbag.hpp"

#include <bzlib.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>

namespace pks_tools {
namespace rosbag {

namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicLen = sizeof(kMagic) - 1;

constexpr std::uint8_t kOpMessageData = 0x02;
constexpr std::uint8_t kOpBagHeader = 0x03;
constexpr std::uint8_t kOpIndexData = 0x04;
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpChunkInfo = 0x06;
constexpr std::uint8_t kOpConnection = 0x07;

// A bogus `size` field must not make us allocate gigabytes before bz2 proves it wrong; rosbag's
// default chunk is 768 KiB, so this leaves room for any real bag.
constexpr std::uint64_t kMaxChunkSize = 1ull << 30;

std::uint32_t load_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

std::uint64_t load_u64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(load_u32(p)) |
         (static_cast<std::uint64_t>(load_u32(p + 4)) << 32);
}

std::uint64_t time_key(const Time& t) {
  return (static_cast<std::uint64_t>(t.sec) << 32) | t.nsec;
}

std::string op_name(std::uint8_t op) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", static_cast<unsigned>(op));
  return buf;
}

// A byte buffer the records are parsed from: the file itself, or a chunk's data.
struct Buffer {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::uint64_t file_base = 0;  // file offset of data[0] when the bytes are stored as-is
  bool in_chunk = false;        // data is a chunk's content; chunk_pos says which chunk
  bool decompressed = false;    // ... and it is that chunk's bz2 output, not file bytes
  std::uint64_t chunk_pos = 0;
};

struct Field {
  std::string name;
  const std::uint8_t* value = nullptr;
  std::size_t size = 0;
  std::size_t offset = 0;  // of the field's value within the buffer
};

struct Record {
  std::size_t pos = 0;  // within the buffer
  std::uint8_t op = 0;
  std::vector<Field> fields;
  const std::uint8_t* data = nullptr;
  std::size_t data_size = 0;
  std::size_t data_pos = 0;
  std::size_t end = 0;
};

struct ChunkSummary {
  std::uint64_t pos = 0;
  std::map<std::uint32_t, std::uint32_t> counts;  // messages per connection
  std::uint64_t first = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t last = 0;
  // offset_in_chunk -> (conn, time key) of each message, for the index records' entries.
  std::map<std::uint64_t, std::pair<std::uint32_t, std::uint64_t>> at;
  std::set<std::uint32_t> indexed;  // connections whose index record we have seen
};

}  // namespace

std::string Time::to_string() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%" PRIu32 ".%09" PRIu32, sec, nsec);
  return buf;
}

class Reader {
 public:
  Reader(std::vector<std::uint8_t> bytes, const std::string& name) : bytes_(std::move(bytes)) {
    bag_.name_ = name;
  }

  Bag run() {
    bag_.stats_.file_size = bytes_.size();
    Buffer file;
    file.data = bytes_.data();
    file.size = bytes_.size();
    if (bytes_.size() < kMagicLen || std::memcmp(bytes_.data(), kMagic, kMagicLen) != 0) {
      fail(file, 0, "bad magic: not a ROS bag version 2.0 file (expected \"#ROSBAG V2.0\\n\")");
    }
    std::size_t pos = kMagicLen;
    if (pos == file.size) fail(file, pos, "truncated record: no bag header after the magic");
    const Record header = read_record(file, pos);
    if (header.op != kOpBagHeader) {
      fail(file, pos, "the first record is op " + op_name(header.op) + ", not a bag header (0x03)");
    }
    Stats& st = bag_.stats_;
    st.index_pos = u64(file, header, "index_pos");
    st.conn_count = u32(file, header, "conn_count");
    st.chunk_count = u32(file, header, "chunk_count");
    const bool indexed = st.index_pos != 0;
    if (indexed && st.index_pos > file.size) {
      fail(file, header.pos, "index_pos " + std::to_string(st.index_pos) +
                                 " lies beyond the end of the file (truncated?)");
    }
    pos = header.end;
    bool in_summary = false;
    std::set<std::uint32_t> summary_conns;
    // bound: each pass consumes one record of at least 8 bytes, so at most file_size / 8 passes.
    while (pos < file.size) {
      if (indexed && !in_summary) {
        if (pos == st.index_pos) {
          in_summary = true;
          check_last_chunk_indexed(file, pos);
        } else if (pos > st.index_pos) {
          fail(file, pos, "index_pos " + std::to_string(st.index_pos) +
                              " is not at a record boundary");
        }
      }
      const Record r = read_record(file, pos);
      switch (r.op) {
        case kOpChunk:
          if (in_summary) fail(file, pos, "chunk record after index_pos (in the summary)");
          read_chunk(file, r);
          break;
        case kOpIndexData:
          if (in_summary) fail(file, pos, "index data record after index_pos (in the summary)");
          read_index(file, r);
          break;
        case kOpConnection: {
          const std::uint32_t id = read_connection(file, r);
          if (!in_summary && indexed) {
            fail(file, pos, "connection record outside chunks before index_pos");
          }
          if (!summary_conns.insert(id).second) {
            fail(file, pos, "connection " + std::to_string(id) + " listed twice in the summary");
          }
          break;
        }
        case kOpChunkInfo:
          if (indexed && !in_summary) fail(file, pos, "chunk info record before index_pos");
          read_chunk_info(file, r);
          break;
        case kOpBagHeader:
          fail(file, pos, "a second bag header record");
          break;
        default:
          fail(file, pos, "unknown record op " + op_name(r.op));
      }
      pos = r.end;
    }
    if (indexed) {
      if (!in_summary) {
        fail(file, pos, "file ends before index_pos " + std::to_string(st.index_pos) +
                            " (truncated?)");
      }
      if (st.chunks != st.chunk_count) {
        fail(file, header.pos, "bag header says " + std::to_string(st.chunk_count) +
                                   " chunks, the file has " + std::to_string(st.chunks));
      }
      if (summary_conns.size() != st.conn_count || bag_.connections_.size() != st.conn_count) {
        fail(file, header.pos, "bag header says " + std::to_string(st.conn_count) +
                                   " connections; the summary lists " +
                                   std::to_string(summary_conns.size()) + " and the chunks use " +
                                   std::to_string(bag_.connections_.size()) + " (truncated?)");
      }
      if (st.chunk_info_records != st.chunks) {
        fail(file, pos, std::to_string(st.chunk_info_records) + " chunk info records for " +
                            std::to_string(st.chunks) + " chunks (truncated?)");
      }
      if (index_entries_ != st.messages) {
        fail(file, pos, "index records list " + std::to_string(index_entries_) +
                            " messages, the chunks hold " + std::to_string(st.messages));
      }
    }
    for (Message& m : bag_.messages_) {  // bound: one pass over the messages
      m.connection = &bag_.connections_.at(m.conn);
    }
    return std::move(bag_);
  }

 private:
  [[noreturn]] void fail(const Buffer& b, std::uint64_t off, const std::string& what) const {
    std::ostringstream s;
    s << bag_.name_ << ": byte ";
    if (b.decompressed) {
      s << b.chunk_pos << " (bz2 chunk; offset " << off << " in its decompressed data)";
    } else if (b.in_chunk) {
      s << (b.file_base + off) << " (in the chunk at byte " << b.chunk_pos << ")";
    } else {
      s << (b.file_base + off);
    }
    s << ": " << what;
    throw std::runtime_error(s.str());
  }

  // Header fields: a sequence of (u32 length, "name=value") filling [begin, begin + len).
  std::vector<Field> read_fields(const Buffer& b, std::size_t begin, std::size_t len) const {
    std::vector<Field> fields;
    std::size_t i = 0;
    // bound: each pass consumes at least the 4-byte length, so at most len / 4 passes.
    while (i < len) {
      if (len - i < 4) {
        fail(b, begin + i, "header field overrun: " + std::to_string(len - i) +
                               " bytes left in the header, a field length needs 4");
      }
      const std::uint32_t flen = load_u32(b.data + begin + i);
      if (flen > len - i - 4) {
        fail(b, begin + i, "header field overrun: field of " + std::to_string(flen) +
                               " bytes, only " + std::to_string(len - i - 4) +
                               " left in the header");
      }
      const std::uint8_t* f = b.data + begin + i + 4;
      const void* eq = std::memchr(f, '=', flen);
      if (eq == nullptr) fail(b, begin + i, "header field without '='");
      const std::size_t nlen = static_cast<std::size_t>(static_cast<const std::uint8_t*>(eq) - f);
      if (nlen == 0) fail(b, begin + i, "header field with an empty name");
      Field fd;
      fd.name.assign(reinterpret_cast<const char*>(f), nlen);
      fd.value = f + nlen + 1;
      fd.size = flen - nlen - 1;
      fd.offset = begin + i + 4 + nlen + 1;
      for (const Field& other : fields) {  // bound: the fields so far (a handful)
        if (other.name == fd.name) fail(b, begin + i, "header field '" + fd.name + "' repeated");
      }
      fields.push_back(std::move(fd));
      i += 4 + static_cast<std::size_t>(flen);
    }
    return fields;
  }

  Record read_record(const Buffer& b, std::size_t pos) const {
    Record r;
    r.pos = pos;
    const std::size_t left = b.size - pos;
    if (left < 4) {
      fail(b, pos, "truncated record: " + std::to_string(left) +
                       " bytes left, the header length needs 4");
    }
    const std::uint32_t hlen = load_u32(b.data + pos);
    if (hlen > left - 4) {
      fail(b, pos, "truncated record: header of " + std::to_string(hlen) + " bytes, only " +
                       std::to_string(left - 4) + " left");
    }
    r.fields = read_fields(b, pos + 4, hlen);
    const std::size_t dpos = pos + 4 + hlen;
    if (b.size - dpos < 4) {
      fail(b, dpos, "truncated record: " + std::to_string(b.size - dpos) +
                        " bytes left, the data length needs 4");
    }
    const std::uint32_t dlen = load_u32(b.data + dpos);
    if (dlen > b.size - dpos - 4) {
      fail(b, dpos, "truncated record: data of " + std::to_string(dlen) + " bytes, only " +
                        std::to_string(b.size - dpos - 4) + " left");
    }
    r.data_pos = dpos + 4;
    r.data = b.data + r.data_pos;
    r.data_size = dlen;
    r.end = r.data_pos + dlen;
    const Field* op = find(r.fields, "op");
    if (op == nullptr) fail(b, pos, "record header without an 'op' field");
    if (op->size != 1) fail(b, op->offset, "'op' field of " + std::to_string(op->size) + " bytes");
    r.op = op->value[0];
    return r;
  }

  static const Field* find(const std::vector<Field>& fields, const char* name) {
    for (const Field& f : fields) {  // bound: the record's fields (a handful)
      if (f.name == name) return &f;
    }
    return nullptr;
  }

  const Field& need(const Buffer& b, const std::vector<Field>& fields, std::size_t pos,
                    const char* name, std::size_t size, const char* kind) const {
    const Field* f = find(fields, name);
    if (f == nullptr) fail(b, pos, std::string(kind) + " without a '" + name + "' field");
    if (size != 0 && f->size != size) {
      fail(b, f->offset, std::string("'") + name + "' field of " + std::to_string(f->size) +
                             " bytes, expected " + std::to_string(size));
    }
    return *f;
  }

  std::uint32_t u32(const Buffer& b, const Record& r, const char* name) const {
    return load_u32(need(b, r.fields, r.pos, name, 4, kind(r.op)).value);
  }
  std::uint64_t u64(const Buffer& b, const Record& r, const char* name) const {
    return load_u64(need(b, r.fields, r.pos, name, 8, kind(r.op)).value);
  }
  Time time(const Buffer& b, const Record& r, const char* name) const {
    const std::uint8_t* v = need(b, r.fields, r.pos, name, 8, kind(r.op)).value;
    Time t;
    t.sec = load_u32(v);
    t.nsec = load_u32(v + 4);
    if (t.nsec >= 1000000000u) {
      fail(b, r.pos, std::string("'") + name + "' has nsec " + std::to_string(t.nsec) +
                         " (not below 1e9)");
    }
    return t;
  }
  std::string str(const Buffer& b, const std::vector<Field>& fields, std::size_t pos,
                  const char* name, const char* what) const {
    const Field& f = need(b, fields, pos, name, 0, what);
    return std::string(reinterpret_cast<const char*>(f.value), f.size);
  }

  static const char* kind(std::uint8_t op) {
    switch (op) {
      case kOpMessageData: return "message data record";
      case kOpBagHeader: return "bag header record";
      case kOpIndexData: return "index data record";
      case kOpChunk: return "chunk record";
      case kOpChunkInfo: return "chunk info record";
      case kOpConnection: return "connection record";
      default: return "record";
    }
  }

  std::uint32_t read_connection(const Buffer& b, const Record& r) {
    ++bag_.stats_.connection_records;
    Connection c;
    c.id = u32(b, r, "conn");
    c.topic = str(b, r.fields, r.pos, "topic", kind(r.op));
    // The data is a connection header: the same field encoding as a record header.
    const std::vector<Field> h = read_fields(b, r.data_pos, r.data_size);
    const char* what = "connection header";
    c.type = str(b, h, r.data_pos, "type", what);
    c.md5sum = str(b, h, r.data_pos, "md5sum", what);
    c.message_definition = str(b, h, r.data_pos, "message_definition", what);
    if (const Field* f = find(h, "callerid")) {
      c.callerid.assign(reinterpret_cast<const char*>(f->value), f->size);
    }
    auto it = bag_.connections_.find(c.id);
    if (it == bag_.connections_.end()) {
      bag_.connections_.emplace(c.id, std::move(c));
    } else if (it->second.topic != c.topic || it->second.type != c.type ||
               it->second.md5sum != c.md5sum) {
      fail(b, r.pos, "connection " + std::to_string(c.id) + " redefined with another topic/type");
    }
    return c.id;
  }

  std::vector<std::uint8_t> bz2_decompress(const Buffer& file, const Record& r,
                                           std::uint64_t size) const {
    bz_stream s;
    std::memset(&s, 0, sizeof s);
    if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) fail(file, r.pos, "bz2 failure: cannot init");
    struct End {
      bz_stream* s;
      ~End() { BZ2_bzDecompressEnd(s); }
    } end{&s};
    // Grow the output as it comes, so a wrong `size` cannot force a huge allocation; one byte of
    // slack beyond `size` detects a stream that decompresses to more than it claims.
    std::vector<std::uint8_t> out(static_cast<std::size_t>(
        std::min<std::uint64_t>(size + 1, 64 * static_cast<std::uint64_t>(r.data_size) + 4096)));
    s.next_in = const_cast<char*>(reinterpret_cast<const char*>(r.data));
    s.avail_in = static_cast<unsigned>(r.data_size);
    std::size_t produced = 0;
    // bound: every pass either ends the stream, fails, or is followed by a doubling of the
    // output buffer, which is capped at size + 1 <= kMaxChunkSize + 1 bytes (~30 doublings);
    // a pass that neither consumes input nor produces output fails.
    for (;;) {
      s.next_out = reinterpret_cast<char*>(out.data() + produced);
      s.avail_out = static_cast<unsigned>(out.size() - produced);
      const unsigned in_before = s.avail_in;
      const unsigned out_before = s.avail_out;
      const int rc = BZ2_bzDecompress(&s);
      produced = out.size() - s.avail_out;
      if (rc == BZ_STREAM_END) break;
      if (rc != BZ_OK) {
        const char* why = rc == BZ_DATA_ERROR_MAGIC ? "not bz2 data (bad stream magic)"
                          : rc == BZ_DATA_ERROR     ? "corrupt bz2 data (integrity check failed)"
                          : rc == BZ_MEM_ERROR      ? "out of memory"
                                                    : "decompression error";
        fail(file, r.data_pos, std::string("bz2 failure: ") + why + " (code " +
                                   std::to_string(rc) + ")");
      }
      if (produced > size) {
        fail(file, r.data_pos, "bz2 failure: decompresses to more than the chunk's size field (" +
                                   std::to_string(size) + " bytes)");
      }
      if (s.avail_in == 0 && s.avail_out != 0) {
        fail(file, r.data_pos, "bz2 failure: the compressed stream ends early (truncated)");
      }
      if (s.avail_out == 0) {
        out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(size + 1, 2 * out.size())));
      } else if (s.avail_in == in_before && s.avail_out == out_before) {
        fail(file, r.data_pos, "bz2 failure: no progress");
      }
    }
    if (s.avail_in != 0) {
      fail(file, r.data_pos, "bz2 failure: " + std::to_string(s.avail_in) +
                                 " bytes after the end of the bz2 stream");
    }
    if (produced != size) {
      fail(file, r.data_pos, "bz2 failure: decompressed to " + std::to_string(produced) +
                                 " bytes, the chunk's size field says " + std::to_string(size));
    }
    out.resize(produced);
    return out;
  }

  void read_chunk(const Buffer& file, const Record& r) {
    check_last_chunk_indexed(file, r.pos);
    Stats& st = bag_.stats_;
    const Field& cf = need(file, r.fields, r.pos, "compression", 0, kind(r.op));
    const std::string compression(reinterpret_cast<const char*>(cf.value), cf.size);
    const std::uint32_t size = u32(file, r, "size");
    Buffer inner;
    inner.in_chunk = true;
    inner.chunk_pos = file.file_base + r.pos;
    std::vector<std::uint8_t> storage;
    if (compression == "none") {
      if (size != r.data_size) {
        fail(file, r.pos, "uncompressed chunk of " + std::to_string(r.data_size) +
                              " bytes, its size field says " + std::to_string(size));
      }
      inner.data = r.data;
      inner.size = r.data_size;
      inner.file_base = file.file_base + r.data_pos;
      ++st.chunks_none;
    } else if (compression == "bz2") {
      if (size > kMaxChunkSize) {
        fail(file, r.pos, "chunk claims " + std::to_string(size) +
                              " bytes uncompressed; refusing more than 1 GiB");
      }
      storage = bz2_decompress(file, r, size);
      inner.data = storage.data();
      inner.size = storage.size();
      inner.decompressed = true;
      ++st.chunks_bz2;
    } else {
      fail(file, cf.offset, "unknown chunk compression '" + printable(compression) +
                                "' (this reader knows \"none\" and \"bz2\")");
    }
    ++st.chunks;
    st.chunk_bytes_compressed += r.data_size;
    st.chunk_bytes_uncompressed += inner.size;

    ChunkSummary cs;
    cs.pos = file.file_base + r.pos;
    std::size_t pos = 0;
    // bound: each pass consumes one record of at least 8 bytes.
    while (pos < inner.size) {
      const Record m = read_record(inner, pos);
      if (m.op == kOpConnection) {
        read_connection(inner, m);
      } else if (m.op == kOpMessageData) {
        Message msg;
        msg.conn = u32(inner, m, "conn");
        msg.time = time(inner, m, "time");
        if (bag_.connections_.find(msg.conn) == bag_.connections_.end()) {
          fail(inner, pos, "message on connection " + std::to_string(msg.conn) +
                               ", which no connection record defines before it");
        }
        msg.data.assign(m.data, m.data + m.data_size);
        msg.chunk_pos = cs.pos;
        msg.offset_in_chunk = pos;
        const std::uint64_t tk = time_key(msg.time);
        ++cs.counts[msg.conn];
        cs.first = std::min(cs.first, tk);
        cs.last = std::max(cs.last, tk);
        cs.at.emplace(pos, std::make_pair(msg.conn, tk));
        bag_.messages_.push_back(std::move(msg));
        ++st.messages;
      } else {
        fail(inner, pos, "record op " + op_name(m.op) +
                             " inside a chunk (only connection and message records belong there)");
      }
      pos = m.end;
    }
    chunk_by_pos_[cs.pos] = chunks_.size();
    chunks_.push_back(std::move(cs));
  }

  void read_index(const Buffer& file, const Record& r) {
    ++bag_.stats_.index_records;
    const std::uint32_t ver = u32(file, r, "ver");
    if (ver != 1) fail(file, r.pos, "index data version " + std::to_string(ver) + ", expected 1");
    const std::uint32_t conn = u32(file, r, "conn");
    const std::uint32_t count = u32(file, r, "count");
    if (r.data_size != 12ull * count) {
      fail(file, r.pos, "index data of " + std::to_string(r.data_size) + " bytes for " +
                            std::to_string(count) + " entries of 12 bytes");
    }
    if (chunks_.empty()) fail(file, r.pos, "index data record before any chunk");
    ChunkSummary& cs = chunks_.back();
    if (!cs.indexed.insert(conn).second) {
      fail(file, r.pos, "second index record for connection " + std::to_string(conn) +
                            " after one chunk");
    }
    const auto c = cs.counts.find(conn);
    const std::uint32_t expect = c == cs.counts.end() ? 0 : c->second;
    if (count != expect) {
      fail(file, r.pos, "index record lists " + std::to_string(count) +
                            " messages on connection " + std::to_string(conn) +
                            ", the chunk before it holds " + std::to_string(expect));
    }
    for (std::uint32_t i = 0; i < count; ++i) {  // bound: count, checked against the data size
      const std::uint8_t* e = r.data + 12ull * i;
      Time t;
      t.sec = load_u32(e);
      t.nsec = load_u32(e + 4);
      const std::uint32_t off = load_u32(e + 8);
      const auto m = cs.at.find(off);
      if (m == cs.at.end() || m->second.first != conn || m->second.second != time_key(t)) {
        fail(file, r.data_pos + 12ull * i,
             "index entry " + std::to_string(i) + " (offset " + std::to_string(off) +
                 ") does not match a message of connection " + std::to_string(conn) +
                 " at that time");
      }
    }
    index_entries_ += count;
  }

  void check_last_chunk_indexed(const Buffer& file, std::size_t pos) const {
    if (chunks_.empty() || bag_.stats_.index_pos == 0) return;
    const ChunkSummary& cs = chunks_.back();
    for (const auto& kv : cs.counts) {  // bound: the chunk's connections
      if (cs.indexed.count(kv.first) == 0) {
        fail(file, pos, "the chunk at byte " + std::to_string(cs.pos) +
                            " has no index record for connection " + std::to_string(kv.first));
      }
    }
  }

  void read_chunk_info(const Buffer& file, const Record& r) {
    ++bag_.stats_.chunk_info_records;
    const std::uint32_t ver = u32(file, r, "ver");
    if (ver != 1) fail(file, r.pos, "chunk info version " + std::to_string(ver) + ", expected 1");
    const std::uint64_t cpos = u64(file, r, "chunk_pos");
    const Time start = time(file, r, "start_time");
    const Time end = time(file, r, "end_time");
    const std::uint32_t count = u32(file, r, "count");
    if (r.data_size != 8ull * count) {
      fail(file, r.pos, "chunk info data of " + std::to_string(r.data_size) + " bytes for " +
                            std::to_string(count) + " entries of 8 bytes");
    }
    const auto it = chunk_by_pos_.find(cpos);
    if (it == chunk_by_pos_.end()) {
      fail(file, r.pos, "chunk info points at byte " + std::to_string(cpos) +
                            ", where no chunk record starts");
    }
    const ChunkSummary& cs = chunks_[it->second];
    if (count != cs.counts.size()) {
      fail(file, r.pos, "chunk info lists " + std::to_string(count) + " connections, the chunk has " +
                            std::to_string(cs.counts.size()));
    }
    for (std::uint32_t i = 0; i < count; ++i) {  // bound: count, checked against the data size
      const std::uint32_t conn = load_u32(r.data + 8ull * i);
      const std::uint32_t n = load_u32(r.data + 8ull * i + 4);
      const auto c = cs.counts.find(conn);
      if (c == cs.counts.end() || c->second != n) {
        fail(file, r.data_pos + 8ull * i,
             "chunk info says " + std::to_string(n) + " messages on connection " +
                 std::to_string(conn) + ", the chunk holds " +
                 std::to_string(c == cs.counts.end() ? 0u : c->second));
      }
    }
    if (!cs.counts.empty() && (time_key(start) != cs.first || time_key(end) != cs.last)) {
      fail(file, r.pos, "chunk info's start/end time do not match the chunk's messages");
    }
  }

  static std::string printable(const std::string& s) {
    std::string out;
    for (char ch : s) {  // bound: the string's length
      const unsigned char u = static_cast<unsigned char>(ch);
      if (u >= 0x20 && u < 0x7f && ch != '\\' && ch != '\'') {
        out += ch;
      } else {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(u));
        out += buf;
      }
    }
    return out;
  }

  std::vector<std::uint8_t> bytes_;
  Bag bag_;
  std::vector<ChunkSummary> chunks_;
  std::map<std::uint64_t, std::size_t> chunk_by_pos_;
  std::uint64_t index_entries_ = 0;
};

Bag Bag::parse(std::vector<std::uint8_t> bytes, const std::string& name) {
  Reader reader(std::move(bytes), name);
  return reader.run();
}

Bag Bag::open(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return parse(std::move(bytes), path);
}

std::size_t Bag::count(std::uint32_t conn) const {
  std::size_t n = 0;
  for (const Message& m : messages_) {  // bound: the messages
    if (m.conn == conn) ++n;
  }
  return n;
}

}  // namespace rosbag
}  // namespace pks_tools
