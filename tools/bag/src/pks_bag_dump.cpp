// SPDX-License-Identifier: MIT
// pks-bag-dump BAG [--json]: what a ROS 1 bag holds (topics, counts, time span), or with --json
// one JSON line per message (JSON Lines), ready for jq or a replay script. See docs/recordings.md.
#include <charconv>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "pks_tools/rosbag.hpp"

namespace {

using pks_tools::rosbag::Bag;
using pks_tools::rosbag::Message;

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: pks-bag-dump BAG [--json]\n"
               "  Reads a ROS 1 bag (format 2.0, chunks uncompressed or bz2) and prints its\n"
               "  connections, message counts and time span. With --json, prints instead one\n"
               "  JSON object per message and line: {\"t\":SEC.NSEC,\"topic\":...,<fields>}.\n"
               "  std_msgs/String payloads holding a JSON object of number arrays are inlined\n"
               "  as fields; other strings become \"data\", other types \"bytes\" (their size).\n");
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {  // bound: the string's length
    const unsigned char u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(u));
      out += buf;
    } else {
      out += ch;  // bytes >= 0x80 pass through; the recordings are ASCII
    }
  }
  out += '"';
  return out;
}

std::string json_number(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);  // shortest text that round-trips
  return std::string(buf, res.ptr);
}

void print_summary(const Bag& bag) {
  const auto& st = bag.stats();
  std::printf("file: %s\n", bag.name().c_str());
  std::printf("format: ROS bag 2.0, %llu bytes, %s\n", static_cast<unsigned long long>(st.file_size),
              st.index_pos != 0 ? "indexed" : "not indexed (not closed cleanly)");
  std::printf("chunks: %zu (none: %zu, bz2: %zu), %llu bytes stored, %llu uncompressed\n",
              st.chunks, st.chunks_none, st.chunks_bz2,
              static_cast<unsigned long long>(st.chunk_bytes_compressed),
              static_cast<unsigned long long>(st.chunk_bytes_uncompressed));
  std::printf("connections: %zu\n", bag.connections().size());
  for (const auto& kv : bag.connections()) {  // bound: the connections
    const auto& c = kv.second;
    std::printf("  conn %u  topic %s  type %s  md5 %s  messages %zu%s%s\n", c.id, c.topic.c_str(),
                c.type.c_str(), c.md5sum.c_str(), bag.count(c.id),
                c.callerid.empty() ? "" : "  callerid ", c.callerid.c_str());
  }
  const auto& msgs = bag.messages();
  std::printf("messages: %zu\n", msgs.size());
  if (msgs.empty()) return;
  // File order is rosbag's write order; receipt times need not be monotonic across topics.
  auto lo = msgs.front().time;
  auto hi = lo;
  for (const Message& m : msgs) {  // bound: the messages
    if (m.time.sec < lo.sec || (m.time.sec == lo.sec && m.time.nsec < lo.nsec)) lo = m.time;
    if (m.time.sec > hi.sec || (m.time.sec == hi.sec && m.time.nsec > hi.nsec)) hi = m.time;
  }
  const double span = static_cast<double>(hi.sec - lo.sec) +
                      1e-9 * (static_cast<double>(hi.nsec) - static_cast<double>(lo.nsec));
  std::printf("start: %s\nend: %s\nspan: %.3f s\n", lo.to_string().c_str(), hi.to_string().c_str(),
              span);
  if (msgs.size() > 1 && span > 0.0) std::printf("mean rate: %.1f Hz\n", static_cast<double>(msgs.size() - 1) / span);
}

void print_json_lines(const Bag& bag) {
  const auto& msgs = bag.messages();
  for (std::size_t i = 0; i < msgs.size(); ++i) {  // bound: the messages
    const Message& m = msgs[i];
    std::string line = "{\"t\":" + m.time.to_string() + ",\"topic\":" +
                       json_string(m.connection->topic);
    if (m.connection->type == "std_msgs/String") {
      const std::string what = bag.name() + ": message " + std::to_string(i);
      const std::string text = pks_tools::rosbag::decode_std_string(m.data, what);
      bool inlined = false;
      try {
        const auto j = pks_tools::rosbag::parse_json_number_arrays(text, what);
        if (j.find("t") == nullptr && j.find("topic") == nullptr) {
          for (const auto& e : j.entries) {  // bound: the payload's keys
            line += "," + json_string(e.first) + ":[";
            for (std::size_t k = 0; k < e.second.size(); ++k) {  // bound: the array's length
              if (k) line += ',';
              line += json_number(e.second[k]);
            }
            line += ']';
          }
          inlined = true;
        }
      } catch (const std::runtime_error&) {
        // Not the number-array shape: fall through and print the text as it is.
      }
      if (!inlined) line += ",\"data\":" + json_string(text);
    } else {
      line += ",\"type\":" + json_string(m.connection->type) +
              ",\"bytes\":" + std::to_string(m.data.size());
    }
    line += "}\n";
    std::fwrite(line.data(), 1, line.size(), stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const char* path = nullptr;
  bool json = false;
  for (int i = 1; i < argc; ++i) {  // bound: argc
    if (std::strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      usage(stdout);
      return 0;
    } else if (argv[i][0] == '-' || path != nullptr) {
      std::fprintf(stderr, "pks-bag-dump: unexpected argument '%s'\n", argv[i]);
      usage(stderr);
      return 2;
    } else {
      path = argv[i];
    }
  }
  if (path == nullptr) {
    usage(stderr);
    return 2;
  }
  try {
    const Bag bag = Bag::open(path);
    if (json) {
      print_json_lines(bag);
    } else {
      print_summary(bag);
    }
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "pks-bag-dump: %s\n", e.what());
    return 1;
  }
  return std::fflush(stdout) == 0 ? 0 : 1;
}
