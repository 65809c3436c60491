#pragma once
// The golden section's ratio, shared by the searches of advise.cpp, range_design.cpp and
// box_signal.hpp (a private header of the analysis layer).
namespace posicast::detail {

inline constexpr double kGolden = 0.6180339887498949;  // (sqrt(5) - 1) / 2

}  // namespace posicast::detail
