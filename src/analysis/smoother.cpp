#include "posicast/analysis/smoother.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
using std::numbers::pi;

struct Definition {
  SmootherType type;
  std::string_view name;
  double t_sm;                // T_sm times the design frequency
  std::vector<double> coefs;  // of u^{n-1} ... u^0 (Klipper's order), u = tau/T_sm - 1/2
};

// Klipper's published kernels (shaper_defs.py: get_*_smoother), numbers only.
const std::vector<Definition>& definitions() {
  static const std::vector<Definition> d = {
      {SmootherType::smooth_zv,
       "smooth_zv",
       0.8025,
       {-118.4265334338076, 5.861885495127615, 29.52796003014231, -1.465471373781904, 0.01966833207740377}},
      {SmootherType::smooth_mzv,
       "smooth_mzv",
       0.95625,
       {-1906.717580206364, 125.8892756660212, 698.0200035767849, -37.75923018121473, -62.18762409216703,
        1.57172781617736, 1.713117990217123}},
      {SmootherType::smooth_ei,
       "smooth_ei",
       1.06625,
       {-1797.048868963208, 120.5310596109878, 669.6653197989012, -35.71975707450795, -62.49388325512682,
        1.396748042940248, 1.848276903900512}},
      {SmootherType::smooth_2hump_ei,
       "smooth_2hump_ei",
       1.14875,
       {-22525.88434486782, 2524.826047114184, 10554.22832043971, -1051.778387878068, -1475.914693073253,
        121.2177946817349, 57.95603221424528, -4.018706414213658, 0.8375784787864095}},
      {SmootherType::smooth_zvd_ei,
       "smooth_zvd_ei",
       1.475,
       {-18835.07746719777, 1914.349309746547, 8786.608981369287, -807.3061869131075, -1209.429748155012,
        96.48879052981883, 43.1595785340444, -3.577268915175282, 1.083220648523371}},
      {SmootherType::smooth_si,
       "smooth_si",
       1.245,
       {-6186.76006449789, 1206.747198930197, 2579.985143622855, -476.8554763069169, -295.546608490564,
        52.69679971161049, 4.234582468800491, -2.226157642004671, 1.267781046297883}},
  };
  return d;
}

const Definition& definition(SmootherType type) {
  for (const Definition& d : definitions())
    if (d.type == type) return d;
  return definitions().front();
}

// The 16-point Gauss-Legendre rule on [-1, 1] (nodes by Newton's method on P_16).
struct GaussLegendre16 {
  std::array<double, 16> x{}, w{};
  GaussLegendre16() {
    constexpr int n = 16;
    for (int i = 0; i < n; ++i) {
      double z = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;  // P_0, P_1, then the recurrence up to P_n
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};
const GaussLegendre16& gauss16() {
  static const GaussLegendre16 g;
  return g;
}

double horner(const std::vector<double>& ascending, double u) noexcept {
  double s = 0.0;
  for (auto it = ascending.rbegin(); it != ascending.rend(); ++it) s = s * u + *it;
  return s;
}

// Integral over [a, b] of f by 16-point Gauss-Legendre on `panels` equal panels.
template <class T, class F>
T integrate(F f, double a, double b, int panels) {
  const GaussLegendre16& g = gauss16();
  const double H = (b - a) / panels;
  T s{};
  for (int p = 0; p < panels; ++p) {
    const double c = a + (p + 0.5) * H;
    for (int i = 0; i < 16; ++i) s += (0.5 * H * g.w[i]) * f(c + 0.5 * H * g.x[i]);
  }
  return s;
}
}  // namespace

std::string_view smoother_name(SmootherType type) noexcept {
  for (const Definition& d : definitions())
    if (d.type == type) return d.name;
  return "unknown";
}

std::optional<SmootherType> parse_smoother(std::string_view name) noexcept {
  for (const Definition& d : definitions())
    if (d.name == name) return d.type;
  return std::nullopt;
}

std::span<const SmootherType> smoother_types() noexcept {
  static constexpr SmootherType all[] = {SmootherType::smooth_zv,     SmootherType::smooth_mzv,
                                         SmootherType::smooth_ei,     SmootherType::smooth_2hump_ei,
                                         SmootherType::smooth_zvd_ei, SmootherType::smooth_si};
  return all;
}

Smoother::Smoother(SmootherType type, double design_freq_hz) : type_(type), freq_(design_freq_hz) {
  if (!valid::positive(design_freq_hz) || !std::isfinite(1.0 / design_freq_hz))
    throw ArgumentError("smoother_freq", fmt::format(": must be a finite number > 0, got {}", design_freq_hz));
  const Definition& d = definition(type);
  T_ = d.t_sm / design_freq_hz;
  p_.assign(d.coefs.rbegin(), d.coefs.rend());
  double integral = 0.0;  // of p over [-1/2, 1/2]: the even powers, 2 (1/2)^{j+1} / (j+1)
  for (std::size_t j = 0; j < p_.size(); j += 2)
    integral += p_[j] * std::pow(0.5, static_cast<double>(j)) / (static_cast<double>(j) + 1.0);
  for (double& c : p_) c /= integral;
}

double Smoother::weight(double tau) const noexcept {
  if (!(tau >= 0.0 && tau <= T_)) return 0.0;
  return horner(p_, tau / T_ - 0.5) / T_;
}

double Smoother::moment(int k) const noexcept {  // exact: degree <= 8 + 2 < 32
  return integrate<double>([&](double tau) { return std::pow(tau, k) * weight(tau); }, 0.0, T_, 1);
}

double Smoother::time_shift() const noexcept { return moment(1); }

double Smoother::spread() const noexcept {
  const double m1 = moment(1);
  return std::sqrt(std::max(0.0, moment(2) - m1 * m1));
}

std::complex<double> Smoother::residual_vector(const Mode& m) const noexcept {
  // Panels of wn h <= 1: the 16-point rule's error there is below 1e-30 of the integral's scale.
  const int panels = static_cast<int>(std::clamp(std::ceil(m.wn() * T_), 1.0, 1e6));
  const auto f = [&](double tau) { return weight(tau) * std::polar(std::exp(m.sigma() * (tau - T_)), m.wd() * tau); };
  return integrate<std::complex<double>>(f, 0.0, T_, panels);
}

Shaper Smoother::impulse_train(std::size_t cells) const {
  if (cells < 1 || cells > Shaper::max_impulses / 2)
    throw ArgumentError("smoother_cells",
                        fmt::format(": must be between 1 and {}, got {}", Shaper::max_impulses / 2, cells));
  const double h = T_ / static_cast<double>(cells), off = 0.5 * h / std::sqrt(3.0);
  std::vector<Impulse> impulses;
  double gain = 0.0;
  for (std::size_t c = 0; c < cells; ++c) {
    const double mid = (static_cast<double>(c) + 0.5) * h;
    for (const double t : {mid - off, mid + off}) {
      impulses.push_back({t, 0.5 * h * weight(t)});
      gain += impulses.back().a;
    }
  }
  for (Impulse& p : impulses) p.a /= gain;
  return Shaper(std::move(impulses), ShaperType::custom);
}

double Smoother::train_error_bound(std::size_t cells, const Mode& m) const noexcept {
  // max |w^(k)| on [0, T]: |p^(k)(u)| <= sum_j |coefficient| (1/2)^j on |u| <= 1/2, over T^{k+1}.
  std::vector<double> d = p_;
  double m4 = 0.0, binom = 1.0;
  for (int k = 0; k <= 4; ++k) {
    double wk = 0.0;
    for (std::size_t j = 0; j < d.size(); ++j) wk += std::abs(d[j]) * std::pow(0.5, static_cast<double>(j));
    m4 += binom * wk / std::pow(T_, k + 1.0) * std::pow(m.wn(), 4.0 - k);
    binom = binom * (4 - k) / (k + 1.0);
    for (std::size_t j = 1; j < d.size(); ++j) d[j - 1] = d[j] * static_cast<double>(j);  // p -> p'
    if (!d.empty()) d.pop_back();
  }
  const double h = T_ / static_cast<double>(cells);
  return 2.0 * T_ * std::pow(h, 4.0) / 4320.0 * m4;
}

}  // namespace posicast
