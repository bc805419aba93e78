/// @file embedded_python.cpp
#include "python/embedded_python.hpp"

#include <pybind11/eigen.h>
#include <pybind11/embed.h>

#include <charconv>
#include <cmath>
#include <filesystem>

#include "resbed/spec/node.hpp"
#include "resbed/zoh.hpp"

namespace resbed::python {

namespace {

/// The object attacks return to drop a sample (resbed.DROP).
struct DropMarker {};

}  // namespace

}  // namespace resbed::python

PYBIND11_EMBEDDED_MODULE(resbed, m) {
  namespace py = pybind11;
  m.doc() = "resbed's helpers for Python agent and attack kinds (built into the resbed processes)";
  m.def(
      "zoh",
      [](const Eigen::MatrixXd& M, const Eigen::MatrixXd& N, double h) {
        const resbed::ZohDiscretisation d = resbed::zoh_discretise(M, N, h);
        return py::make_tuple(d.Phi, d.Gamma);
      },
      py::arg("M"), py::arg("N"), py::arg("h"),
      "(Phi, Gamma): Phi = e^{M h}, Gamma = int_0^h e^{M s} ds N, the exact zero-order hold (one Van Loan exponential)");
  py::class_<resbed::python::DropMarker>(m, "_Drop").def("__repr__", [](const resbed::python::DropMarker&) {
    return std::string("resbed.DROP");
  });
  m.attr("DROP") = resbed::python::DropMarker{};
}

namespace resbed::python {

void ensure_interpreter() {
  if (Py_IsInitialized()) return;
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer (CI's sanitizer pass) Python allocates with malloc,
  // what PYTHONMALLOC=malloc does and the isolated configuration ignores:
  // pymalloc's arenas are mmap'ed, invisible to LeakSanitizer, which would
  // report everything reachable only through them (megabytes, numpy's and
  // OpenSSL's module state included) as leaked. What remains of the never
  // finalized interpreter's own is tools/lsan-suppressions.txt's.
  PyPreConfig preconfig;
  PyPreConfig_InitIsolatedConfig(&preconfig);
  preconfig.allocator = PYMEM_ALLOCATOR_MALLOC;
  if (PyStatus pre = Py_PreInitialize(&preconfig); PyStatus_Exception(pre))
    throw PythonProblem(std::string("cannot pre-initialise the Python interpreter: ") +
                        (pre.err_msg ? pre.err_msg : "unknown error"));
#endif
  PyConfig config;
  PyConfig_InitIsolatedConfig(&config);
  config.use_hash_seed = 1;
  config.hash_seed = 0;
  config.write_bytecode = 0;
  config.install_signal_handlers = 0;
  config.site_import = 1;
  config.user_site_directory = 0;
  config.parse_argv = 0;
  PyStatus status = PyConfig_SetBytesString(&config, &config.program_name, RESBED_PYTHON_EXECUTABLE);
  if (!PyStatus_Exception(status)) status = Py_InitializeFromConfig(&config);
  PyConfig_Clear(&config);
  if (PyStatus_Exception(status))
    throw PythonProblem(std::string("cannot start the Python interpreter ") + RESBED_PYTHON_EXECUTABLE + ": " +
                        (status.err_msg ? status.err_msg : "unknown error"));
  PyEval_SaveThread();  // from now on, whoever calls Python holds a GilHold
}

GilHold::GilHold() {
  // Keep this thread's thread state for the life of the process (a step
  // would otherwise create and destroy one).
  thread_local bool kept = false;
  if (!kept) {
    acquire_.inc_ref();
    kept = true;
  }
}

std::string describe(const py::error_already_set& e) {
  std::string text = e.type() ? py::str(e.type().attr("__name__")).cast<std::string>() : std::string("exception");
  if (e.value()) {
    // A SyntaxError names its own file and line; its str() includes them.
    const std::string value = py::str(e.value()).cast<std::string>();
    if (!value.empty()) text += ": " + value;
  }
  // A SyntaxError is located in the file it could not compile.
  if (e.matches(PyExc_SyntaxError) && py::hasattr(e.value(), "filename") && !e.value().attr("filename").is_none())
    return text + " at " + py::str(e.value().attr("filename")).cast<std::string>() + ":" +
           py::str(e.value().attr("lineno")).cast<std::string>();
  // Otherwise the last frame of the traceback that is not the import machinery's.
  std::string location;
  for (py::object tb = e.trace(); tb && !tb.is_none(); tb = tb.attr("tb_next")) {
    const py::object code = tb.attr("tb_frame").attr("f_code");
    const std::string file = py::str(code.attr("co_filename")).cast<std::string>();
    if (file.rfind("<frozen ", 0) == 0) continue;
    location = " at " + file + ":" + std::to_string(tb.attr("tb_lineno").cast<int>()) + " in " +
               py::str(code.attr("co_name")).cast<std::string>();
  }
  return text + location;
}

py::module_ import_module(const std::string& module, const std::vector<std::string>& search_path) {
  GilHold gil;
  try {
    py::list path = py::module_::import("sys").attr("path");
    // Front of sys.path, in the given order, each once.
    for (auto it = search_path.rbegin(); it != search_path.rend(); ++it) {
      const py::str dir(*it);
      if (path.contains(dir)) path.attr("remove")(dir);
      path.insert(0, dir);
    }
    return py::module_::import(module.c_str());
  } catch (py::error_already_set& e) {
    std::string searched;
    for (const std::string& dir : search_path) searched += (searched.empty() ? "" : ", ") + dir;
    const bool not_found = e.matches(PyExc_ModuleNotFoundError);
    throw PythonProblem("cannot import module '" + module + "': " + describe(e) +
                        (not_found ? " (searched first: " + searched + ")" : ""));
  }
}

std::string binding_problem(py::handle callable, int args) {
  try {
    const py::object signature = py::module_::import("inspect").attr("signature")(callable);
    py::tuple probe(args);
    for (int i = 0; i < args; ++i) probe[i] = py::none();
    signature.attr("bind")(*probe);
    return "";
  } catch (py::error_already_set& e) {
    if (e.matches(PyExc_TypeError)) return py::str(e.value()).cast<std::string>();
    if (e.matches(PyExc_ValueError)) return "";  // no signature (a builtin): cannot tell
    throw;
  }
}

py::object to_python(const spec::Node& n) {
  switch (n.kind) {
    case spec::Node::Kind::kNull: return py::none();
    case spec::Node::Kind::kScalar: {
      if (!n.is_plain_scalar()) return py::str(n.scalar);
      const std::string& s = n.scalar;
      if (s == "true" || s == "True") return py::bool_(true);
      if (s == "false" || s == "False") return py::bool_(false);
      if (s == "null" || s == "~") return py::none();
      long long i = 0;
      const char* begin = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
      const char* end = s.data() + s.size();
      if (auto r = std::from_chars(begin, end, i); r.ec == std::errc() && r.ptr == end) return py::int_(i);
      double d = 0.0;
      if (auto r = std::from_chars(begin, end, d); r.ec == std::errc() && r.ptr == end && std::isfinite(d))
        return py::float_(d);
      return py::str(s);
    }
    case spec::Node::Kind::kSeq: {
      py::list out;
      for (const spec::Node& item : n.items) out.append(to_python(item));
      return out;
    }
    case spec::Node::Kind::kMap: {
      py::dict out;
      for (std::size_t i = 0; i < n.keys.size(); ++i) out[py::str(n.keys[i])] = to_python(n.values[i]);
      return out;
    }
  }
  return py::none();
}

std::string directory_of(const std::string& file) {
  namespace fs = std::filesystem;
  return fs::absolute(fs::path(file)).parent_path().lexically_normal().string();
}

std::string resolve_against(const std::string& path, const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const fs::path resolved = p.is_absolute() ? p : fs::path(directory_of(file)) / p;
  std::string out = resolved.lexically_normal().string();
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

}  // namespace resbed::python
