// Formatting of proto/agent_messages.hpp's Perception, byte for byte as rcssserver3d writes it.
#include "proto/agent_messages.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>

#include "proto/detail/fields.hpp"
#include "proto/units.hpp"

namespace gs::proto {

namespace {

// Appends to a string by writing into its own bytes through a pointer, growing it a chunk at a
// time; the destructor cuts the string back to what was written.
// NOTE: a perception is ~600 small pieces (names, literals, numbers); std::string appends
// cost a call and a capacity check each, and were as costly as the numbers themselves.
class Writer {
 public:
  explicit Writer(std::string& out) : out_(out) { grow(out.size(), 0); }
  ~Writer() {
    if (!synced_) out_.resize(used());
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  template <std::size_t N>
  void lit(const char (&s)[N]) {
    ensure(N - 1);
    std::memcpy(p_, s, N - 1);
    p_ += N - 1;
  }
  void text(std::string_view s) {
    ensure(s.size());
    if (!s.empty()) std::memcpy(p_, s.data(), s.size());
    p_ += s.size();
  }
  void ch(char c) {
    ensure(1);
    *p_++ = c;
  }
  void fixed2(double v) {
    ensure(detail::kFixed2FastMax);
    if (char* end = detail::write_fixed2(p_, v)) {
      p_ = end;
      return;
    }
    // huge, nan or inf: rare; through the string
    sync();
    detail::append_fixed2(out_, v);
    resume();
  }
  void integer(long long v) {
    ensure(24);  // 20 digits and a sign
    p_ = std::to_chars(p_, p_ + 24, v).ptr;
  }
  void sexp(const SexpTree& t) {
    sync();
    print_sexp(t, out_);
    resume();
  }

 private:
  static constexpr std::size_t kChunk = 1024;

  std::size_t used() const { return static_cast<std::size_t>(p_ - out_.data()); }
  void ensure(std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) < n) grow(used(), n);
  }
  // the string's bytes from `at` on become writable: at least n of them, usually a chunk
  void grow(std::size_t at, std::size_t n) {
    out_.resize(at + std::max(n, kChunk));
    p_ = out_.data() + at;
    end_ = out_.data() + out_.size();
  }
  // before and after appending through the string itself (if that throws, its text stays)
  void sync() {
    out_.resize(used());
    synced_ = true;
  }
  void resume() {
    grow(out_.size(), 0);
    synced_ = false;
  }

  std::string& out_;
  char* p_ = nullptr;
  char* end_ = nullptr;
  bool synced_ = false;
};

void append_vec3_fixed2(Writer& out, const Vec3& v) {
  out.fixed2(v[0]);
  out.ch(' ');
  out.fixed2(v[1]);
  out.ch(' ');
  out.fixed2(v[2]);
}

void append_polar(Writer& out, const Polar& p) {
  out.lit("(pol ");
  out.fixed2(p.distance);
  out.ch(' ');
  out.fixed2(rad_to_deg(p.theta));
  out.ch(' ');
  out.fixed2(rad_to_deg(p.phi));
  out.ch(')');
}

void append_object(Writer& out, const SeenObject& o) {
  out.ch('(');
  out.text(o.name);
  out.ch(' ');
  append_polar(out, o.pol);
  out.ch(')');
}

void append_see(Writer& out, const Vision& v) {
  out.lit("(See");
  for (const auto& o : v.objects) {
    out.ch(' ');
    append_object(out, o);
  }
  for (const auto& p : v.players) {
    // NOTE: a P without (team T) parses with an empty team; `(team )` would not parse again
    out.lit(" (P");
    if (!p.team.empty()) {
      out.lit(" (team ");
      out.text(p.team);
      out.ch(')');
    }
    if (p.id) {
      out.lit(" (id ");
      out.integer(*p.id);
      out.ch(')');
    }
    for (const auto& part : p.parts) {
      out.ch(' ');
      append_object(out, part);
    }
    out.ch(')');
  }
  if (v.mypos) {
    out.lit(" (mypos ");
    append_vec3_fixed2(out, *v.mypos);
    out.ch(')');
  }
  if (v.myorien) {
    out.lit(" (myorien ");
    out.fixed2(rad_to_deg(*v.myorien));
    out.ch(')');
  }
  if (v.ballpos) {
    out.lit(" (ballpos ");
    append_vec3_fixed2(out, *v.ballpos);
    out.ch(')');
  }
  for (const auto& l : v.lines) {
    out.lit(" (L ");
    append_polar(out, l.begin);
    out.ch(' ');
    append_polar(out, l.end);
    out.ch(')');
  }
  for (const auto& u : v.unknown) {
    out.ch(' ');
    out.sexp(u);
  }
  out.ch(')');
}

void append_frp(Writer& out, const ForceResistance& f) {
  out.lit("(FRP (n ");
  out.text(f.name);
  out.lit(") (c ");
  append_vec3_fixed2(out, f.centre);
  out.lit(") (f ");
  append_vec3_fixed2(out, f.force);
  out.lit("))");
}

// NOTE: the server writes perceptors in its scene-graph order: a foot's FRP sits just before the
// joint below it (the ankle roll, or the toe joint for the toe FRP of type 4); See follows the
// neck's hj2 because the camera is in the head.
std::string_view frp_anchor_joint(std::string_view frp) {
  if (frp == "lf") return "llj6";
  if (frp == "rf") return "rlj6";
  if (frp == "lf1") return "llj7";
  if (frp == "rf1") return "rlj7";
  return {};
}

}  // namespace

void format_perception(const Perception& p, std::string& text) {
  Writer out(text);
  // time and game state
  if (p.time) {
    out.lit("(time (now ");
    out.fixed2(*p.time);
    out.lit("))");
  }
  if (p.game) {
    const GameState& g = *p.game;
    out.lit("(GS ");
    if (g.unum) {
      out.lit("(unum ");
      out.integer(*g.unum);
      out.lit(") ");
    }
    if (g.team) {
      if (*g.team == Side::left) {
        out.lit("(team left) ");
      } else {
        out.lit("(team right) ");
      }
    }
    out.lit("(sl ");
    out.integer(g.score_left);
    out.lit(") (sr ");
    out.integer(g.score_right);
    out.lit(") (t ");
    out.fixed2(g.game_time);
    out.lit(") (pm ");
    out.text(g.play_mode);
    out.lit("))");
  }
  // NOTE: no recording holds a hear; it is placed with the other agent-wide perceptors.
  for (const auto& h : p.hears) {
    out.lit("(hear ");
    if (h.team) {
      out.text(*h.team);
      out.ch(' ');
    }
    out.fixed2(h.time);
    out.ch(' ');
    if (h.self) {
      out.lit("self");
    } else {
      out.fixed2(rad_to_deg(h.direction));
    }
    out.ch(' ');
    out.text(h.message);
    out.ch(')');
  }
  // inertial sensors
  for (const auto& g : p.gyros) {
    out.lit("(GYR (n ");
    out.text(g.name);
    out.lit(") (rt ");
    append_vec3_fixed2(out, {rad_to_deg(g.rate[0]), rad_to_deg(g.rate[1]), rad_to_deg(g.rate[2])});
    out.lit("))");
  }
  for (const auto& a : p.accels) {
    out.lit("(ACC (n ");
    out.text(a.name);
    out.lit(") (a ");
    append_vec3_fixed2(out, a.accel);
    out.lit("))");
  }
  // joints, with FRPs and See in their scene-graph places
  std::size_t frp_done = 0;  // bit i: frps[i] written (at most 64 tracked)
  bool see_done = !p.vision.has_value();
  for (const auto& j : p.joints) {
    for (std::size_t i = 0; i < p.frps.size() && i < 64; ++i) {
      if (!(frp_done & (std::size_t{1} << i)) && frp_anchor_joint(p.frps[i].name) == j.name) {
        append_frp(out, p.frps[i]);
        frp_done |= std::size_t{1} << i;
      }
    }
    out.lit("(HJ (n ");
    out.text(j.name);
    out.lit(") (ax ");
    out.fixed2(rad_to_deg(j.angle));
    out.lit("))");
    if (!see_done && j.name == "hj2") {
      append_see(out, *p.vision);
      see_done = true;
    }
  }
  for (std::size_t i = 0; i < p.frps.size(); ++i) {
    if (i >= 64 || !(frp_done & (std::size_t{1} << i))) append_frp(out, p.frps[i]);
  }
  if (!see_done) append_see(out, *p.vision);
  for (const auto& u : p.unknown) out.sexp(u);
}

std::string format_perception(const Perception& p) {
  std::string out;
  out.reserve(2048);
  format_perception(p, out);
  return out;
}

}  // namespace gs::proto
