#include "arrays.hpp"

#include <cmath>
#include <string_view>
#include <vector>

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

void require_int(py::handle obj, const char* name) {
  if (py::isinstance<py::bool_>(obj) || !PyIndex_Check(obj.ptr()))
    throw py::type_error(std::string(name) + ": expected an int");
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

namespace {
double parameter_number(py::handle obj, const std::string& name, const BlockParameter& p) {
  const double x = number(obj, name.c_str(), [](double) { return std::string(); });
  if (const std::string e = check::parameter(p, x); !e.empty()) throw py::value_error(fmt::format("{}: {}", name, e));
  return x;
}

// "a width d or a pair (d_pos, d_neg)": the forms of a keyword of several.
std::string expected_of(std::string_view keyword) {
  std::string e;
  for (const DriveBlock& f : drive_blocks) {
    if (f.keyword != keyword) continue;
    const BlockParameter* p = f.parameters.data();
    e += (e.empty() ? "" : " or ") + (f.arity == 1 ? fmt::format("a {} {}", p[0].quantity, p[0].symbol)
                                                   : fmt::format("a pair ({}, {})", p[0].symbol, p[1].symbol));
  }
  return e;
}

// The value of `keyword` into the drive: a number for its one-parameter form, a sequence of n
// numbers for its form of n (each named "keyword (symbol)").
void set_keyword(Drive& drive, const std::string& keyword, py::handle value) {
  const bool array = py::isinstance<py::array>(value) && py::reinterpret_borrow<py::array>(value).ndim() == 1;
  const bool sequence = py::isinstance<py::tuple>(value) || py::isinstance<py::list>(value) || array;
  const DriveBlock* one = drive_form(keyword, 1);
  if (one != nullptr && (!sequence || drive_form(keyword, 2) == nullptr)) {  // a number (number() refuses the rest)
    drive.*one->parameters[0].member = parameter_number(value, keyword, one->parameters[0]);
    return;
  }
  const std::string expected = fmt::format("{}: expected {}", keyword, expected_of(keyword));
  if (!sequence) throw py::value_error(expected);
  const auto items = py::reinterpret_borrow<py::sequence>(value);
  const DriveBlock* form = items.size() > 1 ? drive_form(keyword, items.size()) : nullptr;
  if (form == nullptr) throw py::value_error(expected);
  for (std::size_t i = 0; i < form->arity; ++i) {
    const BlockParameter& p = form->parameters[i];
    drive.*p.member = parameter_number(items[i], fmt::format("{} ({})", keyword, p.symbol), p);
  }
}
}  // namespace

std::string drive_keywords() {
  std::string list;
  for (const DriveBlock& b : drive_blocks)
    if (first_form(b)) list += (list.empty() ? "" : ", ") + std::string(b.keyword);
  return list;
}

DriveRequest drive_from(const py::dict& keywords) {
  DriveRequest d;
  for (auto item : keywords) {
    const std::string key = py::str(item.first);
    if (drive_form(key, 1) == nullptr && drive_form(key, 2) == nullptr)
      throw py::type_error(fmt::format("unexpected keyword '{}' ({})", key, drive_keywords()));
    if (!item.second.is_none()) set_keyword(d, key, item.second);
  }
  return d;
}

DriveRequest drive_request_from(const py::dict& blocks, py::handle K) {
  DriveRequest d = drive_from(blocks);
  d.K = optional_number(K, "K", check::positive);
  return d;  // K with rate_limit: drive_for refuses it
}

Drive resolve_drive_or_raise(const DriveRequest& request, double H, const Mode& mode) {
  try {
    return drive_for(request, H, mode);  // its ArgumentError names the keyword K
  } catch (const Error& e) { throw py::value_error(e.what()); }
}

}  // namespace posicast::python
