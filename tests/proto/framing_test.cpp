#include "proto/framing.hpp"

#include <catch2/catch.hpp>
#include <random>
#include <string>
#include <vector>

using gs::proto::encode_frame;
using gs::proto::FrameDecoder;
using gs::proto::FrameStatus;

namespace {

// feeds `stream` in the given chunk sizes (cycled) and collects every complete payload
std::vector<std::string> decode_all(FrameDecoder& d, std::string_view stream, const std::vector<std::size_t>& chunks,
                                    std::size_t* consumed_total = nullptr) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  std::size_t k = 0;
  std::size_t total = 0;
  while (pos < stream.size()) {
    std::string_view chunk = stream.substr(pos, chunks[k++ % chunks.size()]);
    pos += chunk.size();
    while (!chunk.empty()) {
      auto r = d.feed(chunk);
      REQUIRE(r.status != FrameStatus::bad);
      REQUIRE(r.consumed <= chunk.size());
      total += r.consumed;
      chunk.remove_prefix(r.consumed);
      if (r.status == FrameStatus::complete) {
        out.emplace_back(r.payload);
      } else {
        REQUIRE(chunk.empty());  // need_more takes everything
      }
    }
  }
  if (consumed_total) *consumed_total = total;
  return out;
}

}  // namespace

TEST_CASE("a frame is the big-endian length then the payload", "[unit][framing]") {
  CHECK(encode_frame("abc") == std::string("\x00\x00\x00\x03" "abc", 7));
  CHECK(encode_frame("") == std::string(4, '\0'));
  const std::string big(0x012345, 'x');
  const std::string f = encode_frame(big);
  CHECK(f.substr(0, 4) == std::string("\x00\x01\x23\x45", 4));
  CHECK(f.size() == 4 + 0x012345);
}

TEST_CASE("frames split at random points decode to the same payloads", "[property][framing]") {
  const auto seed = GENERATE(range<std::uint64_t>(1, 51));
  CAPTURE(seed);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> len(0, 3000);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::string> payloads;
  std::string stream;
  for (int i = 0; i < 20; ++i) {
    std::string p(len(rng), '\0');
    for (auto& c : p) c = static_cast<char>(byte(rng));
    stream += encode_frame(p);
    payloads.push_back(std::move(p));
  }
  std::uniform_int_distribution<std::size_t> chunk(1, 700);
  std::vector<std::size_t> chunks(37);
  for (auto& c : chunks) c = chunk(rng);
  FrameDecoder d;
  std::size_t consumed = 0;
  CHECK(decode_all(d, stream, chunks, &consumed) == payloads);
  CHECK(consumed == stream.size());
  // one byte at a time, and the whole stream at once
  FrameDecoder d1;
  CHECK(decode_all(d1, stream, {1}) == payloads);
  FrameDecoder d2;
  CHECK(decode_all(d2, stream, {stream.size()}) == payloads);
}

TEST_CASE("a whole frame in one chunk is handed out without a copy", "[unit][framing]") {
  const std::string stream = encode_frame("(syn)") + encode_frame("(he1 0.5)");
  FrameDecoder d;
  auto r = d.feed(stream);
  REQUIRE(r.status == FrameStatus::complete);
  CHECK(r.consumed == 9);
  CHECK(r.payload == "(syn)");
  CHECK(r.payload.data() == stream.data() + 4);
  r = d.feed(std::string_view(stream).substr(9));
  REQUIRE(r.status == FrameStatus::complete);
  CHECK(r.payload == "(he1 0.5)");
  CHECK(r.consumed == 13);
}

TEST_CASE("need more bytes reports what it took", "[unit][framing]") {
  const std::string f = encode_frame("hello");
  FrameDecoder d;
  auto r = d.feed(f.substr(0, 2));
  CHECK(r.status == FrameStatus::need_more);
  CHECK(r.consumed == 2);
  r = d.feed(f.substr(2, 4));
  CHECK(r.status == FrameStatus::need_more);
  CHECK(r.consumed == 4);
  r = d.feed(f.substr(6) + "rest");
  REQUIRE(r.status == FrameStatus::complete);
  CHECK(r.consumed == 3);
  CHECK(r.payload == "hello");
  CHECK(d.feed("").status == FrameStatus::need_more);
}

TEST_CASE("a length above the cap is refused before allocating, and stays refused", "[unit][framing]") {
  FrameDecoder d;  // 1 MiB
  CHECK(d.max_payload() == 1u << 20);
  auto r = d.feed(std::string("\xff\xff\xff\xff" "abc", 7));
  REQUIRE(r.status == FrameStatus::bad);
  CHECK(r.consumed == 4);
  CHECK_THAT(r.reason, Catch::Contains("4294967295") && Catch::Contains("1048576"));
  CHECK(d.feed("abc").status == FrameStatus::bad);
  d.reset();
  CHECK(d.feed(encode_frame("ok")).status == FrameStatus::complete);

  // exactly at the cap is fine, one above is not
  FrameDecoder small(10);
  CHECK(small.feed(encode_frame(std::string(10, 'a'))).status == FrameStatus::complete);
  auto over = small.feed(std::string("\x00\x00\x00\x0b", 4));
  CHECK(over.status == FrameStatus::bad);
  CHECK_THAT(over.reason, Catch::Contains("11") && Catch::Contains("cap of 10"));
}

TEST_CASE("a payload split across chunks is copied once and stays valid until the next feed", "[unit][framing]") {
  const std::string payload(5000, 'q');
  const std::string f = encode_frame(payload);
  FrameDecoder d;
  REQUIRE(d.feed(std::string_view(f).substr(0, 1000)).status == FrameStatus::need_more);
  std::string tail = f.substr(1000);
  auto r = d.feed(tail);
  REQUIRE(r.status == FrameStatus::complete);
  tail.assign(tail.size(), 'z');  // the payload does not point into the caller's chunk
  CHECK(r.payload == payload);
}
