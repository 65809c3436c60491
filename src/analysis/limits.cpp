#include "posicast/analysis/limits.hpp"

#include <cmath>

#include <fmt/format.h>

namespace posicast {

namespace {
std::string limit_text(std::string_view argument, std::string_view value, double size, std::string_view what,
                       std::string_view limit, std::size_t max) {
  const std::string amount = !std::isfinite(size)                      ? std::string("over 1e308")
                             : size < 1e15 && size == std::floor(size) ? fmt::format("{}", static_cast<long long>(size))
                                                                       : fmt::format("{:.3g}", size);
  return fmt::format("{} {} needs {} {}, more than {} {}", argument, value, amount, what, limit, max);
}
}  // namespace

LimitError::LimitError(std::string argument, std::string_view value, double size, std::string_view what,
                       std::string limit, std::size_t max)
    : ArgumentError(argument, limit_text("", value, size, what, limit, max)),
      value_(value),
      what_(what),
      limit_(std::move(limit)),
      size_(size),
      max_(max) {}

std::string LimitError::phrased(const std::string& argument_name, const std::string& limit_name) const {
  return limit_text(argument_name, value_, size_, what_, limit_name, max_);
}

LimitError LimitError::blamed_on(std::string argument, std::string_view value) const {
  return {std::move(argument), value, size_, what_, limit_, max_};
}

void require_within(std::string argument, std::string_view value, double size, std::string_view what, std::string limit,
                    std::size_t max) {
  if (!(size <= static_cast<double>(max)))
    throw LimitError(std::move(argument), value, size, what, std::move(limit), max);
}

}  // namespace posicast
