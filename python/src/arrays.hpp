#pragma once
// How the Python module takes numbers and arrays from Python: checked, converted at most once,
// and every refusal a ValueError or TypeError naming the argument.
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "posicast/posicast.hpp"

namespace posicast::python {

namespace py = pybind11;
using Vector = py::array_t<double, py::array::c_style>;

// A 1-D array of real numbers (a numpy array or anything numpy.asarray takes) as float64,
// C-contiguous: the array itself when it is one already, else one converted copy. TypeError for
// a dtype that is not real (complex, object, str, bool), ValueError for another shape, for an
// empty array unless allowed, and for a value that is not finite (naming name[i]).
// row_width > 0: obj is a 2-D array raveled, and a non-finite element is named [row, column].
Vector real_vector(py::handle obj, const char* name, bool allow_empty = false, std::size_t row_width = 0);

// A writable float64 C-contiguous 1-D array of n elements for `out=` (the caller's, checked), or
// a new one when out is None.
Vector output_vector(py::handle out, std::size_t n, const char* name = "out");

// TypeError "name: expected an int" unless obj is a Python integer (bool excluded, as numbers).
void require_int(py::handle obj, const char* name);

// A Python number as a double (TypeError for anything else, bool included); `problem` is one of
// posicast::check's functions, whose complaint becomes a ValueError "name: must be ...".
double number(py::handle obj, const char* name, std::string (*problem)(double) = check::finite);
std::optional<double> optional_number(py::handle obj, const char* name, std::string (*problem)(double) = check::finite);

// The mode from freq= (Hz) or wn= (rad/s), exactly one of them, and zeta=.
Mode mode_from(py::handle freq, py::handle wn, py::handle zeta);

// The drive from keyword arguments named as rt's drive_blocks name them (deadzone: a width, or a
// pair (d_pos, d_neg); inverse, saturation, rate_limit, backlash); None is an absent block.
// TypeError for a keyword that names no block, listing them.
DriveRequest drive_from(const py::dict& keywords);
// The drive's keywords, each once in the table's order: "deadzone, inverse, ...".
std::string drive_keywords();
// drive_from(blocks) with K (eq. 19, > 0 or None).
DriveRequest drive_request_from(const py::dict& blocks, py::handle K);
// posicast::drive_for (eq. 19) for a command whose final value is H, its refusal a ValueError naming K.
Drive resolve_drive_or_raise(const DriveRequest& request, double H, const Mode& mode);

// How a refused name is told: Python's "plant: 'x' is not one of crane, oscillator", or the CLI's
// own words "plant: x not in {crane,oscillator}" (what the functions that mirror a subcommand say).
enum class ChoiceWording { python, cli };

// A name from one of the CLI's tables (placements(), plant_kinds(), interps(), the shaper
// families), ValueError listing them.
template <class E>
E choice(py::handle obj, const char* name, std::span<const E> values, std::string_view (*name_of)(E) noexcept,
         ChoiceWording wording = ChoiceWording::python) {
  if (!py::isinstance<py::str>(obj)) throw py::type_error(std::string(name) + ": expected a str");
  const std::string s = obj.cast<std::string>();
  const bool cli = wording == ChoiceWording::cli;
  std::string names;
  for (E v : values) {
    if (name_of(v) == s) return v;
    names += (names.empty() ? "" : cli ? "," : ", ") + std::string(name_of(v));
  }
  throw py::value_error(cli ? std::string(name) + ": " + s + " not in {" + names + "}"
                            : std::string(name) + ": '" + s + "' is not one of " + names);
}

}  // namespace posicast::python
