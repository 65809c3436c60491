#include "arrays.hpp"

#include <cmath>

#include <fmt/format.h>

namespace posicast::python {

Vector real_vector(py::handle obj, const char* name, bool allow_empty, std::size_t row_width) {
  if (obj.is_none()) throw py::type_error(fmt::format("{}: expected a 1-D array of real numbers, got None", name));
  const py::module_ np = py::module_::import("numpy");
  py::array a;
  try {
    a = np.attr("asarray")(obj);
  } catch (const py::error_already_set&) {
    throw py::type_error(fmt::format("{}: expected a 1-D array of real numbers", name));
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(fmt::format("{}: expected a 1-D array of real numbers, got dtype {}", name,
                                     py::str(a.dtype()).cast<std::string>()));
  if (a.ndim() != 1) throw py::value_error(fmt::format("{}: expected a 1-D array, got {} dimensions", name, a.ndim()));
  if (a.size() == 0 && !allow_empty) throw py::value_error(fmt::format("{}: the array is empty", name));
  Vector v = Vector::ensure(a);  // the same array when it is float64 and contiguous already
  if (!v) throw py::type_error(fmt::format("{}: cannot be read as float64", name));
  const double* p = v.data();
  for (py::ssize_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(p[i])) {
      const std::size_t k = static_cast<std::size_t>(i);
      throw py::value_error(row_width > 0 ? fmt::format("{}[{}, {}]: expected a finite number, got {}", name,
                                                        k / row_width, k % row_width, p[i])
                                          : fmt::format("{}[{}]: expected a finite number, got {}", name, i, p[i]));
    }
  return v;
}

Vector output_vector(py::handle out, std::size_t n, const char* name) {
  if (out.is_none()) return Vector(static_cast<py::ssize_t>(n));
  if (!py::isinstance<py::array>(out)) throw py::type_error(fmt::format("{}: expected a numpy array", name));
  const auto a = py::reinterpret_borrow<py::array>(out);
  if (!py::isinstance<Vector>(a) || a.ndim() != 1 || !(a.flags() & py::array::c_style))
    throw py::type_error(fmt::format("{}: expected a C-contiguous 1-D float64 array", name));
  if (!a.writeable()) throw py::value_error(fmt::format("{}: the array is read-only", name));
  if (static_cast<std::size_t>(a.size()) != n)
    throw py::value_error(fmt::format("{}: expected {} elements, got {}", name, n, a.size()));
  return py::reinterpret_borrow<Vector>(out);
}

double number(py::handle obj, const char* name, std::string (*problem)(double)) {
  // bool is an int to Python, never a width or a frequency here
  const bool numeric = PyFloat_Check(obj.ptr()) || PyLong_Check(obj.ptr()) ||
                       (PyNumber_Check(obj.ptr()) && !py::isinstance<py::str>(obj));  // numpy scalars too
  if (obj.is_none() || py::isinstance<py::bool_>(obj) || !numeric)
    throw py::type_error(
        fmt::format("{}: expected a number, got {}", name,
                    obj.is_none() ? "None" : py::str(py::type::of(obj).attr("__name__")).cast<std::string>()));
  if (py::isinstance<py::array>(obj) &&
      py::reinterpret_borrow<py::array>(obj).ndim() > 0)  // not a 1-element array either
    throw py::type_error(fmt::format("{}: expected a number, got an array of shape {}", name,
                                     py::str(obj.attr("shape")).cast<std::string>()));
  double x = 0.0;
  try {
    x = py::float_(py::reinterpret_borrow<py::object>(obj)).cast<double>();
  } catch (py::error_already_set& e) {
    if (e.matches(PyExc_OverflowError))
      throw py::value_error(fmt::format("{}: too large for a double (beyond 1.8e308)", name));
    throw py::type_error(fmt::format("{}: expected a real number", name));
  }
  if (const std::string e = problem(x); !e.empty()) throw py::value_error(fmt::format("{}: {}", name, e));
  return x;
}

std::optional<double> optional_number(py::handle obj, const char* name, std::string (*problem)(double)) {
  if (obj.is_none()) return std::nullopt;
  return number(obj, name, problem);
}

Mode mode_from(py::handle freq, py::handle wn, py::handle zeta) {
  if (freq.is_none() && wn.is_none())
    throw py::value_error("one of freq HZ or wn RAD_PER_S is required");  // as the CLI says it
  if (!freq.is_none() && !wn.is_none()) throw py::value_error("freq and wn: give one of them, not both");
  const double z = zeta.is_none() ? 0.0 : number(zeta, "zeta", check::damping_ratio);
  if (!freq.is_none()) return Mode::from_hz(number(freq, "freq", check::frequency_hz), z);
  return Mode(number(wn, "wn", check::natural_frequency), z);
}

cli::DriveRequest drive_from(py::handle deadzone, py::handle inverse, py::handle saturation, py::handle rate_limit,
                             py::handle backlash) {
  cli::DriveRequest d;
  const bool array_pair =
      py::isinstance<py::array>(deadzone) && py::reinterpret_borrow<py::array>(deadzone).ndim() == 1;
  if (py::isinstance<py::tuple>(deadzone) || py::isinstance<py::list>(deadzone) || array_pair) {
    const auto pair = py::reinterpret_borrow<py::sequence>(deadzone);
    if (pair.size() != 2) throw py::value_error("deadzone: expected a width d or a pair (d_pos, d_neg)");
    d.deadzone = number(pair[0], "deadzone (d_pos)", check::width);
    d.deadzone_negative = number(pair[1], "deadzone (d_neg)", check::width);
  } else {
    d.deadzone = optional_number(deadzone, "deadzone", check::width);
  }
  d.inverse = optional_number(inverse, "inverse", check::width);
  d.saturation = optional_number(saturation, "saturation", check::positive);
  d.rate_limit = optional_number(rate_limit, "rate_limit", check::positive);
  d.backlash = optional_number(backlash, "backlash", check::width);
  return d;
}

}  // namespace posicast::python
