#include "mpsph/chemistry/imf.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <string>

#include "mpsph/core/error.hpp"

namespace mpsph::chemistry {

namespace {

// ∫ m^-p dm from a to b in closed form (p != 1).
double power_integral(double p, double a, double b) {
  const double q = 1.0 - p;
  return (std::pow(b, q) - std::pow(a, q)) / q;
}

struct Range {
  double lo, hi;
  bool empty() const { return !(hi > lo); }
};

Range clip(double m_lo, double m_hi, const char* what) {
  if (std::isnan(m_lo) || std::isnan(m_hi) || m_lo > m_hi) {
    throw Error(std::string("SalpeterImf::") + what + ": invalid mass range [" + std::to_string(m_lo) +
                ", " + std::to_string(m_hi) + "] Msun");
  }
  return {std::clamp(m_lo, SalpeterImf::kMassMin, SalpeterImf::kMassMax),
          std::clamp(m_hi, SalpeterImf::kMassMin, SalpeterImf::kMassMax)};
}

// GSL's error handler is process-wide and aborts by default. Switch it off
// only for the duration of one call and report the status ourselves.
class GslHandlerOff {
 public:
  GslHandlerOff() : previous_(gsl_set_error_handler_off()) {}
  ~GslHandlerOff() { gsl_set_error_handler(previous_); }
  GslHandlerOff(const GslHandlerOff&) = delete;
  GslHandlerOff& operator=(const GslHandlerOff&) = delete;

 private:
  gsl_error_handler_t* previous_;
};

struct Integrand {
  const std::function<double(double)>* f;
  const SalpeterImf* imf;
  std::exception_ptr error;  // an exception must not unwind through GSL's C frames
};

double trampoline(double m, void* p) {
  auto* in = static_cast<Integrand*>(p);
  if (in->error) return 0.0;
  try {
    return (*in->f)(m) * in->imf->dn_dm(m);
  } catch (...) {
    in->error = std::current_exception();
    return 0.0;
  }
}

}  // namespace

SalpeterImf::SalpeterImf() : a_(1.0 / power_integral(kSlope - 1.0, kMassMin, kMassMax)) {}

double SalpeterImf::dn_dm(double m) const {
  return (m >= kMassMin && m <= kMassMax) ? a_ * std::pow(m, -kSlope) : 0.0;
}

double SalpeterImf::number(double m_lo, double m_hi) const {
  const Range r = clip(m_lo, m_hi, "number");
  return r.empty() ? 0.0 : a_ * power_integral(kSlope, r.lo, r.hi);
}

double SalpeterImf::mass(double m_lo, double m_hi) const {
  const Range r = clip(m_lo, m_hi, "mass");
  return r.empty() ? 0.0 : a_ * power_integral(kSlope - 1.0, r.lo, r.hi);
}

double SalpeterImf::integrate(const std::function<double(double)>& f, double m_lo, double m_hi,
                              double rel_tol) const {
  const Range r = clip(m_lo, m_hi, "integrate");
  if (r.empty()) return 0.0;
  constexpr std::size_t kIntervals = 1000;
  std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> ws(
      gsl_integration_workspace_alloc(kIntervals), gsl_integration_workspace_free);
  if (!ws) throw Error("SalpeterImf::integrate: cannot allocate the GSL workspace");
  Integrand in{&f, this, nullptr};
  gsl_function F{trampoline, &in};
  double result = 0.0;
  double abserr = 0.0;
  int status = 0;
  {
    GslHandlerOff guard;
    status = gsl_integration_qags(&F, r.lo, r.hi, 0.0, rel_tol, kIntervals, ws.get(), &result, &abserr);
  }
  if (in.error) std::rethrow_exception(in.error);
  if (status != GSL_SUCCESS || !std::isfinite(result)) {
    throw Error("SalpeterImf::integrate over [" + std::to_string(r.lo) + ", " + std::to_string(r.hi) +
                "] Msun: GSL QAGS failed (" + gsl_strerror(status) + "), result " + std::to_string(result) +
                " +- " + std::to_string(abserr));
  }
  return result;
}

}  // namespace mpsph::chemistry
