/// @file embedded_python.hpp
/// The Python interpreter embedded in a resbed process (the launcher for
/// validation and inproc runs, resbed-agent, resbed-attacker), started once
/// on first use, and what the Python kinds share: importing a user's module
/// from its scenario's search path, naming a Python exception by the file
/// and line where it was raised, turning a scenario's free-form `params:`
/// into Python values.
///
/// The interpreter is Debian's /usr/bin/python3 (its libpython is what the
/// processes link), started isolated from the environment: PYTHONPATH,
/// PYTHONHOME, the user's site directory and hash randomisation are ignored
/// (hash seed 0), so the same scenario imports the same code and iterates
/// sets in the same order in every process and every repetition. The
/// system's dist-packages (numpy) are on the path. No signal handlers are
/// installed (the processes own SIGINT/SIGTERM), and the interpreter is never
/// finalised. Python runs on whichever thread delivers a step (the DDS
/// transports call the node from their listener threads, inproc from the
/// launcher's), one at a time, each call inside a GilHold; a thread's Python
/// thread state is made once and kept, so a step pays only the GIL's
/// acquire and release.
///
/// Python code can `import resbed` (a module built into the process):
///   resbed.zoh(M, N, h) -> (Phi, Gamma)   the exact zero-order-hold
///                                         discretisation resbed's kinds use (zoh.hpp)
///   resbed.DROP                           what an attack returns to drop a sample
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "resbed/errors.hpp"

namespace resbed::spec {
struct Node;
}

namespace resbed::python {

namespace py = pybind11;

/// Starts the interpreter if it is not running yet (and releases the GIL).
void ensure_interpreter();

/// Holds the GIL for its scope, on any thread, starting the interpreter
/// first if needed. Nests. Every use of a Python object (destruction
/// included) happens inside one.
class GilHold {
 public:
  GilHold();
  GilHold(const GilHold&) = delete;
  GilHold& operator=(const GilHold&) = delete;

 private:
  struct Started {
    Started() { ensure_interpreter(); }
  } started_;
  py::gil_scoped_acquire acquire_;
};

/// Why a module could not be imported, or an object not used as declared.
class PythonProblem : public Error {
 public:
  using Error::Error;
};

/// Imports `module` with the directories `search_path` at the front of
/// sys.path (each added once). Throws PythonProblem with the Python error
/// ("ModuleNotFoundError: No module named 'x' (searched: /a, /b)",
/// "SyntaxError: invalid syntax (/a/x.py:3)").
py::module_ import_module(const std::string& module, const std::vector<std::string>& search_path);

/// The Python exception being handled, as one line: "ValueError: bad shape
/// at /a/x.py:12 in step" (the last frame of its traceback: where it was
/// raised), or without a location if it has no traceback.
std::string describe(const py::error_already_set& e);

/// Why `callable(None, ...)` with `args` arguments would not bind
/// (inspect.signature().bind, nothing is called), or "" (also when Python
/// cannot tell, for a builtin).
std::string binding_problem(py::handle callable, int args);

/// A free-form scenario value as Python: a map is a dict, a list a list, a
/// plain scalar an int, float, bool or None when it reads as one, any other
/// scalar (and every quoted one) a str.
py::object to_python(const spec::Node& tree);

/// The directory of `file` as an absolute path, and `path` resolved against
/// it (absolute paths unchanged), normalised.
std::string directory_of(const std::string& file);
std::string resolve_against(const std::string& path, const std::string& file);

}  // namespace resbed::python
