#pragma once
// The one exception type of posicast, and the checks behind it.
// Each check returns an empty string when the value is valid and otherwise what was expected,
// so the CLI can report it against an option name and the library can throw it (written once).
#include <stdexcept>
#include <string>

namespace posicast {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace check {
std::string finite(double x);
std::string positive(double x);      // finite and > 0
std::string non_negative(double x);  // finite and >= 0
std::string damping_ratio(double zeta);  // finite, in [0, 1)
std::string natural_frequency(double wn);  // in [1e-9, 1e9] rad/s: wn^4 stays a normal double
}  // namespace check

// Throws Error("<name> <problem>") when `problem` is non-empty.
void require(const std::string& problem, const char* name);

}  // namespace posicast
