#include "posicast/analysis/static_map.hpp"

#include <algorithm>
#include <cmath>

#include "posicast/analysis/check.hpp"

namespace posicast {

StaticMap::StaticMap(std::vector<double> breaks, std::vector<Piece> pieces, std::vector<double> at_break)
    : breaks_(std::move(breaks)), pieces_(std::move(pieces)), at_break_(std::move(at_break)) {
  if (pieces_.size() != breaks_.size() + 1 || at_break_.size() != breaks_.size())
    throw Error("static map needs one more piece than breakpoints and a value at each breakpoint");
  for (std::size_t j = 1; j < breaks_.size(); ++j)
    if (!(breaks_[j] > breaks_[j - 1])) throw Error("static map breakpoints must increase");
  if ((*this)(0.0) != 0.0) throw Error("static map must map 0 to 0 (a move starts from rest)");
}

StaticMap StaticMap::identity() { return StaticMap({}, {Piece{}}, {}); }

const StaticMap::Piece& StaticMap::piece_around(double x) const noexcept {
  const auto it = std::upper_bound(breaks_.begin(), breaks_.end(), x);
  return pieces_[static_cast<std::size_t>(it - breaks_.begin())];
}

double StaticMap::operator()(double x) const noexcept {
  const auto it = std::lower_bound(breaks_.begin(), breaks_.end(), x);
  if (it != breaks_.end() && *it == x) return at_break_[static_cast<std::size_t>(it - breaks_.begin())];
  return piece_around(x)(x);
}

// Each straight segment of x is split where it crosses a breakpoint; on each part the map is
// one affine piece, evaluated at the part's ends from the side the part lies on. So jumps of a
// discontinuous map (the inverse dead-zone at 0) appear exactly where x crosses.
PiecewiseLinear StaticMap::apply(const PiecewiseLinear& x) const {
  const auto& k = x.knots();
  std::vector<Knot> out;
  out.reserve(2 * k.size());
  if (!k.empty()) out.push_back({k.front().t, 0.0});
  for (std::size_t i = 0; i + 1 < k.size(); ++i) {
    const Knot a = k[i];
    const Knot b = k[i + 1];
    if (b.t == a.t) continue;  // a jump: the neighbouring segments give both sides
    if (a.y == b.y) {
      out.push_back({a.t, (*this)(a.y)});
      out.push_back({b.t, (*this)(a.y)});
      continue;
    }
    // Breakpoints strictly between a.y and b.y, in time order.
    const double lo = std::min(a.y, b.y);
    const double hi = std::max(a.y, b.y);
    auto first = std::upper_bound(breaks_.begin(), breaks_.end(), lo);
    auto last = std::lower_bound(breaks_.begin(), breaks_.end(), hi);
    std::vector<Knot> cuts;  // (time, x value) of the part ends
    cuts.push_back(a);
    if (b.y > a.y) {
      for (auto it = first; it != last; ++it)
        cuts.push_back({std::clamp(a.t + (*it - a.y) / (b.y - a.y) * (b.t - a.t), a.t, b.t), *it});
    } else {
      for (auto it = last; it != first; --it) {
        const double v = *(it - 1);
        cuts.push_back({std::clamp(a.t + (v - a.y) / (b.y - a.y) * (b.t - a.t), a.t, b.t), v});
      }
    }
    cuts.push_back(b);
    for (std::size_t j = 0; j + 1 < cuts.size(); ++j) {
      const Piece& p = piece_around(0.5 * (cuts[j].y + cuts[j + 1].y));
      out.push_back({cuts[j].t, p(cuts[j].y)});
      out.push_back({cuts[j + 1].t, p(cuts[j + 1].y)});
    }
  }
  if (!k.empty()) out.push_back({k.back().t, (*this)(k.back().y)});
  for (const Knot& p : out)
    if (!std::isfinite(p.y)) throw Error("a block's output overflows double precision (|value| > 1.8e308)");
  return tidy(std::move(out));
}

}  // namespace posicast
