// Shared pieces of carepath's Python bindings (pybind11): the environment handle every planner object keeps
// alive, the one-thread-at-a-time guard of objects with mutable workspaces, and node and array arguments.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/heat_overlay.hpp>
#include <carepath/mdp/model.hpp>
#include <carepath/mdp/model_analysis.hpp>
#include <carepath/mdp/prism_language.hpp>
#include <carepath/planner/profile.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

namespace carepath::python {

namespace py = pybind11;

/// carepath.core.Environment: the immutable home, where it was read from, and the reader's warnings. Planner
/// objects hold a shared_ptr to it, so an environment lives as long as anything that plans on it.
struct Environment {
  core::Environment environment;
  std::string source;  ///< the file it was read from, or "<dict>" / the name given
  std::vector<std::string> warnings;
};
using EnvironmentPtr = std::shared_ptr<Environment>;  // immutable: only read-only properties are bound

/// carepath.core.HeatOverlay: an overlay over one environment (kept alive by it).
struct HeatOverlay {
  explicit HeatOverlay(EnvironmentPtr env) : environment(std::move(env)), overlay(environment->environment) {}
  EnvironmentPtr environment;
  core::HeatOverlay overlay;
};

/// carepath.mdp.Model: an immutable model; for a PRISM-language model also what it was built from, so that
/// check() can read full PRISM properties over it (with the model's constants).
/// What check() keeps of a model between calls (mdp::ModelAnalysis), made at the first check. One thread
/// uses it at a time: a check that finds it in use by another thread runs without it (same answer).
struct KeptAnalysis {
  std::mutex in_use;
  std::unique_ptr<mdp::ModelAnalysis> analysis;
};

struct Model {
  std::shared_ptr<const mdp::Model> model;
  std::shared_ptr<const mdp::prism::ModelSource> source;                  ///< PRISM-language models only
  std::shared_ptr<const mdp::prism::BuiltModel> built;                    ///< PRISM-language models only
  mdp::prism::ConstantValues constants;                                   ///< the constants it was built with
  std::shared_ptr<KeptAnalysis> kept = std::make_shared<KeptAnalysis>();  ///< shared by copies (same model)
};

/// Objects with a mutable workspace (Validator, Planner, Solver, ...) are one-per-thread, as in C++. Their
/// methods release the GIL, so two Python threads could enter one object at once: this guard turns that into
/// a RuntimeError instead of a data race.
class ExclusiveUse {
 public:
  class Scope {
   public:
    Scope(ExclusiveUse& use, const char* what);
    ~Scope() { use_->busy_.store(false, std::memory_order_release); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    ExclusiveUse* use_;
  };

 private:
  std::atomic<bool> busy_{false};
};

/// The profile named `name` ("paper", "york2022"); ValueError otherwise.
[[nodiscard]] planner::Profile profile_arg(const std::string& name);

/// A node id argument: a Python int that is a node of the environment; ValueError naming `what` otherwise.
[[nodiscard]] core::NodeId node_arg(const core::Environment& env, const py::handle& value, const char* what);

/// An argument's name for messages, "paths" or "paths[3]": formatted only when an error is raised (a batch of
/// paths must not pay a string per path).
struct ArgName {
  ArgName(const char* base_name) : base(base_name) {}  // NOLINT(google-explicit-constructor): a name is a name
  ArgName(const char* base_name, std::size_t i) : base(base_name), index(static_cast<std::ptrdiff_t>(i)) {}
  [[nodiscard]] std::string str() const;
  const char* base;
  std::ptrdiff_t index = -1;
};

/// A path argument (a sequence of ints or a 1-D integer numpy array) into `out` (cleared first; its capacity
/// reused). Every id must be a node of the environment: ValueError "<what>[i]: node 99 is not in ..." otherwise.
void path_arg(const core::Environment& env, const py::handle& value, const ArgName& what,
              std::vector<core::NodeId>& out);

/// The overlay of a `heat` argument (None or a HeatOverlay of the same environment), else ValueError.
[[nodiscard]] const core::HeatOverlay* heat_arg(const Environment& env, const py::handle& heat);

/// A 1-D numpy array viewing `data` without a copy, kept valid by `owner` (a Python object owning the memory);
/// read-only unless `writeable`.
template <class T>
[[nodiscard]] py::array_t<T> view(std::span<const T> data, const py::handle& owner, bool writeable = false) {
  py::array_t<T> a({static_cast<py::ssize_t>(data.size())}, {static_cast<py::ssize_t>(sizeof(T))}, data.data(), owner);
  if (!writeable) py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// A 1-D numpy array owning a copy of `data`.
template <class T>
[[nodiscard]] py::array_t<T> copy_array(std::span<const T> data) {
  py::array_t<T> a(static_cast<py::ssize_t>(data.size()));
  std::copy(data.begin(), data.end(), a.mutable_data());
  return a;
}

/// An index array argument (integer dtype, 1-D, C-contiguous) as 32-bit unsigned values, copied into `out`.
/// `what` names the argument in errors: a float or object dtype, 2-D, a strided view, a negative value or one
/// above 2^32 - 1 is a ValueError (TypeError for a non-array that numpy cannot read as integers).
void index_array_arg(const py::handle& value, const char* what, std::vector<std::uint32_t>& out);
/// A float64 array argument (1-D, C-contiguous): a view of it, valid while `value` lives. Other dtypes, strided
/// views and 2-D arrays are refused by name.
[[nodiscard]] py::array_t<double, py::array::c_style> double_array_arg(const py::handle& value, const char* what);
/// A boolean mask (bool dtype, length `size`) or an array of indices (integer dtype, each < size) as a list of
/// the indices it selects.
void selection_arg(const py::handle& value, const std::string& what, std::size_t size, std::vector<std::uint32_t>& out);

void bind_core(py::module_& m);
void bind_planner(py::module_& m);
void bind_mdp(py::module_& m);

}  // namespace carepath::python
