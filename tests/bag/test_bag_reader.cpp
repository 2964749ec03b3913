// SPDX-License-Identifier: MIT
// The ROS bag reader on the four real Fetch recordings (counts and spans from
// ../shared/data/fetch-teleop/SOURCE.md), on bz2-recompressed copies of them, and on damaged
// copies, which must give a clear error and never a crash (this also runs under ASan+UBSan).
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "bag_edit.hpp"
#include "pks_tools/rosbag.hpp"

#include "pks_cmocka.h"  // last: see the header

namespace rb = pks_tools::rosbag;

namespace {

const std::string kDir = std::string(PKS_SHARED_DIR) + "/data/fetch-teleop/";

struct Expected {
  const char* file;
  std::size_t messages;
  double span_s;  // SOURCE.md's table, rounded to 0.1 s
};

const Expected kBags[] = {
    {"sample_bags_baseline.bag", 320, 3.6},
    {"sample_bags_predikct.bag", 64, 6.9},
    {"demo_bags_connor_baseline_1.bag", 3410, 48.0},
    {"demo_bags_connor_predikct_1.bag", 358, 40.2},
};

bool same_messages(const rb::Bag& a, const rb::Bag& b) {
  if (a.messages().size() != b.messages().size()) return false;
  for (std::size_t i = 0; i < a.messages().size(); ++i) {
    const rb::Message& x = a.messages()[i];
    const rb::Message& y = b.messages()[i];
    if (x.conn != y.conn || x.time.sec != y.time.sec || x.time.nsec != y.time.nsec ||
        x.data != y.data || x.connection->topic != y.connection->topic) {
      return false;
    }
  }
  return true;
}

// Runs `f`, which must throw std::runtime_error whose text has every one of `needles`.
template <typename F>
void expect_error(F f, const std::vector<std::string>& needles, const char* label) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    for (const std::string& n : needles) {
      if (std::strstr(e.what(), n.c_str()) == nullptr) {
        print_error("%s: error \"%s\" lacks \"%s\"\n", label, e.what(), n.c_str());
        fail();
      }
    }
    return;
  } catch (const std::exception& e) {
    print_error("%s: wrong exception type: %s\n", label, e.what());
    fail();
  }
  print_error("%s: no error\n", label);
  fail();
}

void expect_parse_error(const std::vector<std::uint8_t>& bytes,
                        const std::vector<std::string>& needles, const char* label) {
  std::vector<std::string> all = needles;
  all.push_back("damaged.bag: byte ");
  expect_error([&] { rb::Bag::parse(bytes, "damaged.bag"); }, all, label);
}

// The same through a real file, as a user would meet it.
void expect_file_error(const std::vector<std::uint8_t>& bytes,
                       const std::vector<std::string>& needles, const char* label) {
  bag_edit::TempFile tmp(bytes);
  std::vector<std::string> all = needles;
  all.push_back(tmp.path() + ": byte ");
  expect_error([&] { rb::read_fetch_teleop(tmp.path()); }, all, label);
}

std::size_t find_bytes(const std::vector<std::uint8_t>& b, const std::string& s,
                       std::size_t from = 0) {
  for (std::size_t i = from; i + s.size() <= b.size(); ++i) {
    if (std::memcmp(&b[i], s.data(), s.size()) == 0) return i;
  }
  print_error("pattern \"%s\" not found\n", s.c_str());
  fail();
  return 0;
}

}  // namespace

static void test_counts_spans_and_payloads(void** state) {
  (void)state;
  std::size_t chunks_none = 0, chunks_bz2 = 0;
  for (const Expected& e : kBags) {
    const rb::Bag bag = rb::Bag::open(kDir + e.file);
    const rb::Stats& st = bag.stats();
    const auto& msgs = bag.messages();
    assert_int_equal(msgs.size(), e.messages);
    assert_int_equal(st.messages, e.messages);
    assert_int_equal(bag.connections().size(), 1);
    const rb::Connection& c = bag.connections().begin()->second;
    assert_string_equal(c.topic.c_str(), "predikct");
    assert_string_equal(c.type.c_str(), "std_msgs/String");
    assert_string_equal(c.md5sum.c_str(), rb::kStdStringMd5);
    assert_int_equal(bag.count(c.id), e.messages);
    assert_true(st.index_pos != 0);
    assert_int_equal(st.chunks, st.chunk_count);
    assert_int_equal(st.chunk_info_records, st.chunks);
    chunks_none += st.chunks_none;
    chunks_bz2 += st.chunks_bz2;
    // Receipt times never go backwards in file order, so the span is last minus first.
    for (std::size_t i = 1; i < msgs.size(); ++i) {
      const auto& a = msgs[i - 1].time;
      const auto& b = msgs[i].time;
      assert_true(a.sec < b.sec || (a.sec == b.sec && a.nsec <= b.nsec));
    }
    const double span = msgs.back().time.to_sec() - msgs.front().time.to_sec();
    std::printf("%-34s %5zu messages, span %.3f s, chunks %zu (none %zu, bz2 %zu)\n", e.file,
                msgs.size(), span, st.chunks, st.chunks_none, st.chunks_bz2);
    assert_true(std::fabs(span - e.span_s) <= 0.05);

    // Every payload is an object of exactly these four arrays, of 7, 6, 7 and 7 numbers.
    for (std::size_t i = 0; i < msgs.size(); ++i) {
      const std::string text = rb::decode_std_string(msgs[i].data, "message");
      const rb::JsonNumberArrays j = rb::parse_json_number_arrays(text, "message");
      assert_int_equal(j.entries.size(), 4);
      const char* keys[] = {"joint_state", "teleop_command", "joint_velocity_command",
                            "null_vector"};
      const std::size_t sizes[] = {7, 6, 7, 7};
      for (int k = 0; k < 4; ++k) {
        const std::vector<double>* v = j.find(keys[k]);
        assert_non_null(v);
        assert_int_equal(v->size(), sizes[k]);
        for (double x : *v) assert_true(std::isfinite(x));
      }
    }
    const std::vector<rb::TeleopSample> s = rb::read_fetch_teleop(kDir + e.file);
    assert_int_equal(s.size(), e.messages);
    assert_true(std::fabs((s.back().t - s.front().t) - span) < 1e-6);
  }
  // A fact about the recordings, not a wish: all five chunks are stored uncompressed. The bz2
  // path is exercised by the recompressed copies below.
  assert_int_equal(chunks_none, 5);
  assert_int_equal(chunks_bz2, 0);
}

static void test_bz2_copies_read_identically(void** state) {
  (void)state;
  for (const Expected& e : kBags) {
    const std::vector<std::uint8_t> raw = bag_edit::read_bytes(kDir + e.file);
    const rb::Bag orig = rb::Bag::parse(raw, e.file);
    const std::vector<std::uint8_t> z = bag_edit::rewrite_chunks_bz2(raw, 1000);
    const rb::Bag bz = rb::Bag::parse(z, "bz2 copy");
    assert_int_equal(bz.stats().chunks_bz2, orig.stats().chunks);
    assert_int_equal(bz.stats().chunks_none, 0);
    assert_int_equal(bz.stats().chunk_bytes_uncompressed, orig.stats().chunk_bytes_uncompressed);
    assert_true(bz.stats().chunk_bytes_compressed < orig.stats().chunk_bytes_compressed / 3);
    assert_true(same_messages(orig, bz));
    std::printf("%-34s bz2 copy: %zu -> %zu bytes\n", e.file, raw.size(), z.size());
  }
  // One file with both kinds of chunk: the two-chunk recording with only its first recompressed,
  // read from disk through the sample reader.
  const std::string name = kDir + "demo_bags_connor_baseline_1.bag";
  const std::vector<std::uint8_t> raw = bag_edit::read_bytes(name);
  const std::vector<std::uint8_t> mixed = bag_edit::rewrite_chunks_bz2(raw, 1);
  bag_edit::TempFile tmp(mixed);
  const rb::Bag a = rb::Bag::open(name);
  const rb::Bag b = rb::Bag::open(tmp.path());
  assert_int_equal(b.stats().chunks_bz2, 1);
  assert_int_equal(b.stats().chunks_none, 1);
  assert_true(same_messages(a, b));
  const auto sa = rb::read_fetch_teleop(name);
  const auto sb = rb::read_fetch_teleop(tmp.path());
  assert_int_equal(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    assert_true(sa[i].t == sb[i].t && sa[i].q == sb[i].q && sa[i].qdot_cmd == sb[i].qdot_cmd &&
                sa[i].twist == sb[i].twist && sa[i].null_vector == sb[i].null_vector);
  }
}

static void test_bad_magic(void** state) {
  (void)state;
  const std::vector<std::uint8_t> good = bag_edit::read_bytes(kDir + "sample_bags_predikct.bag");
  std::vector<std::uint8_t> b = good;
  b[1] = 'r';
  expect_file_error(b, {"bad magic"}, "flipped magic byte");
  b = good;
  std::memcpy(b.data(), "#ROSBAG V1.2\n", 13);
  expect_parse_error(b, {"bad magic"}, "version 1.2");
  expect_parse_error({}, {"bad magic"}, "empty file");
  expect_parse_error(std::vector<std::uint8_t>(good.begin(), good.begin() + 12), {"bad magic"},
                     "12 bytes");
  expect_error([] { rb::Bag::open(kDir + "no-such.bag"); }, {"no-such.bag", "cannot open"},
               "missing file");
}

// A copy of `good` cut back to an unindexed bag (index_pos 0, as rosbag leaves a recording that
// was never closed) holding only its first chunk, whose data is replaced by `chunk_data`.
static std::vector<std::uint8_t> unindexed_first_chunk(const std::vector<std::uint8_t>& good,
                                                       const std::vector<std::uint8_t>& chunk_data,
                                                       std::uint32_t size_field) {
  const std::vector<bag_edit::RawRecord> recs = bag_edit::raw_records(good);
  const bag_edit::RawRecord& hdr = recs.at(0);
  const bag_edit::RawRecord& chunk = recs.at(1);
  std::vector<std::uint8_t> b(good.begin(), good.begin() + static_cast<long>(chunk.data_at));
  bag_edit::put_u64(b, hdr.field("index_pos")->value_at, 0);
  bag_edit::put_u32(b, hdr.field("conn_count")->value_at, 0);
  bag_edit::put_u32(b, hdr.field("chunk_count")->value_at, 0);
  bag_edit::put_u32(b, chunk.field("size")->value_at, size_field);
  bag_edit::put_u32(b, chunk.data_at - 4, static_cast<std::uint32_t>(chunk_data.size()));
  b.insert(b.end(), chunk_data.begin(), chunk_data.end());
  return b;
}

static void test_truncated_everywhere(void** state) {
  (void)state;
  // Whole-file cuts, uncompressed and bz2: every one must be an error naming the truncation
  // (a cut before index_pos is caught by the bag header, one after it by the summary checks).
  const std::vector<std::uint8_t> plain = bag_edit::read_bytes(kDir + "sample_bags_predikct.bag");
  const std::vector<std::uint8_t> bz = bag_edit::rewrite_chunks_bz2(plain, 1000);
  for (const auto* good : {&plain, &bz}) {
    const std::size_t n = good->size();
    std::vector<std::size_t> cuts;
    for (std::size_t c = 13; c < 4200 && c < n; ++c) cuts.push_back(c);   // the bag header
    for (std::size_t c = 4200; c + 600 < n; c += 37) cuts.push_back(c);   // chunk and index
    for (std::size_t c = n > 600 ? n - 600 : 0; c < n; ++c) cuts.push_back(c);  // the summary
    for (std::size_t c : cuts) {
      const std::vector<std::uint8_t> t(good->begin(), good->begin() + static_cast<long>(c));
      expect_parse_error(t, {"truncat"}, "truncated copy");
    }
    std::printf("%s form: %zu whole-file truncations, all rejected\n",
                good == &plain ? "plain" : "bz2", cuts.size());
  }
  // A few through files and the sample reader.
  for (std::size_t c : {std::size_t{13}, std::size_t{100}, std::size_t{4200}, plain.size() / 2,
                        plain.size() - 1}) {
    expect_file_error(std::vector<std::uint8_t>(plain.begin(), plain.begin() + static_cast<long>(c)),
                      {"truncat"}, "truncated file");
  }

  // Cuts inside a chunk's records, with the chunk's lengths made consistent so that the inner
  // parse is what must notice. In an unindexed bag nothing else cross-checks, so a cut exactly at
  // an inner record boundary is a valid shorter bag; every other cut is an error.
  const bag_edit::RawRecord chunk = bag_edit::raw_records(plain).at(1);
  const std::vector<std::uint8_t> data(plain.begin() + static_cast<long>(chunk.data_at),
                                       plain.begin() + static_cast<long>(chunk.end));
  std::map<std::size_t, std::size_t> boundaries;  // record end -> messages up to there
  {
    std::size_t messages = 0;
    boundaries[0] = 0;
    for (std::size_t pos = 0; pos < data.size();) {
      const bag_edit::RawRecord r = bag_edit::raw_record(data, pos);
      if (r.op == 0x02) ++messages;
      boundaries[r.end] = messages;
      pos = r.end;
    }
    assert_int_equal(messages, 64);
  }
  const rb::Bag whole = rb::Bag::parse(
      unindexed_first_chunk(plain, data, static_cast<std::uint32_t>(data.size())), "unindexed");
  assert_int_equal(whole.messages().size(), 64);
  assert_int_equal(whole.stats().index_pos, 0);
  const std::string in_chunk = "(in the chunk at byte " + std::to_string(chunk.pos) + ")";
  std::size_t valid = 0, rejected = 0;
  for (std::size_t c = 0; c <= data.size(); ++c) {
    const bool boundary = boundaries.count(c) != 0;
    if (!boundary && c % 5 != 0 && boundaries.count(c - 1) == 0 && boundaries.count(c + 1) == 0) {
      continue;  // every 5th byte plus both sides of every boundary keeps the test quick
    }
    const std::vector<std::uint8_t> cut(data.begin(), data.begin() + static_cast<long>(c));
    const std::vector<std::uint8_t> b =
        unindexed_first_chunk(plain, cut, static_cast<std::uint32_t>(c));
    if (boundary) {
      const rb::Bag bag = rb::Bag::parse(b, "cut");
      assert_int_equal(bag.messages().size(), boundaries[c]);
      ++valid;
    } else {
      expect_parse_error(b, {in_chunk, "truncated record"}, "cut chunk");
      ++rejected;
    }
  }
  std::printf("cuts inside the chunk: %zu valid at record boundaries, %zu rejected\n", valid,
              rejected);
  // The same for a bz2 chunk: cutting the compressed stream anywhere is a bz2 failure.
  const bag_edit::RawRecord zchunk = bag_edit::raw_records(bz).at(1);
  std::size_t zcuts = 0;
  for (std::size_t c = 0; c < zchunk.data_len; c += 11) {
    std::vector<std::uint8_t> b(bz.begin(), bz.begin() + static_cast<long>(zchunk.data_at + c));
    bag_edit::put_u32(b, zchunk.data_at - 4, static_cast<std::uint32_t>(c));
    bag_edit::put_u64(b, bag_edit::raw_record(bz, 13).field("index_pos")->value_at, 0);
    expect_parse_error(b, {"bz2 failure"}, "cut bz2 stream");
    ++zcuts;
  }
  std::printf("cuts inside the bz2 stream: %zu, all rejected\n", zcuts);
}

static void test_compression_name_and_bz2_damage(void** state) {
  (void)state;
  const std::vector<std::uint8_t> plain = bag_edit::read_bytes(kDir + "sample_bags_baseline.bag");
  const std::vector<std::uint8_t> bz = bag_edit::rewrite_chunks_bz2(plain, 1000);

  std::vector<std::uint8_t> b = plain;
  b[find_bytes(b, "compression=none") + 12] = 'N';
  expect_file_error(b, {"unknown chunk compression 'None'"}, "flipped 'none'");
  b = bz;
  std::memcpy(&b[find_bytes(b, "compression=bz2") + 12], "lz4", 3);
  expect_parse_error(b, {"unknown chunk compression 'lz4'"}, "bz2 renamed lz4");

  // The chunk data starts after its header and data length; bz2 streams start with "BZh".
  const std::size_t z = find_bytes(bz, "BZh9");
  b = bz;
  b[z] = 'X';
  expect_file_error(b, {"bz2 failure", "not bz2 data"}, "bz2 magic");
  b = bz;
  b[z + 2000] ^= 0x55;
  expect_parse_error(b, {"bz2 failure"}, "bz2 payload byte");
  // A chunk that claims "none" but holds bz2 data is wrong by size; the reverse is bad bz2 data.
  b = bz;
  std::memcpy(&b[find_bytes(b, "compression=bz2") + 12], "bz3", 3);
  expect_parse_error(b, {"unknown chunk compression 'bz3'"}, "bz3");
  // The size field off by one either way.
  const rb::Bag ok = rb::Bag::parse(bz, "ok");
  const std::size_t size_at = find_bytes(bz, std::string("size=", 5), 4096) + 5;
  for (int delta : {-1, +1}) {
    b = bz;
    bag_edit::put_u32(b, size_at, static_cast<std::uint32_t>(
                                      static_cast<long long>(bag_edit::get_u32(bz, size_at)) + delta));
    expect_parse_error(b, {"bz2 failure"}, "bz2 size field");
  }
  b = plain;
  const std::size_t psize = find_bytes(b, std::string("size=", 5), 4096) + 5;
  bag_edit::put_u32(b, psize, bag_edit::get_u32(b, psize) + 1);
  expect_parse_error(b, {"size field says"}, "uncompressed size field");
}

static void test_header_field_and_structure_damage(void** state) {
  (void)state;
  const std::vector<std::uint8_t> good = bag_edit::read_bytes(kDir + "sample_bags_predikct.bag");
  // The bag header's first field length, made longer than the header.
  std::vector<std::uint8_t> b = good;
  bag_edit::put_u32(b, 17, 0x7fffffff);
  expect_file_error(b, {"header field overrun"}, "field length");
  // A field length that leaves less than 4 bytes for the next one.
  b = good;
  const bag_edit::RawRecord hdr = bag_edit::raw_record(good, 13);
  bag_edit::put_u32(b, 17, static_cast<std::uint32_t>(hdr.header_len - 4 - 2));
  expect_parse_error(b, {"header field overrun"}, "field length leaving 2 bytes");
  // The record header length beyond the file.
  b = good;
  bag_edit::put_u32(b, 13, 0x00ffffff);
  expect_parse_error(b, {"truncated record"}, "header length");
  // An unknown op code.
  b = good;
  b[find_bytes(b, "op=\x03") + 1] = 'q';  // "oq=": no 'op' field left
  expect_parse_error(b, {"without an 'op' field"}, "no op");
  b = good;
  const std::vector<bag_edit::RawRecord> recs = bag_edit::raw_records(good);
  const bag_edit::RawRecord& chunk = recs.at(1);
  assert_int_equal(chunk.op, 0x05);
  b[chunk.field("op")->value_at] = 0x09;
  expect_parse_error(b, {"unknown record op 0x09"}, "op 0x09");
  // A message naming a connection nobody defined.
  b = good;
  const std::size_t conn_at = find_bytes(b, std::string("conn=\0\0\0\0", 9), chunk.data_at + 300);
  b[conn_at + 5] = 7;
  expect_parse_error(b, {"connection 7"}, "undefined connection");
  // index_pos pointing into the middle of a record, before and inside the summary.
  const std::size_t ip = hdr.field("index_pos")->value_at;
  b = good;
  bag_edit::put_u32(b, ip, bag_edit::get_u32(b, ip) - 3);
  expect_parse_error(b, {"index_pos", "is not at a record boundary"}, "index_pos - 3");
  b = good;
  bag_edit::put_u32(b, ip, bag_edit::get_u32(b, ip) + 3);
  expect_parse_error(b, {"connection record outside chunks before index_pos"}, "index_pos + 3");
  // A damaged JSON payload is the sample reader's error, naming the message.
  b = good;
  b[find_bytes(b, "\"joint_state\" : [") + 16] = '{';
  {
    bag_edit::TempFile tmp(b);
    expect_error([&] { rb::read_fetch_teleop(tmp.path()); },
                 {tmp.path() + ": message 0", "JSON offset 17", "expected an array of numbers"},
                 "JSON damage");
  }
}

static void test_random_damage_never_crashes(void** state) {
  (void)state;
  const unsigned seed = 20260214u;
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  const std::vector<std::uint8_t> plain = bag_edit::read_bytes(kDir + "sample_bags_predikct.bag");
  const std::vector<std::uint8_t> bz = bag_edit::rewrite_chunks_bz2(plain, 1000);
  std::size_t ok = 0, rejected = 0;
  for (const auto* good : {&plain, &bz}) {
    // The bag header's padding is skipped: flips there change nothing.
    const bag_edit::RawRecord hdr = bag_edit::raw_record(*good, 13);
    std::uniform_int_distribution<std::size_t> in_header(13, hdr.data_at - 1);
    std::uniform_int_distribution<std::size_t> in_rest(hdr.end, good->size() - 1);
    std::uniform_int_distribution<int> bit(0, 7), nflips(1, 3), pick(0, 9);
    for (int trial = 0; trial < 1500; ++trial) {
      std::vector<std::uint8_t> b = *good;
      const int n = nflips(rng);
      for (int k = 0; k < n; ++k) {
        const std::size_t at = pick(rng) == 0 ? in_header(rng) : in_rest(rng);
        b[at] ^= static_cast<std::uint8_t>(1u << bit(rng));
      }
      try {
        const rb::Bag bag = rb::Bag::parse(b, "flipped.bag");
        (void)rb::fetch_teleop_samples(bag);
        ++ok;
      } catch (const std::runtime_error&) {
        ++rejected;
      } catch (const std::exception& e) {
        print_error("trial %d: wrong exception type: %s\n", trial, e.what());
        fail();
      }
    }
  }
  std::printf("random bit flips: %zu rejected, %zu still valid (digits in the JSON)\n",
              rejected, ok);
  assert_int_equal(ok + rejected, 3000);
  assert_true(rejected >= 1500);  // at least every bz2 copy's flip that hits the stream
}

static void test_json_reader(void** state) {
  (void)state;
  const rb::JsonNumberArrays j =
      rb::parse_json_number_arrays(" {\"x\" : [ -0.5 , 2E+2,0, 1.25e-3,-0 ],\"e\":[]}\n", "t");
  assert_int_equal(j.entries.size(), 2);
  assert_string_equal(j.entries[0].first.c_str(), "x");
  const std::vector<double> want = {-0.5, 200.0, 0.0, 1.25e-3, -0.0};
  assert_true(*j.find("x") == want);
  assert_true(j.find("e")->empty());
  assert_null(j.find("y"));
  assert_true(rb::parse_json_number_arrays("{}", "t").entries.empty());
  // From the recordings: the shortest decimal of each value comes back.
  assert_true(rb::parse_json_number_arrays("{\"a\":[1.198,-3.092]}", "t").find("a")->at(0) ==
              1.198);

  const char* bad[] = {
      "",                        "{",
      "{\"a\":[1,]}",            "{\"a\":[01]}",
      "{\"a\":[1.]}",            "{\"a\":[.5]}",
      "{\"a\":[1e]}",            "{\"a\":[-]}",
      "{\"a\":[+1]}",            "{\"a\":[1e999]}",
      "{\"a\":[nan]}",           "{\"a\":[Infinity]}",
      "{\"a\":1}",               "{\"a\":[1],\"a\":[2]}",
      "{\"a\":[1]} x",           "{\"a\\\"b\":[1]}",
      "{'a':[1]}",               "{\"a\":[1] \"b\":[2]}",
      "{\"a\":[[1]]}",           "[1]",
      "{\"a\":[1],}",            "{\"a\":[1 2]}",
      "{\"a\":[\"1\"]}",         "{\"a\":null}",
      "{\"a\"[1]}",              "{\"a\":[1]}}",
      "{\"a\":[0x10]}",          "{\"a\":[1]",
      "{\"a\nb\":[1]}",          "{a:[1]}",
  };
  for (const char* text : bad) {
    expect_error([&] { rb::parse_json_number_arrays(text, "payload"); }, {"payload: JSON offset"},
                 text);
  }
  // std_msgs/String: the length must match the bytes exactly.
  std::vector<std::uint8_t> s = {3, 0, 0, 0, 'a', 'b', 'c'};
  assert_string_equal(rb::decode_std_string(s, "s").c_str(), "abc");
  s[0] = 4;
  expect_error([&] { rb::decode_std_string(s, "s"); }, {"s: std_msgs/String says 4"}, "long");
  s[0] = 2;
  expect_error([&] { rb::decode_std_string(s, "s"); }, {"says 2"}, "short");
  expect_error([&] { rb::decode_std_string({1, 0}, "s"); }, {"too short"}, "tiny");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_counts_spans_and_payloads),
      cmocka_unit_test(test_bz2_copies_read_identically),
      cmocka_unit_test(test_bad_magic),
      cmocka_unit_test(test_truncated_everywhere),
      cmocka_unit_test(test_compression_name_and_bz2_damage),
      cmocka_unit_test(test_header_field_and_structure_damage),
      cmocka_unit_test(test_random_damage_never_crashes),
      cmocka_unit_test(test_json_reader),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
