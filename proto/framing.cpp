#include "proto/framing.hpp"

#include <algorithm>
#include <stdexcept>

namespace gs::proto {

void append_frame(std::string& out, std::string_view payload) {
  if (payload.size() > UINT32_MAX) {
    throw std::length_error("append_frame: payload of " + std::to_string(payload.size()) +
                            " bytes does not fit a 32-bit length");
  }
  const auto n = static_cast<std::uint32_t>(payload.size());
  out.push_back(static_cast<char>((n >> 24) & 0xff));
  out.push_back(static_cast<char>((n >> 16) & 0xff));
  out.push_back(static_cast<char>((n >> 8) & 0xff));
  out.push_back(static_cast<char>(n & 0xff));
  out.append(payload);
}

std::string encode_frame(std::string_view payload) {
  std::string out;
  out.reserve(payload.size() + 4);
  append_frame(out, payload);
  return out;
}

void FrameDecoder::reset() {
  header_have_ = 0;
  have_length_ = false;
  length_ = 0;
  body_.clear();
  bad_ = false;
  bad_reason_.clear();
}

FrameResult FrameDecoder::feed(std::string_view chunk) {
  FrameResult r;
  if (bad_) {
    r.status = FrameStatus::bad;
    r.reason = bad_reason_;
    return r;
  }

  // the length prefix, possibly split across chunks
  std::size_t used = 0;
  if (!have_length_) {
    while (header_have_ < 4 && used < chunk.size()) header_[header_have_++] = chunk[used++];
    if (header_have_ < 4) {
      r.consumed = used;
      return r;
    }
    const auto b = [this](int i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(header_[i])); };
    length_ = (b(0) << 24) | (b(1) << 16) | (b(2) << 8) | b(3);
    // refuse an oversized frame before allocating for it
    if (length_ > max_payload_) {
      bad_ = true;
      bad_reason_ = "frame length " + std::to_string(length_) + " is above the cap of " +
                    std::to_string(max_payload_) + " bytes";
      r.status = FrameStatus::bad;
      r.consumed = used;
      r.reason = bad_reason_;
      return r;
    }
    have_length_ = true;
    body_.clear();
  }

  // a whole payload in this chunk: hand out a view, no copy
  const std::size_t rest = chunk.size() - used;
  if (body_.empty() && rest >= length_) {
    r.status = FrameStatus::complete;
    r.payload = chunk.substr(used, length_);
    r.consumed = used + length_;
    header_have_ = 0;
    have_length_ = false;
    return r;
  }

  // otherwise collect the payload across chunks
  if (body_.capacity() < length_) body_.reserve(length_);
  const std::size_t take = std::min(length_ - body_.size(), rest);
  body_.append(chunk.substr(used, take));
  used += take;
  r.consumed = used;
  if (body_.size() == length_) {
    r.status = FrameStatus::complete;
    r.payload = body_;
    header_have_ = 0;
    have_length_ = false;
  }
  return r;
}

}  // namespace gs::proto
