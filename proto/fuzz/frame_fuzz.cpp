// libFuzzer target: the frame decoder on arbitrary bytes fed in chunks the input chooses,
// checked against a straightforward whole-buffer decoder.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "proto/framing.hpp"

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gs::proto;
  if (size < 2) return 0;
  // byte 0: the cap (small caps reach the refusal path); byte 1: the chunking
  const std::size_t cap = data[0] < 128 ? data[0] * 64u : kDefaultMaxFrame;
  const std::size_t step = 1 + data[1] % 97;
  const std::string_view stream(reinterpret_cast<const char*>(data) + 2, size - 2);

  // reference: walk the whole buffer
  std::vector<std::string> expected;
  bool expect_bad = false;
  for (std::size_t pos = 0; pos + 4 <= stream.size();) {
    const auto b = [&](std::size_t i) { return static_cast<std::size_t>(static_cast<unsigned char>(stream[pos + i])); };
    const std::size_t len = (b(0) << 24) | (b(1) << 16) | (b(2) << 8) | b(3);
    if (len > cap) {
      expect_bad = true;
      break;
    }
    if (pos + 4 + len > stream.size()) break;
    expected.emplace_back(stream.substr(pos + 4, len));
    pos += 4 + len;
  }

  // the decoder, fed in chunks of varying size
  FrameDecoder d(cap);
  std::vector<std::string> got;
  bool bad = false;
  for (std::size_t pos = 0, k = 0; pos < stream.size() && !bad; ++k) {
    std::string_view chunk = stream.substr(pos, step + (k * 7) % 13);
    pos += chunk.size();
    while (!chunk.empty()) {
      const FrameResult r = d.feed(chunk);
      require(r.consumed <= chunk.size());
      chunk.remove_prefix(r.consumed);
      if (r.status == FrameStatus::bad) {
        require(!r.reason.empty());
        bad = true;
        break;
      }
      if (r.status == FrameStatus::complete) {
        got.emplace_back(r.payload);
      } else {
        require(chunk.empty());
      }
    }
  }
  require(bad == expect_bad);
  require(got == expected);
  return 0;
}
