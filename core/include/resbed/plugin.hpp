/// @file plugin.hpp
/// Plugins: shared libraries, built outside resbed's tree against its
/// installed package (`find_package(resbed)`, `resbed_add_plugin()`), that
/// register plant, agent, design and attack kinds through the same typed
/// definitions as the built-in ones (registry.hpp).
///
/// A plugin exports one C entry point, `resbed_plugin_entry`, defined by
/// RESBED_PLUGIN(name, function): it returns the plugin's ABI version, the
/// resbed release it was built against, its name and its registration
/// function. Every process loads the same plugins before it parses a
/// scenario: the scenario's `plugins:` (paths relative to the scenario
/// file), `--plugin PATH` and the `:`-separated RESBED_PLUGIN_PATH. A plugin
/// is checked before anything starts: a missing file, a library that is not
/// a resbed plugin, another ABI version or release, or a kind name that is
/// already registered each fail naming the plugin (exit 2), and then the
/// registry is left as it was.
///
/// Why the registry can be shared: resbed_core is a shared library and holds
/// the process-wide registry(); the programs and every plugin link that one
/// libresbed_core.so, so a plugin's registration lands in the registry the
/// program reads. The registry keeps the libraries loaded (a kind's
/// functions are the plugin's code) until it is destroyed itself.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "resbed/errors.hpp"
#include "resbed/version.hpp"

namespace resbed {
class Registry;
}

/// The ABI of the entry point and of the registry types it passes. Raised
/// whenever resbed_plugin_info or the registry's kind types change layout.
#define RESBED_PLUGIN_ABI_VERSION 1

extern "C" {
/// What a plugin's entry point returns.
struct resbed_plugin_info {
  unsigned abi_version;                                   ///< RESBED_PLUGIN_ABI_VERSION it was built with
  const char* resbed_release;                             ///< RESBED_RELEASE it was built against
  const char* name;                                       ///< the plugin's name (`resbed kinds`, summary.json)
  void (*register_kinds)(resbed::Registry& registry);     ///< registers its kinds
};
}

/// Defines the entry point of a plugin: RESBED_PLUGIN("my_kinds", register_my_kinds).
#define RESBED_PLUGIN(plugin_name, register_function)                                              \
  extern "C" __attribute__((visibility("default"))) const resbed_plugin_info* resbed_plugin_entry() { \
    static const resbed_plugin_info info{RESBED_PLUGIN_ABI_VERSION, RESBED_RELEASE, plugin_name,      \
                                         register_function};                                          \
    return &info;                                                                                     \
  }

namespace resbed {

/// A plugin that cannot be used (exit 2, before anything starts).
class PluginError : public Error {
 public:
  using Error::Error;
};

/// An open shared library (dlopen), closed when the last owner lets it go.
class PluginLibrary {
 public:
  /// @throws PluginError (missing file, not loadable, not a plugin, other ABI or release).
  explicit PluginLibrary(const std::string& path);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const std::string& path() const { return path_; }  ///< canonical absolute path
  const resbed_plugin_info& info() const { return *info_; }

 private:
  std::string path_;
  void* handle_ = nullptr;
  const resbed_plugin_info* info_ = nullptr;
};

/// A loaded plugin, as recorded in summary.json.
struct LoadedPlugin {
  std::string name;
  std::string path;    ///< canonical absolute path
  std::string sha256;  ///< of the file's bytes, hex
};

/// Loads `path` (a file; relative paths against the working directory) into
/// `registry`: its kinds get the plugin's path as their origin. Loading the
/// same file again does nothing. @throws PluginError naming the plugin; the
/// registry is then unchanged.
void load_plugin(Registry& registry, const std::string& path);
/// load_plugin() for each entry of RESBED_PLUGIN_PATH (`:`-separated; empty entries skipped).
void load_plugins_from_environment(Registry& registry);

/// SHA-256 of a file's bytes, lower-case hex. @throws Error if it cannot be read.
std::string sha256_of_file(const std::string& path);

}  // namespace resbed
