#include "posicast/rt/shaper.hpp"

#include "posicast/rt/shaper_families.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace posicast {

namespace {
struct TypeName {
  ShaperType type;
  std::string_view name;
};
constexpr std::array<TypeName, 11> kTypeNames{{{ShaperType::none, "none"},
                                               {ShaperType::zv, "zv"},
                                               {ShaperType::zvd, "zvd"},
                                               {ShaperType::zvdd, "zvdd"},
                                               {ShaperType::mzv, "mzv"},
                                               {ShaperType::ei, "ei"},
                                               {ShaperType::two_hump_ei, "2hump_ei"},
                                               {ShaperType::three_hump_ei, "3hump_ei"},
                                               {ShaperType::um_zv, "um_zv"},
                                               {ShaperType::si, "si"},
                                               {ShaperType::custom, "custom"}}};
constexpr std::array<ShaperType, 10> kDesignable{
    ShaperType::none, ShaperType::zv,          ShaperType::zvd,           ShaperType::zvdd,  ShaperType::mzv,
    ShaperType::ei,   ShaperType::two_hump_ei, ShaperType::three_hump_ei, ShaperType::um_zv, ShaperType::si};
}  // namespace

std::string_view shaper_type_name(ShaperType type) noexcept {
  for (const auto& t : kTypeNames)
    if (t.type == type) return t.name;
  return "unknown";
}

std::optional<ShaperType> parse_shaper_type(std::string_view name) noexcept {
  for (ShaperType t : kDesignable)
    if (shaper_type_name(t) == name) return t;
  return std::nullopt;
}

std::span<const ShaperType> designable_shaper_types() noexcept { return kDesignable; }

Shaper::Shaper() : impulses_{{0.0, 1.0}}, type_(ShaperType::none) {}

Expected<Shaper> Shaper::make(std::vector<Impulse> impulses, ShaperType type) {
  if (impulses.empty()) return Status::no_impulse;
  for (const auto& p : impulses) {
    if (!valid::finite(p.a)) return {Status::bad_impulse, p.a};
    if (!valid::non_negative(p.t)) return {Status::bad_impulse, p.t};
  }
  std::stable_sort(impulses.begin(), impulses.end(), [](const Impulse& x, const Impulse& y) { return x.t < y.t; });
  std::vector<Impulse> merged;
  merged.reserve(impulses.size());
  for (const auto& p : impulses) {
    if (!merged.empty() && merged.back().t == p.t) merged.back().a += p.a;
    else merged.push_back(p);
  }
  double magnitude = 0.0;  // a sum of impulses at one time can overflow, and so can the gain
  for (const auto& p : merged) {
    if (!valid::finite(p.a)) return {Status::bad_impulse, p.a};
    magnitude += std::abs(p.a);
  }
  if (!valid::finite(magnitude)) return {Status::bad_impulse, magnitude};  // every partial sum stays finite
  return Shaper(Sorted{}, std::move(merged), type);
}

double Shaper::gain() const noexcept {
  double g = 0.0;
  for (const auto& p : impulses_) g += p.a;
  return g;
}

Expected<Shaper> Shaper::on_grid(double dt, GridPlacement placement) const {
  if (!valid::positive(dt)) return {Status::bad_dt, dt};
  if (duration() / dt > 1e8) return {Status::history_too_long, dt};
  std::vector<Impulse> taps;
  for (const auto& p : impulses_) {
    const double k = p.t / dt;
    if (placement == GridPlacement::nearest) {
      taps.push_back({std::round(k) * dt, p.a});
      continue;
    }
    const double lo = std::floor(k);
    const double f = k - lo;
    taps.push_back({lo * dt, (1.0 - f) * p.a});
    if (f > 0.0) taps.push_back({(lo + 1.0) * dt, f * p.a});
  }
  return make(std::move(taps), type_);
}

// Eqs. (1)-(4).
Expected<Shaper> design_zv(const Mode& mode) {
  const double zeta = mode.zeta();
  // eq. (2) as 1/(1 + e^{-x}): the printed e^x/(1 + e^x) overflows for zeta near 1
  const double a1 = 1.0 / (1.0 + std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta)));
  if (1.0 - a1 <= 4.0 * std::numeric_limits<double>::epsilon()) return {Status::zeta_too_close_to_one, zeta};
  const double t2 = std::numbers::pi / mode.wd();                    // eq. (4)
  return Shaper::make({{0.0, a1}, {t2, 1.0 - a1}}, ShaperType::zv);  // eq. (3)
}

Expected<Shaper> design_shaper(ShaperType type, const Mode& mode, const ShaperDesign& design) {
  switch (type) {
    case ShaperType::none: return Shaper();
    case ShaperType::zv: return design_zv(mode);
    case ShaperType::zvd: return design_zvd(mode, design.order == 0 ? 1 : design.order);
    case ShaperType::zvdd: return design_zvd(mode, design.order == 0 ? 2 : design.order);
    case ShaperType::mzv: return design_mzv(mode);
    case ShaperType::ei: return design_ei(mode, design.vtol);
    case ShaperType::two_hump_ei: return design_two_hump_ei(mode, design.vtol);
    case ShaperType::three_hump_ei: return design_three_hump_ei(mode, design.vtol);
    case ShaperType::um_zv: return design_um_zv(mode);
    case ShaperType::si: return design_si(mode, design.vtol, design.band_low, design.band_high);
    case ShaperType::custom: break;
  }
  return Status::not_designable;
}

Expected<Shaper> design_shaper(const ShaperSpec& spec, const Mode& plant) {
  if (spec.type == ShaperType::custom) return Shaper::make(spec.impulses);
  if (spec.modes.empty()) return design_shaper(spec.type, plant, spec.design);
  Expected<Shaper> product = design_shaper(spec.type, spec.modes.front(), spec.design);
  for (std::size_t i = 1; product && i < spec.modes.size(); ++i) {
    const Expected<Shaper> next = design_shaper(spec.type, spec.modes[i], spec.design);
    if (!next) return next;
    product = make_convolution(*product, *next);
  }
  return product;
}

Expected<Shaper> make_convolution(const Shaper& a, const Shaper& b) {
  std::vector<Impulse> out;
  out.reserve(a.impulses().size() * b.impulses().size());
  for (const auto& p : a.impulses())
    for (const auto& q : b.impulses()) out.push_back({p.t + q.t, p.a * q.a});
  return Shaper::make(std::move(out), ShaperType::custom);
}

std::complex<double> residual_vector(const Shaper& shaper, const Mode& mode) noexcept {
  const double tn = shaper.duration();
  std::complex<double> sum{0.0, 0.0};
  for (const auto& p : shaper.impulses()) sum += p.a * std::polar(std::exp(mode.sigma() * (p.t - tn)), mode.wd() * p.t);
  return sum / shaper.gain();
}

double residual_vibration(const Shaper& shaper, const Mode& mode) noexcept {
  return std::abs(residual_vector(shaper, mode));
}

}  // namespace posicast
