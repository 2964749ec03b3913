// SPDX-License-Identifier: MIT
// Offline reader for ROS 1 bag files (format 2.0), the std_msgs/String payload and the JSON the
// Fetch teleoperation recordings carry (../shared/data/fetch-teleop/SOURCE.md, docs/recordings.md).
//
// This is a tool, not core code: it allocates and reports errors as std::runtime_error, whose
// message names the file and the byte offset of the fault. A Bag is immutable once constructed,
// so any number of threads may read one; the free functions keep no state.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pks_tools {
namespace rosbag {

// ROS time: unsigned seconds and nanoseconds since the Unix epoch.
struct Time {
  std::uint32_t sec = 0;
  std::uint32_t nsec = 0;
  double to_sec() const { return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec); }
  // Exact decimal text "sec.nnnnnnnnn" (a valid JSON number).
  std::string to_string() const;
};

// One connection record (op 0x07): the topic plus the publisher's connection header.
struct Connection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;
  std::string md5sum;
  std::string message_definition;
  std::string callerid;  // optional in the format; empty when absent
};

// One message data record (op 0x02), in the order the file stores them (chunk order, then record
// order inside the chunk, which is the order rosbag wrote them).
struct Message {
  std::uint32_t conn = 0;
  const Connection* connection = nullptr;  // points into the owning Bag; valid while it lives
  Time time;
  std::vector<std::uint8_t> data;  // the serialized message, as recorded
  // Where the record sits, for error messages: the chunk record's file offset and the record's
  // offset inside the chunk's (decompressed) data.
  std::uint64_t chunk_pos = 0;
  std::uint64_t offset_in_chunk = 0;
};

// What the reader saw; the tests use it to prove which code paths ran.
struct Stats {
  std::uint64_t file_size = 0;
  std::uint64_t index_pos = 0;    // from the bag header; 0 for an unindexed (unclosed) bag
  std::uint32_t conn_count = 0;   // from the bag header
  std::uint32_t chunk_count = 0;  // from the bag header
  std::size_t chunks = 0;         // chunk records read
  std::size_t chunks_none = 0;    // ... of them uncompressed
  std::size_t chunks_bz2 = 0;     // ... of them bz2
  std::uint64_t chunk_bytes_compressed = 0;    // chunk data as stored
  std::uint64_t chunk_bytes_uncompressed = 0;  // chunk data after decompression
  std::size_t connection_records = 0;  // op 0x07, inside chunks and in the summary section
  std::size_t index_records = 0;       // op 0x04
  std::size_t chunk_info_records = 0;  // op 0x06
  std::size_t messages = 0;            // op 0x02
};

// A fully read bag. Reading is O(file size) time and memory (plus the decompressed chunks); the
// recordings are about 1 MB. The whole file is checked on construction:
//   - magic "#ROSBAG V2.0\n", then a bag header record (op 0x03) first;
//   - every record's header and data lengths inside its enclosing buffer, every header field
//     (u32 length + "name=value") inside its header, required fields present with their sizes;
//   - chunk compression "none" or "bz2", decompressed size equal to the chunk's `size` field;
//   - only connection and message records inside chunks, message records naming a known
//     connection;
//   - for an indexed bag: index_pos pointing at a record boundary after the chunks, the header's
//     chunk and connection counts, chunk infos that point at chunks and count their messages, and
//     index records whose entry counts add up to the messages read.
// Any violation throws std::runtime_error("FILE: byte N: what").
class Bag {
 public:
  // Reads and checks the file at `path`.
  static Bag open(const std::string& path);
  // Checks an in-memory copy; `name` stands for the file name in error messages.
  static Bag parse(std::vector<std::uint8_t> bytes, const std::string& name);

  const std::string& name() const { return name_; }
  const std::vector<Message>& messages() const { return messages_; }
  // Keyed by connection id.
  const std::map<std::uint32_t, Connection>& connections() const { return connections_; }
  const Stats& stats() const { return stats_; }
  // Number of messages on one connection.
  std::size_t count(std::uint32_t conn) const;

  // Movable, not copyable: messages point at connections owned here (std::map nodes keep their
  // addresses across a move).
  Bag(Bag&&) = default;
  Bag& operator=(Bag&&) = default;
  Bag(const Bag&) = delete;
  Bag& operator=(const Bag&) = delete;

 private:
  Bag() = default;
  friend class Reader;
  std::string name_;
  std::vector<Message> messages_;
  std::map<std::uint32_t, Connection> connections_;
  Stats stats_;
};

// std_msgs/String's serialization: u32 little-endian length, then exactly that many bytes.
// Throws std::runtime_error (mentioning `what`) when the lengths do not match the buffer.
std::string decode_std_string(const std::vector<std::uint8_t>& data, const std::string& what);

// The JSON subset the recordings use: one object whose values are arrays of numbers, e.g.
//   {"joint_state" : [1.198,1.395], "null_vector" : []}
// Strict: keys are strings without escapes or control characters and appear once, numbers follow
// the JSON grammar and must be finite doubles, nothing but whitespace may follow the object.
// Anything else throws std::runtime_error("what: offset N: ...").
struct JsonNumberArrays {
  std::vector<std::pair<std::string, std::vector<double>>> entries;  // in document order
  // The array under `key`, or nullptr.
  const std::vector<double>* find(const std::string& key) const;
};
JsonNumberArrays parse_json_number_arrays(const std::string& text, const std::string& what);

// The std_msgs/String type's md5sum, as the recordings' connection header states it.
constexpr const char* kStdStringMd5 = "992ce8a1687cec8c8bd883ec73ca41d1";

// One message of a Fetch teleoperation recording (SOURCE.md). Joint order: shoulder_pan,
// shoulder_lift, upperarm_roll, elbow_flex, forearm_roll, wrist_flex, wrist_roll.
struct TeleopSample {
  double t;                             // ROS receipt time, s since the Unix epoch
  std::array<double, 7> q;              // "joint_state", rad
  std::array<double, 7> qdot_cmd;       // "joint_velocity_command", rad/s
  std::array<double, 7> null_vector;    // "null_vector", rad/s (zeros for the baseline)
  std::array<double, 6> twist;          // "teleop_command": vx vy vz m/s, wx wy wz rad/s,
                                        // in torso_lift_link
};

// Reads every message of a recording, in file order. Requires every connection to be a
// std_msgs/String (type and md5sum) and every payload to hold exactly the four keys with 7, 6, 7
// and 7 numbers. Throws std::runtime_error naming the file, the message's index and its offsets.
std::vector<TeleopSample> read_fetch_teleop(const std::string& path);
// The same for an already read bag.
std::vector<TeleopSample> fetch_teleop_samples(const Bag& bag);

}  // namespace rosbag
}  // namespace pks_tools
