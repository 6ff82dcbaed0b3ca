#include "reasoner/monitor_checkpoint.h"

#include <cstdint>

#include "absl/strings/str_cat.h"

namespace qstrr::reasoner {
namespace {

// "QMC" and the format's version: bump it when the layout changes.
constexpr absl::string_view kMagic = "QMC\x01";

class Writer {
 public:
  void Unsigned(std::uint64_t v) {
    while (v >= 0x80) {
      out_.push_back(static_cast<char>(v | 0x80));
      v >>= 7;
    }
    out_.push_back(static_cast<char>(v));
  }
  void Signed(std::int64_t v) {  // zigzag: small magnitudes stay short
    Unsigned((static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63));
  }
  void String(const std::string& s) {
    Unsigned(s.size());
    out_ += s;
  }
  std::string& out() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(absl::string_view in) : in_(in) {}
  bool Unsigned(std::uint64_t* v) {
    *v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (pos_ >= in_.size()) return false;
      const auto byte = static_cast<std::uint8_t>(in_[pos_++]);
      *v |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
      if ((byte & 0x80) == 0) return true;
    }
    return false;
  }
  bool Signed(std::int64_t* v) {
    std::uint64_t u;
    if (!Unsigned(&u)) return false;
    *v = static_cast<std::int64_t>((u >> 1) ^ (~(u & 1) + 1));
    return true;
  }
  bool Count(std::size_t* n) {  // a count of items of at least one byte each
    std::uint64_t u;
    if (!Unsigned(&u) || u > in_.size() - pos_) return false;
    *n = static_cast<std::size_t>(u);
    return true;
  }
  bool String(std::string* s) {
    std::size_t n;
    if (!Count(&n)) return false;
    s->assign(in_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  bool Relation(geometry::Rcc8* r) {
    std::uint64_t u;
    if (!Unsigned(&u) || u >= geometry::kAllRcc8.size()) return false;
    *r = geometry::kAllRcc8[u];
    return true;
  }
  std::size_t pos() const { return pos_; }
  bool done() const { return pos_ == in_.size(); }

 private:
  absl::string_view in_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string EncodeCheckpoint(const MonitorCheckpoint& c) {
  Writer w;
  w.out() = std::string(kMagic);
  w.Signed(c.horizon);
  w.Unsigned(c.entities.size());
  for (const auto& e : c.entities) {
    w.String(e.id);
    w.Unsigned((e.sampled ? 1 : 0) | (e.has_joint_values ? 2 : 0));
    w.Signed(e.newest_sample);
    w.Signed(e.newest_joint_value);
    w.Signed(e.followed_to);
  }
  w.Unsigned(c.pairs.size());
  for (const auto& p : c.pairs) {
    w.String(p.a);
    w.String(p.b);
    w.Signed(p.frontier);
    w.Unsigned(static_cast<std::uint64_t>(p.current));
    w.Unsigned(p.log.size());
    for (const auto& [t, r] : p.log) {
      w.Signed(t);
      w.Unsigned(static_cast<std::uint64_t>(r));
    }
  }
  return std::move(w.out());
}

absl::StatusOr<MonitorCheckpoint> DecodeCheckpoint(absl::string_view bytes) {
  if (bytes.substr(0, kMagic.size()) != kMagic) {
    return absl::InvalidArgumentError("not a monitor checkpoint of this version");
  }
  Reader r(bytes.substr(kMagic.size()));
  MonitorCheckpoint c;
  auto bad = [&](absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat("monitor checkpoint: ", what, " at byte ",
                                                   kMagic.size() + r.pos(), " is cut or wrong"));
  };
  std::size_t n;
  if (!r.Signed(&c.horizon)) return bad("the horizon");
  if (!r.Count(&n)) return bad("the entity count");
  c.entities.resize(n);
  for (auto& e : c.entities) {
    std::uint64_t flags;
    if (!r.String(&e.id) || !r.Unsigned(&flags) || !r.Signed(&e.newest_sample) ||
        !r.Signed(&e.newest_joint_value) || !r.Signed(&e.followed_to)) {
      return bad("an entity");
    }
    e.sampled = flags & 1;
    e.has_joint_values = flags & 2;
  }
  if (!r.Count(&n)) return bad("the pair count");
  c.pairs.resize(n);
  for (auto& p : c.pairs) {
    std::size_t entries;
    if (!r.String(&p.a) || !r.String(&p.b) || !r.Signed(&p.frontier) ||
        !r.Relation(&p.current) || !r.Count(&entries)) {
      return bad("a pair");
    }
    p.log.resize(entries);
    for (auto& [t, rel] : p.log) {
      if (!r.Signed(&t) || !r.Relation(&rel)) return bad("a pair's log");
    }
  }
  if (!r.done()) return bad("the end");
  return c;
}

}  // namespace qstrr::reasoner
