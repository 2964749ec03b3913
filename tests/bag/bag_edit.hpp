// SPDX-License-Identifier: MIT
// Test-side bag surgery, written apart from the reader on purpose: it walks the top-level records
// on its own, so the reader is checked against an independent parse.
//
// rewrite_chunks_bz2() recompresses chunks with libbz2 and patches the offsets that move (the bag
// header's index_pos, each chunk info's chunk_pos): the recordings we have are all stored
// uncompressed, and this is how the tests reach the reader's bz2 path with real content.
#pragma once

#include <bzlib.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

namespace bag_edit {

inline std::uint32_t get_u32(const std::vector<std::uint8_t>& b, std::size_t at) {
  if (at + 4 > b.size()) throw std::logic_error("bag_edit: read past the end");
  return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8) |
         (static_cast<std::uint32_t>(b[at + 2]) << 16) |
         (static_cast<std::uint32_t>(b[at + 3]) << 24);
}

inline void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}

inline void put_u64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}

inline void append_u32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  b.resize(b.size() + 4);
  put_u32(b, b.size() - 4, v);
}

struct RawField {
  std::string name;
  std::size_t value_at;  // absolute offset in the buffer
  std::size_t size;
};

struct RawRecord {
  std::size_t pos, header_at, header_len, data_at, data_len, end;
  std::vector<RawField> fields;
  int op = -1;
  const RawField* field(const char* name) const {
    for (const RawField& f : fields) {
      if (f.name == name) return &f;
    }
    return nullptr;
  }
};

// Parses the record at `pos` of a well-formed bag (these helpers only ever see good input).
inline RawRecord raw_record(const std::vector<std::uint8_t>& b, std::size_t pos) {
  RawRecord r;
  r.pos = pos;
  r.header_len = get_u32(b, pos);
  r.header_at = pos + 4;
  r.data_len = get_u32(b, r.header_at + r.header_len);
  r.data_at = r.header_at + r.header_len + 4;
  r.end = r.data_at + r.data_len;
  if (r.end > b.size()) throw std::logic_error("bag_edit: record past the end");
  for (std::size_t i = 0; i < r.header_len;) {
    const std::uint32_t n = get_u32(b, r.header_at + i);
    const char* f = reinterpret_cast<const char*>(&b[r.header_at + i + 4]);
    const char* eq = static_cast<const char*>(std::memchr(f, '=', n));
    if (eq == nullptr) throw std::logic_error("bag_edit: field without '='");
    RawField fd;
    fd.name.assign(f, eq);
    fd.value_at = r.header_at + i + 4 + fd.name.size() + 1;
    fd.size = n - fd.name.size() - 1;
    r.fields.push_back(fd);
    i += 4 + n;
  }
  const RawField* op = r.field("op");
  if (op == nullptr || op->size != 1) throw std::logic_error("bag_edit: no op");
  r.op = b[op->value_at];
  return r;
}

// All top-level records after the magic.
inline std::vector<RawRecord> raw_records(const std::vector<std::uint8_t>& b) {
  std::vector<RawRecord> out;
  for (std::size_t pos = 13; pos < b.size();) {
    out.push_back(raw_record(b, pos));
    pos = out.back().end;
  }
  return out;
}

inline void append_field(std::vector<std::uint8_t>& h, const std::string& name,
                         const std::vector<std::uint8_t>& value) {
  append_u32(h, static_cast<std::uint32_t>(name.size() + 1 + value.size()));
  h.insert(h.end(), name.begin(), name.end());
  h.push_back('=');
  h.insert(h.end(), value.begin(), value.end());
}

// Recompresses the first `max_chunks` chunk records with bz2 (level 9, like rosbag's
// --bz2) and fixes index_pos and chunk_pos. Everything else is copied byte for byte.
inline std::vector<std::uint8_t> rewrite_chunks_bz2(const std::vector<std::uint8_t>& in,
                                                    std::size_t max_chunks) {
  std::vector<std::uint8_t> out(in.begin(), in.begin() + 13);
  std::map<std::size_t, std::size_t> moved;  // old chunk position -> new
  std::size_t index_pos_field = 0;
  std::uint64_t old_index_pos = 0, new_index_pos = 0;
  std::size_t compressed = 0;
  for (const RawRecord& r : raw_records(in)) {
    if (r.op == 0x03) {
      const RawField* f = r.field("index_pos");
      index_pos_field = out.size() + (f->value_at - r.pos);
      old_index_pos = static_cast<std::uint64_t>(get_u32(in, f->value_at)) |
                      (static_cast<std::uint64_t>(get_u32(in, f->value_at + 4)) << 32);
    }
    if (r.pos == old_index_pos) new_index_pos = out.size();
    if (r.op == 0x05) moved[r.pos] = out.size();
    if (r.op == 0x05 && compressed < max_chunks) {
      ++compressed;
      unsigned int dest_len = static_cast<unsigned int>(r.data_len + r.data_len / 100 + 600);
      std::vector<std::uint8_t> z(dest_len);
      const int rc = BZ2_bzBuffToBuffCompress(
          reinterpret_cast<char*>(z.data()), &dest_len,
          const_cast<char*>(reinterpret_cast<const char*>(&in[r.data_at])),
          static_cast<unsigned int>(r.data_len), 9, 0, 0);
      if (rc != BZ_OK) throw std::logic_error("bag_edit: bz2 compression failed");
      z.resize(dest_len);
      std::vector<std::uint8_t> h;
      append_field(h, "compression", {'b', 'z', '2'});
      append_field(h, "op", {0x05});
      std::vector<std::uint8_t> size(4);
      put_u32(size, 0, static_cast<std::uint32_t>(r.data_len));
      append_field(h, "size", size);
      append_u32(out, static_cast<std::uint32_t>(h.size()));
      out.insert(out.end(), h.begin(), h.end());
      append_u32(out, static_cast<std::uint32_t>(z.size()));
      out.insert(out.end(), z.begin(), z.end());
      continue;
    }
    const std::size_t at = out.size();
    out.insert(out.end(), in.begin() + static_cast<std::ptrdiff_t>(r.pos),
               in.begin() + static_cast<std::ptrdiff_t>(r.end));
    if (r.op == 0x06) {
      const RawField* f = r.field("chunk_pos");
      const std::size_t old = static_cast<std::size_t>(
          static_cast<std::uint64_t>(get_u32(in, f->value_at)) |
          (static_cast<std::uint64_t>(get_u32(in, f->value_at + 4)) << 32));
      put_u64(out, at + (f->value_at - r.pos), moved.at(old));
    }
  }
  put_u64(out, index_pos_field, new_index_pos);
  return out;
}

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::logic_error("cannot open " + path);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
}

// A temporary file holding `bytes`, removed when the object goes.
class TempFile {
 public:
  explicit TempFile(const std::vector<std::uint8_t>& bytes) {
    const char* dir = std::getenv("TMPDIR");
    path_ = std::string(dir && *dir ? dir : "/tmp") + "/pks-test-bag-XXXXXX";
    std::vector<char> name(path_.begin(), path_.end());
    name.push_back('\0');
    const int fd = mkstemp(name.data());
    if (fd < 0) throw std::logic_error("mkstemp failed");
    path_ = name.data();
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n <= 0) {
        ::close(fd);
        throw std::logic_error("write failed");
      }
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace bag_edit
