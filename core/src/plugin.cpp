/// @file plugin.cpp
/// Loading plugins (plugin.hpp): dlopen, the entry point's checks, staged
/// registration, SHA-256 of the file (OpenSSL's libcrypto).
#include "resbed/plugin.hpp"

#include <dlfcn.h>
#include <openssl/evp.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "resbed/registry.hpp"

namespace resbed {

namespace fs = std::filesystem;

namespace {
std::string named(const std::string& path) { return "plugin '" + path + "'"; }
}  // namespace

PluginLibrary::PluginLibrary(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw PluginError(named(path) + ": no such file");
  path_ = fs::canonical(path, ec).string();
  if (ec) path_ = fs::absolute(path).string();
  ::dlerror();
  handle_ = ::dlopen(path_.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) {
    const char* why = ::dlerror();
    throw PluginError(named(path) + ": not a loadable shared library (" + std::string(why ? why : "dlopen failed") + ")");
  }
  using Entry = const resbed_plugin_info* (*)();
  auto entry = reinterpret_cast<Entry>(::dlsym(handle_, "resbed_plugin_entry"));
  if (entry == nullptr) {
    ::dlclose(handle_);
    throw PluginError(named(path) + ": not a resbed plugin (it exports no resbed_plugin_entry; define one with RESBED_PLUGIN)");
  }
  info_ = entry();
  std::string problem;
  if (info_ == nullptr || info_->register_kinds == nullptr)
    problem = "its entry point returns no registration function";
  else if (info_->abi_version != RESBED_PLUGIN_ABI_VERSION)
    problem = "built for plugin ABI version " + std::to_string(info_->abi_version) + ", this resbed loads version " +
              std::to_string(RESBED_PLUGIN_ABI_VERSION) + " (rebuild it against this resbed)";
  else if (info_->resbed_release == nullptr || std::string(info_->resbed_release) != RESBED_RELEASE)
    problem = "built against resbed " + std::string(info_->resbed_release ? info_->resbed_release : "?") +
              ", this is resbed " + RESBED_RELEASE + " (rebuild it against this resbed)";
  if (!problem.empty()) {
    ::dlclose(handle_);
    throw PluginError(named(path) + ": " + problem);
  }
}

PluginLibrary::~PluginLibrary() {
  if (handle_ != nullptr) ::dlclose(handle_);
}

std::string sha256_of_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path);
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw Error("sha256: cannot initialise");
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    if (in.gcount() > 0 && EVP_DigestUpdate(ctx.get(), buffer, static_cast<size_t>(in.gcount())) != 1)
      throw Error("sha256: update failed");
  }
  if (in.bad()) throw Error("cannot read " + path);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (EVP_DigestFinal_ex(ctx.get(), digest, &size) != 1) throw Error("sha256: final failed");
  std::string hex;
  char byte[3];
  for (unsigned int i = 0; i < size; ++i) {
    std::snprintf(byte, sizeof byte, "%02x", digest[i]);
    hex += byte;
  }
  return hex;
}

void load_plugin(Registry& registry, const std::string& path) {
  auto library = std::make_shared<PluginLibrary>(path);
  for (const LoadedPlugin& p : registry.plugins())
    if (p.path == library->path()) return;  // already loaded (the same file named twice)
  // Registered into a copy first: a kind name that is taken leaves the registry as it was.
  Registry staged = registry;
  staged.set_origin(library->path());
  try {
    library->info().register_kinds(staged);
  } catch (const std::exception& e) {
    std::string why = e.what();
    if (why.rfind("registry: ", 0) == 0) why = why.substr(10);
    throw PluginError(named(path) + ": " + why);
  }
  staged.set_origin("built-in");
  staged.keep(library, LoadedPlugin{library->info().name ? library->info().name : "", library->path(),
                                    sha256_of_file(library->path())});
  registry = std::move(staged);
}

void load_plugins_from_environment(Registry& registry) {
  const char* value = std::getenv("RESBED_PLUGIN_PATH");
  if (value == nullptr) return;
  std::stringstream list(value);
  std::string entry;
  while (std::getline(list, entry, ':'))
    if (!entry.empty()) {
      try {
        load_plugin(registry, entry);
      } catch (const PluginError& e) {
        throw PluginError(std::string("RESBED_PLUGIN_PATH: ") + e.what());
      }
    }
}

}  // namespace resbed
