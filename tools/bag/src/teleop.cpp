// SPDX-License-Identifier: MIT
// std_msgs/String decoding, the recordings' JSON subset, and the Fetch teleop sample reader.
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

#include "pks_tools/rosbag.hpp"

namespace pks_tools {
namespace rosbag {

std::string decode_std_string(const std::vector<std::uint8_t>& data, const std::string& what) {
  if (data.size() < 4) {
    throw std::runtime_error(what + ": std_msgs/String of " + std::to_string(data.size()) +
                             " bytes, too short for its 4-byte length");
  }
  const std::uint64_t n = static_cast<std::uint64_t>(data[0]) |
                          (static_cast<std::uint64_t>(data[1]) << 8) |
                          (static_cast<std::uint64_t>(data[2]) << 16) |
                          (static_cast<std::uint64_t>(data[3]) << 24);
  if (n != data.size() - 4) {
    throw std::runtime_error(what + ": std_msgs/String says " + std::to_string(n) +
                             " bytes of text, the message has " +
                             std::to_string(data.size() - 4));
  }
  return std::string(reinterpret_cast<const char*>(data.data() + 4), data.size() - 4);
}

const std::vector<double>* JsonNumberArrays::find(const std::string& key) const {
  for (const auto& e : entries) {  // bound: the entries (four in the recordings)
    if (e.first == key) return &e.second;
  }
  return nullptr;
}

namespace {

// Recursive descent over the one shape we accept; `i` only moves forward, so every loop below is
// bounded by the text's length.
class JsonParser {
 public:
  JsonParser(const std::string& text, const std::string& what) : s_(text), what_(what) {}

  JsonNumberArrays run() {
    JsonNumberArrays out;
    ws();
    expect('{', "an object");
    ws();
    if (peek() == '}') {
      ++i_;
    } else {
      for (;;) {  // bound: each pass consumes at least one key
        ws();
        const std::size_t key_at = i_;
        std::string key = string_key();
        if (out.find(key) != nullptr) fail(key_at, "duplicate key \"" + key + "\"");
        ws();
        expect(':', "':'");
        ws();
        out.entries.emplace_back(std::move(key), number_array());
        ws();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect('}', "',' or '}'");
        break;
      }
    }
    ws();
    if (i_ != s_.size()) fail(i_, "trailing characters after the object");
    return out;
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& why) const {
    throw std::runtime_error(what_ + ": JSON offset " + std::to_string(at) + ": " + why);
  }

  int peek() const { return i_ < s_.size() ? static_cast<unsigned char>(s_[i_]) : -1; }

  void ws() {
    while (i_ < s_.size() &&
           (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) {
      ++i_;
    }
  }

  void expect(char c, const char* wanted) {
    if (peek() != static_cast<unsigned char>(c)) {
      fail(i_, std::string("expected ") + wanted + (i_ < s_.size() ? "" : ", found the end"));
    }
    ++i_;
  }

  std::string string_key() {
    expect('"', "a string key");
    const std::size_t begin = i_;
    while (i_ < s_.size() && s_[i_] != '"') {
      const unsigned char c = static_cast<unsigned char>(s_[i_]);
      if (c == '\\') fail(i_, "escapes in keys are not supported");
      if (c < 0x20) fail(i_, "control character in a string");
      ++i_;
    }
    if (i_ == s_.size()) fail(begin, "unterminated string");
    std::string key = s_.substr(begin, i_ - begin);
    ++i_;
    return key;
  }

  std::vector<double> number_array() {
    std::vector<double> v;
    expect('[', "an array of numbers");
    ws();
    if (peek() == ']') {
      ++i_;
      return v;
    }
    for (;;) {  // bound: each pass consumes at least one number
      ws();
      v.push_back(number());
      ws();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      expect(']', "',' or ']'");
      return v;
    }
  }

  // JSON grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
  double number() {
    const std::size_t begin = i_;
    auto digit = [this] { return peek() >= '0' && peek() <= '9'; };
    if (peek() == '-') ++i_;
    if (peek() == '0') {
      ++i_;
    } else if (digit()) {
      while (digit()) ++i_;
    } else {
      fail(begin, "expected a number");
    }
    if (peek() == '.') {
      ++i_;
      if (!digit()) fail(i_, "expected a digit after '.'");
      while (digit()) ++i_;
    }
    if (peek() == 'e' || peek() == 'E') {
      ++i_;
      if (peek() == '+' || peek() == '-') ++i_;
      if (!digit()) fail(i_, "expected a digit in the exponent");
      while (digit()) ++i_;
    }
    // from_chars is locale-independent (strtod is not) and rounds correctly.
    double x = 0.0;
    const char* first = s_.data() + begin;
    const char* last = s_.data() + i_;
    const auto res = std::from_chars(first, last, x);
    if (res.ec != std::errc() || res.ptr != last || !std::isfinite(x)) {
      fail(begin, "number out of range: " + s_.substr(begin, i_ - begin));
    }
    return x;
  }

  const std::string& s_;
  const std::string& what_;
  std::size_t i_ = 0;
};

template <std::size_t N>
void copy_exact(const JsonNumberArrays& j, const char* key, std::array<double, N>& out,
                const std::string& what) {
  const std::vector<double>* v = j.find(key);
  if (v == nullptr) throw std::runtime_error(what + ": no \"" + key + "\" in the message");
  if (v->size() != N) {
    throw std::runtime_error(what + ": \"" + key + "\" has " + std::to_string(v->size()) +
                             " numbers, expected " + std::to_string(N));
  }
  for (std::size_t k = 0; k < N; ++k) out[k] = (*v)[k];  // bound: N
}

}  // namespace

JsonNumberArrays parse_json_number_arrays(const std::string& text, const std::string& what) {
  JsonParser p(text, what);
  return p.run();
}

std::vector<TeleopSample> fetch_teleop_samples(const Bag& bag) {
  std::vector<TeleopSample> out;
  out.reserve(bag.messages().size());
  for (const auto& kv : bag.connections()) {  // bound: the connections
    const Connection& c = kv.second;
    if (c.type != "std_msgs/String" || c.md5sum != kStdStringMd5) {
      throw std::runtime_error(bag.name() + ": connection " + std::to_string(c.id) + " (topic " +
                               c.topic + ") is " + c.type + " md5 " + c.md5sum +
                               ", expected std_msgs/String " + kStdStringMd5);
    }
  }
  const auto& msgs = bag.messages();
  for (std::size_t i = 0; i < msgs.size(); ++i) {  // bound: the messages
    const Message& m = msgs[i];
    const std::string what = bag.name() + ": message " + std::to_string(i) + " (chunk at byte " +
                             std::to_string(m.chunk_pos) + ", offset " +
                             std::to_string(m.offset_in_chunk) + ")";
    const JsonNumberArrays j = parse_json_number_arrays(decode_std_string(m.data, what), what);
    if (j.entries.size() != 4) {
      throw std::runtime_error(what + ": " + std::to_string(j.entries.size()) +
                               " keys, expected exactly joint_state, teleop_command, "
                               "joint_velocity_command, null_vector");
    }
    TeleopSample s;
    s.t = m.time.to_sec();
    copy_exact(j, "joint_state", s.q, what);
    copy_exact(j, "teleop_command", s.twist, what);
    copy_exact(j, "joint_velocity_command", s.qdot_cmd, what);
    copy_exact(j, "null_vector", s.null_vector, what);
    out.push_back(s);
  }
  return out;
}

std::vector<TeleopSample> read_fetch_teleop(const std::string& path) {
  return fetch_teleop_samples(Bag::open(path));
}

}  // namespace rosbag
}  // namespace pks_tools
