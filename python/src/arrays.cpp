// Arguments of carepath's Python bindings: node ids, paths, profiles, heat overlays and numpy arrays, each
// checked with an error that names the argument and what is wrong (never a crash, never a silent cast).
#include "bindings.hpp"

#include <fmt/format.h>

#include <limits>
#include <optional>
#include <stdexcept>

namespace carepath::python {

using namespace pybind11::literals;

ExclusiveUse::Scope::Scope(ExclusiveUse& use, const char* what) : use_(&use) {
  if (use.busy_.exchange(true, std::memory_order_acquire)) {
    throw std::runtime_error(fmt::format(
        "this {} is in use by another thread: make one per thread (it keeps a workspace, as in C++)", what));
  }
}

planner::Profile profile_arg(const std::string& name) {
  const auto p = planner::parse_profile(name);
  if (!p) throw py::value_error(fmt::format("profile '{}': expected 'paper' or 'york2022'", name));
  return *p;
}

namespace {

/// The Python integer `value` as a long long; false (and no Python error left set) when it is not an integer
/// or does not fit.
bool as_integer(PyObject* value, long long& out) {
  if (PyLong_Check(value) == 0) {
    PyObject* index = PyNumber_Index(value);  // numpy integers, objects with __index__
    if (index == nullptr) {
      PyErr_Clear();
      return false;
    }
    int overflow = 0;
    out = PyLong_AsLongLongAndOverflow(index, &overflow);
    Py_DECREF(index);
    return overflow == 0 && !(out == -1 && PyErr_Occurred() != nullptr);
  }
  int overflow = 0;
  out = PyLong_AsLongLongAndOverflow(value, &overflow);
  if (out == -1 && PyErr_Occurred() != nullptr) {
    PyErr_Clear();
    return false;
  }
  return overflow == 0;
}

[[noreturn]] void not_a_node(const core::Environment& env, const std::string& what, long long id) {
  throw py::value_error(
      fmt::format("{}: node {} is not in the environment '{}' (nodes 1..{})", what, id, env.name(), env.node_count()));
}

core::NodeId checked_node(const core::Environment& env, long long id, const std::string& what) {
  if (id < 1 || static_cast<unsigned long long>(id) > env.node_count()) not_a_node(env, what, id);
  return static_cast<core::NodeId>(id);
}

/// The Python type name of a value, for messages ("float", "str").
std::string type_name(const py::handle& value) {
  return py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>();
}

std::string dtype_name(const py::array& a) {
  return py::str(a.dtype()).cast<std::string>();
}

/// `value` as a numpy array when it is one (py::array's default constructor makes an empty array, not a null
/// handle: hence the optional).
std::optional<py::array> numpy_array(const py::handle& value) {
  if (py::isinstance<py::array>(value)) return py::reinterpret_borrow<py::array>(value);
  return std::nullopt;
}

/// `value` as a numpy array: itself, or numpy.asarray(value) (extra keywords for asarray, e.g. a dtype).
py::array as_numpy(const py::handle& value, const char* what, const char* expected, const py::kwargs& options = {}) {
  if (auto a = numpy_array(value)) return *a;
  try {
    return py::array(py::module_::import("numpy").attr("asarray")(value, **options));
  } catch (const py::error_already_set&) {
    throw py::type_error(fmt::format("{}: {} expected", what, expected));
  }
}

void require_1d_contiguous(const py::array& a, const std::string& what) {
  if (a.ndim() != 1) throw py::value_error(fmt::format("{}: a 1-D array expected, got {} dimensions", what, a.ndim()));
  if ((a.flags() & py::array::c_style) == 0) {
    throw py::value_error(
        fmt::format("{}: the array is not contiguous (a strided view); pass numpy.ascontiguousarray({})", what, what));
  }
}

/// Copies an integer array's values (any integer dtype) into `out` as uint32, refusing negatives and values
/// above `limit`.
template <class T>
void copy_indices(const py::array& a, const std::string& what, std::uint64_t limit, std::vector<std::uint32_t>& out) {
  const T* data = static_cast<const T*>(a.data());
  const auto n = static_cast<std::size_t>(a.size());
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const T v = data[i];
    if constexpr (std::is_signed_v<T>) {
      if (v < 0) throw py::value_error(fmt::format("{}[{}]: {} is negative", what, i, static_cast<long long>(v)));
    }
    if (static_cast<std::uint64_t>(v) > limit) {
      throw py::value_error(fmt::format("{}[{}]: {} is above {}", what, i, static_cast<std::uint64_t>(v), limit));
    }
    out[i] = static_cast<std::uint32_t>(v);
  }
}

void integer_array(const py::array& a, const std::string& what, std::uint64_t limit, std::vector<std::uint32_t>& out) {
  require_1d_contiguous(a, what);
  const char kind = a.dtype().kind();
  if (a.size() == 0) {  // [] reads as float64: an empty array of any dtype is no index
    out.clear();
    return;
  }
  if (kind != 'i' && kind != 'u') {
    throw py::value_error(fmt::format("{}: dtype {}, expected an integer array", what, dtype_name(a)));
  }
  switch (a.itemsize()) {
    case 1:
      return kind == 'i' ? copy_indices<std::int8_t>(a, what, limit, out)
                         : copy_indices<std::uint8_t>(a, what, limit, out);
    case 2:
      return kind == 'i' ? copy_indices<std::int16_t>(a, what, limit, out)
                         : copy_indices<std::uint16_t>(a, what, limit, out);
    case 4:
      return kind == 'i' ? copy_indices<std::int32_t>(a, what, limit, out)
                         : copy_indices<std::uint32_t>(a, what, limit, out);
    case 8:
      return kind == 'i' ? copy_indices<std::int64_t>(a, what, limit, out)
                         : copy_indices<std::uint64_t>(a, what, limit, out);
    default:
      throw py::value_error(fmt::format("{}: dtype {} is not supported", what, dtype_name(a)));
  }
}

}  // namespace

core::NodeId node_arg(const core::Environment& env, const py::handle& value, const char* what) {
  long long id = 0;
  if (!as_integer(value.ptr(), id)) {
    throw py::type_error(fmt::format("{}: a node id (int) expected, got {}", what, type_name(value)));
  }
  return checked_node(env, id, what);
}

std::string ArgName::str() const {
  return index < 0 ? std::string(base) : fmt::format("{}[{}]", base, index);
}

void path_arg(const core::Environment& env, const py::handle& value, const ArgName& name,
              std::vector<core::NodeId>& out) {
  out.clear();
  if (const auto a = numpy_array(value)) {
    const std::string what = name.str();  // arrays: one string a call is fine (a batch passes one flat array)
    integer_array(*a, what, std::numeric_limits<std::uint32_t>::max(), out);
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (out[i] < 1 || out[i] > env.node_count()) not_a_node(env, fmt::format("{}[{}]", what, i), out[i]);
    }
    return;
  }
  PyObject* seq = value.ptr();
  const bool fast = PyList_Check(seq) != 0 || PyTuple_Check(seq) != 0;
  if (!fast && PySequence_Check(seq) == 0) {
    throw py::type_error(fmt::format("{}: a sequence of node ids expected, got {}", name.str(), type_name(value)));
  }
  py::object owned;
  if (!fast) {
    owned = py::reinterpret_steal<py::object>(PySequence_Fast(seq, "a sequence of node ids"));
    if (!owned) throw py::error_already_set();
    seq = owned.ptr();
  }
  const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
  PyObject** items = PySequence_Fast_ITEMS(seq);
  out.reserve(static_cast<std::size_t>(n));
  for (Py_ssize_t i = 0; i < n; ++i) {
    long long id = 0;
    if (!as_integer(items[i], id)) {
      throw py::type_error(fmt::format("{}[{}]: a node id (int) expected, got {}", name.str(), i, type_name(items[i])));
    }
    if (id < 1 || static_cast<unsigned long long>(id) > env.node_count())
      not_a_node(env, fmt::format("{}[{}]", name.str(), i), id);
    out.push_back(static_cast<core::NodeId>(id));
  }
}

const core::HeatOverlay* heat_arg(const Environment& env, const py::handle& heat) {
  if (heat.is_none()) return nullptr;
  if (!py::isinstance<HeatOverlay>(heat)) {
    throw py::type_error(fmt::format("heat: a carepath.core.HeatOverlay or None expected, got {}", type_name(heat)));
  }
  const auto& h = heat.cast<const HeatOverlay&>();
  if (h.environment.get() != &env) {
    throw py::value_error("heat: the overlay was made for another Environment object (make it from this one)");
  }
  return &h.overlay;
}

void index_array_arg(const py::handle& value, const char* what, std::vector<std::uint32_t>& out) {
  const py::array a = as_numpy(value, what, "an integer array");
  integer_array(a, what, std::numeric_limits<std::uint32_t>::max(), out);
}

py::array_t<double, py::array::c_style> double_array_arg(const py::handle& value, const char* what) {
  py::kwargs as_double;
  as_double["dtype"] = "float64";
  const py::array a = as_numpy(value, what, "a float64 array", as_double);
  require_1d_contiguous(a, what);
  if (a.dtype().kind() != 'f' || a.itemsize() != 8) {
    throw py::value_error(
        fmt::format("{}: dtype {}, expected float64 (probabilities and rewards are doubles)", what, dtype_name(a)));
  }
  return py::array_t<double, py::array::c_style>(py::reinterpret_borrow<py::object>(a));
}

void selection_arg(const py::handle& value, const std::string& what, std::size_t size,
                   std::vector<std::uint32_t>& out) {
  const py::array a = as_numpy(value, what.c_str(), "a boolean mask or an array of state indices");
  out.clear();
  if (a.dtype().kind() == 'b') {
    require_1d_contiguous(a, what);
    if (static_cast<std::size_t>(a.size()) != size) {
      throw py::value_error(fmt::format("{}: a boolean mask of {} entries for {} states", what, a.size(), size));
    }
    const bool* mask = static_cast<const bool*>(a.data());
    for (std::size_t i = 0; i < size; ++i) {
      if (mask[i]) out.push_back(static_cast<std::uint32_t>(i));
    }
    return;
  }
  if (a.size() == 0) return;  // an empty list: no state
  integer_array(a, what, size == 0 ? 0 : size - 1, out);
}

}  // namespace carepath::python
