#include "storage/codec.h"

#include <cstdint>
#include <cstring>
#include <optional>
#include <type_traits>
#include <variant>

#include "absl/base/config.h"
#include "absl/status/status.h"

namespace qstrr::storage {
namespace {

using namespace ontology;  // NOLINT: the codec names every instance type

static_assert(ABSL_IS_LITTLE_ENDIAN, "the codec writes the host's little-endian layout");

constexpr uint8_t kFormat = 1;

class Writer {
 public:
  template <typename T>
  void Put(T value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void Put(const Vec3& v) { Put(v.x), Put(v.y), Put(v.z); }
  void Put(const Pose& p) {
    Put(p.position);
    Put(p.orientation.w), Put(p.orientation.x), Put(p.orientation.y), Put(p.orientation.z);
  }
  void Put(const std::string& s) {
    Put<uint32_t>(s.size());
    out_.append(s);
  }
  template <typename T>
  void PutArray(const std::vector<T>& values) {
    Put<uint64_t>(values.size());
    out_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  void PutFloats(const std::vector<double>& values) {
    Put<uint64_t>(values.size());
    for (double v : values) Put(static_cast<float>(v));
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(absl::string_view in) : in_(in) {}

  template <typename T>
  bool Get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (in_.size() < sizeof(T)) return false;
    std::memcpy(&value, in_.data(), sizeof(T));
    in_.remove_prefix(sizeof(T));
    return true;
  }
  bool Get(Vec3& v) { return Get(v.x) && Get(v.y) && Get(v.z); }
  bool Get(Pose& p) {
    return Get(p.position) && Get(p.orientation.w) && Get(p.orientation.x) &&
           Get(p.orientation.y) && Get(p.orientation.z);
  }
  bool Get(std::string& s) {
    uint32_t n;
    if (!Get(n) || in_.size() < n) return false;
    s.assign(in_.data(), n);
    in_.remove_prefix(n);
    return true;
  }
  template <typename T>
  bool GetArray(std::vector<T>& values) {
    uint64_t n;
    if (!Get(n) || n > in_.size() / sizeof(T)) return false;
    values.resize(n);
    std::memcpy(values.data(), in_.data(), n * sizeof(T));
    in_.remove_prefix(n * sizeof(T));
    return true;
  }
  bool GetFloats(std::vector<double>& values) {
    uint64_t n;
    if (!Get(n) || n > in_.size() / sizeof(float)) return false;
    values.resize(n);
    for (double& v : values) {
      float f;
      Get(f);
      v = f;
    }
    return true;
  }
  bool done() const { return in_.empty(); }

 private:
  absl::string_view in_;
};

struct ShapeWriter {
  Writer& w;
  void operator()(const std::monostate&) {}
  void operator()(const MeshShape& m) {
    w.Put<uint8_t>(m.single_precision);
    if (m.single_precision) {
      w.PutFloats(m.vertices);
    } else {
      w.PutArray(m.vertices);
    }
    w.PutArray(m.indices);
  }
  void operator()(const BoxShape& b) { w.Put(b.min), w.Put(b.max); }
  void operator()(const OrientedBoxShape& b) { w.Put(b.center), w.Put(b.half_extents); }
  void operator()(const ConvexHullShape& h) { w.PutArray(h.points); }
  void operator()(const ExtrudedPolygonShape& e) {
    w.Put(e.z_min), w.Put(e.z_max);
    w.Put<uint32_t>(e.polygons.size());
    for (const auto& p : e.polygons) {
      w.PutArray(p.outer.xy);
      w.Put<uint32_t>(p.holes.size());
      for (const auto& h : p.holes) w.PutArray(h.xy);
    }
  }
  void operator()(const FrustumShape& f) {
    w.Put(f.apex), w.Put(f.horizontal_fov), w.Put(f.vertical_fov), w.Put(f.near), w.Put(f.far);
    // Tag 7 (a frustum with its sensor's resolution) adds the two counts.
    if (f.horizontal_pixels != 0) w.Put(f.horizontal_pixels), w.Put(f.vertical_pixels);
  }
};

bool ReadShape(Reader& r, uint8_t tag, Shape& shape) {
  switch (tag) {
    case 0:
      shape = std::monostate{};
      return true;
    case 1: {
      MeshShape m;
      uint8_t single;
      if (!r.Get(single)) return false;
      m.single_precision = single != 0;
      bool ok = m.single_precision ? r.GetFloats(m.vertices) : r.GetArray(m.vertices);
      if (!ok || !r.GetArray(m.indices)) return false;
      shape = std::move(m);
      return true;
    }
    case 2: {
      BoxShape b;
      if (!r.Get(b.min) || !r.Get(b.max)) return false;
      shape = b;
      return true;
    }
    case 3: {
      OrientedBoxShape b;
      if (!r.Get(b.center) || !r.Get(b.half_extents)) return false;
      shape = b;
      return true;
    }
    case 4: {
      ConvexHullShape h;
      if (!r.GetArray(h.points)) return false;
      shape = std::move(h);
      return true;
    }
    case 5: {
      ExtrudedPolygonShape e;
      uint32_t n;
      if (!r.Get(e.z_min) || !r.Get(e.z_max) || !r.Get(n)) return false;
      for (uint32_t i = 0; i < n; ++i) {
        PolygonWithHoles p;
        uint32_t holes;
        if (!r.GetArray(p.outer.xy) || !r.Get(holes)) return false;
        for (uint32_t k = 0; k < holes; ++k) {
          Ring ring;
          if (!r.GetArray(ring.xy)) return false;
          p.holes.push_back(std::move(ring));
        }
        e.polygons.push_back(std::move(p));
      }
      shape = std::move(e);
      return true;
    }
    case 6:
    case 7: {
      FrustumShape f;
      if (!r.Get(f.apex) || !r.Get(f.horizontal_fov) || !r.Get(f.vertical_fov) || !r.Get(f.near) ||
          !r.Get(f.far)) {
        return false;
      }
      if (tag == 7 && (!r.Get(f.horizontal_pixels) || !r.Get(f.vertical_pixels))) return false;
      shape = f;
      return true;
    }
    default:
      return false;
  }
}

template <typename T>
void PutOptional(Writer& w, const std::optional<T>& v) {
  w.Put<uint8_t>(v.has_value());
  if (v) w.Put(*v);
}

template <typename T>
bool GetOptional(Reader& r, std::optional<T>& v) {
  uint8_t present;
  if (!r.Get(present)) return false;
  if (!present) return true;
  T value;
  if (!r.Get(value)) return false;
  v = value;
  return true;
}

}  // namespace

std::string EncodeShape(const Shape& shape) {
  Writer w;
  w.Put(kFormat);
  // The variant's index, but 7 for a frustum with its sensor's resolution (6 without: what was
  // stored before the resolution existed reads the same).
  const auto* f = std::get_if<FrustumShape>(&shape);
  w.Put<uint8_t>(f != nullptr && f->horizontal_pixels != 0 ? 7 : shape.index());
  std::visit(ShapeWriter{w}, shape);
  return w.Take();
}

absl::StatusOr<Shape> DecodeShape(absl::string_view bytes) {
  Reader r(bytes);
  uint8_t format, tag;
  Shape shape;
  if (!r.Get(format) || format != kFormat || !r.Get(tag) || !ReadShape(r, tag, shape) ||
      !r.done()) {
    return absl::DataLossError("a stored shape could not be decoded");
  }
  return shape;
}

std::string EncodeAttributes(const PhysicalAttributes& a) {
  Writer w;
  w.Put(kFormat);
  PutOptional(w, a.mass);
  PutOptional(w, a.center_of_mass);
  w.PutArray(a.inertia);
  w.Put(a.material);
  PutOptional(w, a.friction);
  PutOptional(w, a.restitution);
  // Only when set: what was stored before it existed reads the same.
  if (a.opaque) PutOptional(w, a.opaque);
  return w.Take();
}

absl::StatusOr<PhysicalAttributes> DecodeAttributes(absl::string_view bytes) {
  Reader r(bytes);
  uint8_t format;
  PhysicalAttributes a;
  if (!r.Get(format) || format != kFormat || !GetOptional(r, a.mass) ||
      !GetOptional(r, a.center_of_mass) || !r.GetArray(a.inertia) || !r.Get(a.material) ||
      !GetOptional(r, a.friction) || !GetOptional(r, a.restitution) ||
      (!r.done() && !GetOptional(r, a.opaque)) || !r.done()) {
    return absl::DataLossError("stored physical attributes could not be decoded");
  }
  return a;
}

std::string EncodePose(const ontology::Pose& p) {
  Writer w;
  w.Put(kFormat);
  for (double v : {p.position.x, p.position.y, p.position.z, p.orientation.w, p.orientation.x,
                   p.orientation.y, p.orientation.z}) {
    w.Put(v);
  }
  return w.Take();
}

absl::StatusOr<ontology::Pose> DecodePose(absl::string_view bytes) {
  Reader r(bytes);
  uint8_t format;
  ontology::Pose p;
  if (!r.Get(format) || format != kFormat || !r.Get(p.position.x) || !r.Get(p.position.y) ||
      !r.Get(p.position.z) || !r.Get(p.orientation.w) || !r.Get(p.orientation.x) ||
      !r.Get(p.orientation.y) || !r.Get(p.orientation.z) || !r.done()) {
    return absl::DataLossError("a stored pose could not be decoded");
  }
  return p;
}

}  // namespace qstrr::storage
