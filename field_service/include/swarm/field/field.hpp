#pragma once
// Scalar fields: the ground truth of the simulated world (thesis Ch. V-VII experiments).
// Pure: no DDS, no logging, no clock. Every field is defined for any r in R^3; the 2D fields
// (dims() == 2) ignore r.z() and return a zero z-component of the gradient.
//
// Sign convention: every field is explored by *seeking its minimum* (the thesis's convention,
// Sec. 5.4.1.4: "seeking for the maximum of the light field corresponds to finding the minimum
// of the measured field"). Sources are minima.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swarm/core/types.hpp"

namespace swarm::field {

// A minimum of a field (for reporting only; never shown to agents).
struct Source {
  Vec3 position = Vec3::Zero();
  double value = 0.0;
};

class Field {
 public:
  virtual ~Field() = default;
  virtual double value(const Vec3& r) const = 0;
  virtual Vec3 gradient(const Vec3& r) const = 0;
  virtual int dims() const = 0;  // 2 or 3
  // The field's minima, for reporting. For fields whose minimum set is not a finite set of
  // points (cylinder3d: a line), a representative point; see distance_to_minimum().
  virtual std::vector<Source> minima() const = 0;
  virtual std::string kind() const = 0;
  // Distance from r to the nearest point of the minimum set (default: nearest of minima(), in
  // the field's dims() coordinates). cylinder3d overrides it with the distance to its axis.
  double distance_to_minimum(const Vec3& r) const { return distance_to_minimum(r, minima()); }
  // The same with minima() computed once by the caller (the referee judges every step).
  virtual double distance_to_minimum(const Vec3& r, const std::vector<Source>& minima) const;
  // The range a sensor can report (light: [0, max_reading]); noisy readings are clamped to it
  // by World. Default: unbounded.
  virtual std::pair<double, double> reading_range() const;
  // Smallest minimum value (z_min of the thesis's stop conditions).
  double z_min() const;
};

// One Gaussian plume source.
struct PlumeSource {
  Vec3 position = Vec3(10.0, 10.0, 0.0);
  double amplitude = 100.0;  // depth of the well, field units
  double spread = 3.0;       // standard deviation of the Gaussian, length units
};

// The kinds make_field knows, in documentation order.
enum class FieldKind { bowl, light, plume, cylinder3d, ellipsoid3d };
const char* to_string(FieldKind k);                                // "bowl", ..., "ellipsoid3d"
std::optional<FieldKind> parse_field_kind(std::string_view word);  // nothing for another word
int dims_of(FieldKind k);                                          // 3 for cylinder3d and ellipsoid3d, else 2

// Parameters of every kind, each with the thesis's default. Only the kind's own fields are used.
struct FieldSpec {
  FieldKind kind = FieldKind::bowl;

  // bowl: z = w_x (x - x0)^2 + w_y (y - y0)^2 + offset; default = thesis Sec. 6.3.2,
  // z = (x-10)^2 + 2 (y-10)^2.
  // light, cylinder3d, ellipsoid3d: also use `center` (bulb position / axis point / centre).
  Vec3 center = Vec3(10.0, 10.0, 0.0);
  Vec3 weights = Vec3(1.0, 2.0, 0.0);
  double offset = 0.0;

  // light (thesis Sec. 5.4.1.4, 6.3.1): bulb at `light_source`, height `scale` above the
  // floor; irradiance I(d) = 1 / (1 + d^2 / scale^2) (inverse square of the distance to the
  // bulb); reading = max_reading * (1 - I): 0 under the bulb (brightest), -> max_reading far
  // away; always within [0, max_reading]. Default arena 2.8 m x 1.6 m, bulb at (2.0, 0.8).
  Vec3 light_source = Vec3(2.0, 0.8, 0.0);
  double scale = 0.5;
  double max_reading = 5000.0;

  // plume: z = base - sum_i A_i exp(-|r - s_i|^2 / (2 spread_i^2)); minima at the sources.
  double base = 100.0;
  std::vector<PlumeSource> sources = {PlumeSource{}};

  // cylinder3d: z = level * ((x-cx)^2 + (y-cy)^2) / radius^2: level surface `level` is the
  // cylinder of `radius` about the vertical axis through center (thesis Sec. 7.4, C = 20, start
  // (4.3, 0, 0) "0.2 off the surface" => radius 4.5).
  // ellipsoid3d: z = level * sum_k ((r_k - c_k) / semi_axes_k)^2: level surface `level` is the
  // ellipsoid with those semi-axes.
  double level = 20.0;
  double radius = 4.5;
  Vec3 semi_axes = Vec3(4.5, 3.0, 2.0);
};

// The names of the kinds, in documentation order.
const std::vector<std::string>& field_kinds();
// Throws std::invalid_argument on a non-positive scale/radius/spread/axis (or a kind outside FieldKind).
std::unique_ptr<Field> make_field(const FieldSpec& spec);
// A FieldSpec with `kind`'s defaults (center (0,0,0) for the 3D kinds).
FieldSpec default_field_spec(FieldKind kind);

}  // namespace swarm::field
