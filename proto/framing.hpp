// Length-prefix framing, both rcssserver3d ports and the cluster links: each message is a 4-byte
// unsigned big-endian length followed by that many payload bytes. The decoder refuses a length
// above its cap before allocating anything (the real server trusts any length; we do not).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace gs::proto {

/// The default cap on one frame's payload: 1 MiB.
inline constexpr std::size_t kDefaultMaxFrame = std::size_t{1} << 20;

/// Returns the frame of `payload`: its 4-byte big-endian length, then the payload.
/// Throws std::length_error when the payload does not fit a 32-bit length.
[[nodiscard]] std::string encode_frame(std::string_view payload);
/// Appends the frame of `payload` to `out`; throws like encode_frame.
void append_frame(std::string& out, std::string_view payload);

/// What FrameDecoder::feed found.
enum class FrameStatus {
  complete,   ///< one whole frame is available in `payload`
  need_more,  ///< every byte given was taken; the frame is not complete yet
  bad,        ///< the stream is unusable (see `reason`); the decoder stays bad until reset()
};

/// The answer of one FrameDecoder::feed call.
struct FrameResult {
  FrameStatus status = FrameStatus::need_more;
  std::size_t consumed = 0;  ///< bytes of the given chunk taken; pass the rest to the next call
  std::string_view payload;  ///< the payload when complete; valid until the next feed or reset
  std::string reason;        ///< why the stream is bad (e.g. the length and the cap)
};

/// An incremental decoder over a byte stream: feed it chunks of any size, as they arrive.
/// Each call takes bytes up to the end of at most one frame, so a caller loops while bytes
/// remain: `while (!chunk.empty()) { auto r = d.feed(chunk); chunk.remove_prefix(r.consumed); ...}`.
/// A frame that arrives whole in one chunk is returned as a view into that chunk, without a copy.
class FrameDecoder {
 public:
  /// @param max_payload the largest payload accepted, bytes; a larger length prefix is bad.
  explicit FrameDecoder(std::size_t max_payload = kDefaultMaxFrame) : max_payload_(max_payload) {}

  /// Takes bytes from `chunk` (see the class comment). Never throws on bad input.
  /// @returns complete with the payload, need_more, or bad with the reason.
  [[nodiscard]] FrameResult feed(std::string_view chunk);

  /// Forgets any partial frame and a bad state.
  void reset();

  /// The payload cap in bytes.
  [[nodiscard]] std::size_t max_payload() const { return max_payload_; }

 private:
  std::size_t max_payload_;
  std::array<char, 4> header_{};
  std::size_t header_have_ = 0;
  bool have_length_ = false;
  std::size_t length_ = 0;
  std::string body_;  // the partial payload of a frame split across chunks
  bool bad_ = false;
  std::string bad_reason_;
};

}  // namespace gs::proto
