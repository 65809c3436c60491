#include "commands/report.hpp"

#include <array>
#include <cmath>
#include <utility>

namespace posicast::cli {

namespace {
template <class E, std::size_t N>
using Names = std::array<std::pair<E, std::string_view>, N>;

constexpr Names<Interp, 2> kInterp{{{Interp::hold, "hold"}, {Interp::linear, "linear"}}};
constexpr Names<GridPlacement, 2> kPlacement{{{GridPlacement::split, "split"}, {GridPlacement::nearest, "nearest"}}};
constexpr Names<PlantKind, 2> kPlant{{{PlantKind::crane_payload, "crane"}, {PlantKind::oscillator, "oscillator"}}};

template <class E, std::size_t N>
std::optional<E> parse(const Names<E, N>& names, std::string_view name) noexcept {
  for (const auto& [e, n] : names)
    if (n == name) return e;
  return std::nullopt;
}
template <class E, std::size_t N>
std::string_view name_of(const Names<E, N>& names, E e) noexcept {
  for (const auto& [x, n] : names)
    if (x == e) return n;
  return "?";
}

bool all_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& v : j)
      if (!all_finite(v)) return false;
  return true;
}
}  // namespace

std::string render(const Report& report, bool as_json) {
  if (!as_json) return report.text;
  if (!all_finite(report.json)) throw Error("internal: a result is not finite");
  return report.json.dump(2) + "\n";
}

std::optional<Interp> parse_interp(std::string_view name) noexcept { return parse(kInterp, name); }
std::string_view interp_name(Interp interp) noexcept { return name_of(kInterp, interp); }
std::optional<GridPlacement> parse_placement(std::string_view name) noexcept { return parse(kPlacement, name); }
std::string_view placement_name(GridPlacement placement) noexcept { return name_of(kPlacement, placement); }
std::optional<PlantKind> parse_plant(std::string_view name) noexcept { return parse(kPlant, name); }
std::string_view plant_name(PlantKind plant) noexcept { return name_of(kPlant, plant); }

nlohmann::json to_json(const Shaper& shaper) {
  nlohmann::json imp = nlohmann::json::array();
  for (const auto& p : shaper.impulses()) imp.push_back({{"t", p.t}, {"a", p.a}});
  return imp;
}

nlohmann::json to_json(const Mode& mode) {
  return {{"wn", mode.wn()}, {"freq_hz", mode.freq_hz()}, {"zeta", mode.zeta()}, {"wd", mode.wd()}};
}

nlohmann::json to_json(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

Drive resolve_drive(const DriveRequest& r, double H, const Mode& mode) {
  Drive d{r.inverse, r.deadzone, r.rate_limit};
  if (r.K) {
    if (H == 0.0) throw Error("--K needs a command whose final value H is not 0 (rate = H K / T)");
    d.rate_limit = rate_limit_for_K(*r.K, H, mode.period()).value();  // eq. (19)
  }
  return d;
}

}  // namespace posicast::cli
