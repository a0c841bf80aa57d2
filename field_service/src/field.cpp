#include "swarm/field/field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace swarm::field {

namespace {

Vec3 planar(const Vec3& r) { return Vec3(r.x(), r.y(), 0.0); }

// z = w_x (x - x0)^2 + w_y (y - y0)^2 + offset.
class BowlField final : public Field {
 public:
  explicit BowlField(const FieldSpec& s)
      : c_(planar(s.center)), w_(s.weights.x(), s.weights.y(), 0.0), offset_(s.offset) {}
  double value(const Vec3& r) const override {
    const Vec3 d = planar(r) - c_;
    return w_.x() * d.x() * d.x() + w_.y() * d.y() * d.y() + offset_;
  }
  Vec3 gradient(const Vec3& r) const override {
    const Vec3 d = planar(r) - c_;
    return Vec3(2.0 * w_.x() * d.x(), 2.0 * w_.y() * d.y(), 0.0);
  }
  int dims() const override { return 2; }
  std::vector<Source> minima() const override { return {Source{c_, offset_}}; }
  std::string kind() const override { return "bowl"; }

 private:
  Vec3 c_, w_;
  double offset_;
};

// reading = max (1 - 1 / (1 + d^2 / h^2)) = max d^2 / (d^2 + h^2).
class LightField final : public Field {
 public:
  explicit LightField(const FieldSpec& s) : c_(planar(s.light_source)), h2_(s.scale * s.scale), max_(s.max_reading) {}
  double value(const Vec3& r) const override {
    const double d2 = (planar(r) - c_).squaredNorm();
    return max_ * d2 / (d2 + h2_);
  }
  Vec3 gradient(const Vec3& r) const override {
    const Vec3 d = planar(r) - c_;
    const double d2 = d.squaredNorm();
    const double den = d2 + h2_;
    return (2.0 * max_ * h2_ / (den * den)) * d;
  }
  int dims() const override { return 2; }
  std::vector<Source> minima() const override { return {Source{c_, 0.0}}; }
  std::string kind() const override { return "light"; }
  std::pair<double, double> reading_range() const override { return {0.0, max_}; }

 private:
  Vec3 c_;
  double h2_, max_;
};

// z = base - sum_i A_i exp(-|r - s_i|^2 / (2 spread_i^2)).
class PlumeField final : public Field {
 public:
  explicit PlumeField(const FieldSpec& s) : base_(s.base) {
    for (auto p : s.sources) {
      p.position = planar(p.position);
      sources_.push_back(p);
    }
  }
  double value(const Vec3& r) const override {
    const Vec3 q = planar(r);
    double z = base_;
    for (const auto& s : sources_)
      z -= s.amplitude * std::exp(-(q - s.position).squaredNorm() / (2.0 * s.spread * s.spread));
    return z;
  }
  Vec3 gradient(const Vec3& r) const override {
    const Vec3 q = planar(r);
    Vec3 g = Vec3::Zero();
    for (const auto& s : sources_) {
      const double v2 = s.spread * s.spread;
      const Vec3 d = q - s.position;
      g += (s.amplitude / v2) * std::exp(-d.squaredNorm() / (2.0 * v2)) * d;
    }
    return g;
  }
  int dims() const override { return 2; }
  // Each source's well, refined by a few damped Newton-free gradient steps so that the
  // reported point is the local minimum even where plumes overlap (it moves little).
  std::vector<Source> minima() const override {
    std::vector<Source> out;
    for (const auto& s : sources_) {
      Vec3 p = s.position;
      const double lr = s.spread * s.spread / (2.0 * std::max(s.amplitude, 1e-12));
      for (int i = 0; i < 500; ++i) {
        const Vec3 g = gradient(p);
        if (g.norm() < 1e-12) break;
        p -= lr * g;
      }
      if (value(p) > value(s.position)) p = s.position;  // never report a worse point
      out.push_back(Source{p, value(p)});
    }
    return out;
  }
  std::string kind() const override { return "plume"; }

 private:
  double base_;
  std::vector<PlumeSource> sources_;
};

// z = level ((x - cx)^2 + (y - cy)^2) / radius^2. Minimum set: the axis {x = cx, y = cy};
// minima() reports the axis point at the centre's height.
class CylinderField final : public Field {
 public:
  explicit CylinderField(const FieldSpec& s) : c_(s.center), k_(s.level / (s.radius * s.radius)) {}
  double value(const Vec3& r) const override {
    const Vec3 d = r - c_;
    return k_ * (d.x() * d.x() + d.y() * d.y());
  }
  Vec3 gradient(const Vec3& r) const override {
    const Vec3 d = r - c_;
    return Vec3(2.0 * k_ * d.x(), 2.0 * k_ * d.y(), 0.0);
  }
  int dims() const override { return 3; }
  std::vector<Source> minima() const override { return {Source{c_, 0.0}}; }
  using Field::distance_to_minimum;
  double distance_to_minimum(const Vec3& r, const std::vector<Source>&) const override {
    const Vec3 d = r - c_;
    return std::hypot(d.x(), d.y());
  }
  std::string kind() const override { return "cylinder3d"; }

 private:
  Vec3 c_;
  double k_;
};

// z = level sum_k ((r_k - c_k) / a_k)^2.
class EllipsoidField final : public Field {
 public:
  explicit EllipsoidField(const FieldSpec& s)
      : c_(s.center), k_(s.level * s.semi_axes.cwiseProduct(s.semi_axes).cwiseInverse()) {}
  double value(const Vec3& r) const override {
    const Vec3 d = r - c_;
    return k_.dot(d.cwiseProduct(d));
  }
  Vec3 gradient(const Vec3& r) const override { return 2.0 * k_.cwiseProduct(r - c_); }
  int dims() const override { return 3; }
  std::vector<Source> minima() const override { return {Source{c_, 0.0}}; }
  std::string kind() const override { return "ellipsoid3d"; }

 private:
  Vec3 c_, k_;
};

void require_positive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("field: ") + what + " must be positive");
}

}  // namespace

double Field::distance_to_minimum(const Vec3& r, const std::vector<Source>& minima) const {
  double best = std::numeric_limits<double>::infinity();
  const Vec3 q = dims() == 2 ? planar(r) : r;
  for (const auto& m : minima) {
    const Vec3 p = dims() == 2 ? planar(m.position) : m.position;
    best = std::min(best, (q - p).norm());
  }
  return best;
}

std::pair<double, double> Field::reading_range() const {
  const double inf = std::numeric_limits<double>::infinity();
  return {-inf, inf};
}

double Field::z_min() const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& m : minima()) best = std::min(best, m.value);
  return best;
}

const std::vector<std::string>& field_kinds() {
  static const std::vector<std::string> kinds = {"bowl", "light", "plume", "cylinder3d", "ellipsoid3d"};
  return kinds;
}

const char* to_string(FieldKind k) {
  const auto i = static_cast<std::size_t>(k);
  return i < field_kinds().size() ? field_kinds()[i].c_str() : "?";
}

std::optional<FieldKind> parse_field_kind(std::string_view word) {
  for (std::size_t i = 0; i < field_kinds().size(); ++i)
    if (word == field_kinds()[i]) return static_cast<FieldKind>(i);
  return std::nullopt;
}

int dims_of(FieldKind k) { return k == FieldKind::cylinder3d || k == FieldKind::ellipsoid3d ? 3 : 2; }

FieldSpec default_field_spec(FieldKind kind) {
  FieldSpec s;
  s.kind = kind;
  if (dims_of(kind) == 3) s.center = Vec3::Zero();
  return s;
}

std::unique_ptr<Field> make_field(const FieldSpec& s) {
  if (s.kind == FieldKind::bowl) {
    if (s.weights.x() < 0.0 || s.weights.y() < 0.0) throw std::invalid_argument("field: bowl weights must be >= 0");
    return std::make_unique<BowlField>(s);
  }
  if (s.kind == FieldKind::light) {
    require_positive(s.scale, "light scale");
    require_positive(s.max_reading, "light max_reading");
    return std::make_unique<LightField>(s);
  }
  if (s.kind == FieldKind::plume) {
    if (s.sources.empty()) throw std::invalid_argument("field: plume needs at least one source");
    for (const auto& p : s.sources) {
      require_positive(p.spread, "plume spread");
      if (p.amplitude < 0.0) throw std::invalid_argument("field: plume amplitude must be >= 0");
    }
    return std::make_unique<PlumeField>(s);
  }
  if (s.kind == FieldKind::cylinder3d) {
    require_positive(s.radius, "cylinder3d radius");
    require_positive(s.level, "cylinder3d level");
    return std::make_unique<CylinderField>(s);
  }
  if (s.kind == FieldKind::ellipsoid3d) {
    for (int k = 0; k < 3; ++k) require_positive(s.semi_axes[k], "ellipsoid3d semi_axes");
    require_positive(s.level, "ellipsoid3d level");
    return std::make_unique<EllipsoidField>(s);
  }
  throw std::invalid_argument("field: unknown kind " + std::to_string(static_cast<int>(s.kind)));
}

}  // namespace swarm::field
