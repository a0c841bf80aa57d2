#pragma once
// A small expected-style result for the pure core (C++20 has no std::expected).
// Core functions return Expected<T> for failures a caller must handle (an infeasible
// H-infinity step, a singular formation, ...) instead of NaN or exceptions.
#include <cassert>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace swarm {

enum class ErrorCode {
  InvalidArgument,      // a precondition on the inputs failed
  NotPositiveDefinite,  // e.g. S_k of the H-infinity filter, eq. (15)
  Singular,             // a matrix that must be invertible is not (formation geometry)
  NotObservable,        // too few or collinear agents for [z, grad z]
  NotConverged,         // an iteration did not converge within its budget
  Infeasible,           // no gamma / parameter satisfies the condition
};

inline const char* to_string(ErrorCode c) {
  switch (c) {
    case ErrorCode::InvalidArgument: return "invalid_argument";
    case ErrorCode::NotPositiveDefinite: return "not_positive_definite";
    case ErrorCode::Singular: return "singular";
    case ErrorCode::NotObservable: return "not_observable";
    case ErrorCode::NotConverged: return "not_converged";
    case ErrorCode::Infeasible: return "infeasible";
  }
  return "unknown";
}

struct Error {
  ErrorCode code;
  std::string message;
};

class BadExpectedAccess : public std::logic_error {
 public:
  explicit BadExpectedAccess(const Error& e)
      : std::logic_error(std::string("value() on an error: ") + to_string(e.code) + ": " + e.message) {}
};

template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Expected(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool has_value() const { return v_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  const T& value() const& {
    if (!has_value()) throw BadExpectedAccess(error());
    return std::get<0>(v_);
  }
  T& value() & {
    if (!has_value()) throw BadExpectedAccess(error());
    return std::get<0>(v_);
  }
  T&& value() && {
    if (!has_value()) throw BadExpectedAccess(error());
    return std::get<0>(std::move(v_));
  }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }
  const Error& error() const {
    assert(!has_value());
    return std::get<1>(v_);
  }

 private:
  std::variant<T, Error> v_;
};

inline Error make_error(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

// Success-or-error for steps that return nothing (a filter update, ...).
using Status = Expected<std::monostate>;
inline Status ok_status() { return std::monostate{}; }

}  // namespace swarm
