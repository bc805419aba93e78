/// @file fmu_instance.cpp
#include "plant/fmu/fmu_instance.hpp"

#include <dlfcn.h>
#include <spdlog/spdlog.h>

#include <cstdarg>
#include <cstdio>
#include <cstdlib>

#include "resbed/errors.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed::fmu {

namespace {

const char* status_name(fmi2Status s) {
  switch (s) {
    case fmi2OK: return "fmi2OK";
    case fmi2Warning: return "fmi2Warning";
    case fmi2Discard: return "fmi2Discard";
    case fmi2Error: return "fmi2Error";
    case fmi2Fatal: return "fmi2Fatal";
    case fmi2Pending: return "fmi2Pending";
  }
  return "an unknown status";
}

/// fmi2CallbackLogger: formats the message and hands it to its instance.
void logger(fmi2ComponentEnvironment env, fmi2String /*instance*/, fmi2Status status, fmi2String category,
            fmi2String message, ...) {
  char text[2048];
  va_list args;
  va_start(args, message);
  std::vsnprintf(text, sizeof text, message != nullptr ? message : "", args);
  va_end(args);
  static_cast<FmuInstance*>(env)->log(status, category != nullptr ? category : "", text);
}

template <class F>
void resolve(const SharedLibrary& lib, F& f, const char* name) {
  f = reinterpret_cast<F>(lib.symbol(name));
}

}  // namespace

SharedLibrary::SharedLibrary(const std::string& path) : path_(path) {
  handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) throw RunError(std::string("cannot load the FMU's library: ") + dlerror());
}

SharedLibrary::~SharedLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

void* SharedLibrary::symbol(const std::string& name) const {
  dlerror();
  void* s = dlsym(handle_, name.c_str());
  if (s == nullptr) throw RunError("the FMU's library '" + path_ + "' does not export " + name);
  return s;
}

FmuInstance::FmuInstance(const std::string& folder, const ModelDescription& md, Interface iface,
                         const std::string& instance_name)
    : model_(md.model_name),
      library_(folder + "/binaries/linux64/" + md.offers(iface)->model_identifier + ".so"),
      callbacks_{logger, std::calloc, std::free, nullptr, this} {
  resolve(library_, api_.GetVersion, "fmi2GetVersion");
  resolve(library_, api_.Instantiate, "fmi2Instantiate");
  resolve(library_, api_.FreeInstance, "fmi2FreeInstance");
  resolve(library_, api_.SetupExperiment, "fmi2SetupExperiment");
  resolve(library_, api_.EnterInitializationMode, "fmi2EnterInitializationMode");
  resolve(library_, api_.ExitInitializationMode, "fmi2ExitInitializationMode");
  resolve(library_, api_.Terminate, "fmi2Terminate");
  resolve(library_, api_.GetReal, "fmi2GetReal");
  resolve(library_, api_.SetReal, "fmi2SetReal");
  if (iface == Interface::kModelExchange) {
    resolve(library_, api_.EnterEventMode, "fmi2EnterEventMode");
    resolve(library_, api_.NewDiscreteStates, "fmi2NewDiscreteStates");
    resolve(library_, api_.EnterContinuousTimeMode, "fmi2EnterContinuousTimeMode");
    resolve(library_, api_.CompletedIntegratorStep, "fmi2CompletedIntegratorStep");
    resolve(library_, api_.SetTime, "fmi2SetTime");
    resolve(library_, api_.SetContinuousStates, "fmi2SetContinuousStates");
    resolve(library_, api_.GetDerivatives, "fmi2GetDerivatives");
    resolve(library_, api_.GetEventIndicators, "fmi2GetEventIndicators");
    resolve(library_, api_.GetContinuousStates, "fmi2GetContinuousStates");
  } else {
    resolve(library_, api_.DoStep, "fmi2DoStep");
  }
  const std::string version = api_.GetVersion();
  if (version != "2.0") throw RunError("FMU '" + model_ + "': fmi2GetVersion says '" + version + "', not 2.0");
  const std::string resources = "file://" + folder + "/resources";
  component_ = api_.Instantiate(instance_name.c_str(),
                                iface == Interface::kModelExchange ? fmi2ModelExchange : fmi2CoSimulation,
                                md.guid.c_str(), resources.c_str(), &callbacks_, fmi2False, fmi2True);
  if (component_ == nullptr)
    throw RunError("FMU '" + model_ + "': fmi2Instantiate failed" + (last_message_.empty() ? "" : ": " + last_message_));
}

FmuInstance::~FmuInstance() {
  if (component_ != nullptr) api_.FreeInstance(component_);
}

void FmuInstance::log(fmi2Status status, const char* category, const std::string& message) {
  const std::string line = "FMU '" + model_ + "' [" + status_name(status) + "] " + category + ": " + message;
  if (status == fmi2OK) spdlog::info("{}", line);
  else if (status == fmi2Warning) spdlog::warn("{}", line);
  else spdlog::error("{}", line);
  const bool problem = status != fmi2OK;
  if (problem || !last_is_problem_) {
    last_message_ = message;
    last_is_problem_ = problem;
  }
}

void FmuInstance::check(fmi2Status status, const char* function, double t) const {
  if (status == fmi2OK || status == fmi2Warning) return;
  throw RunError("plant: FMU '" + model_ + "': " + function + " returned " + status_name(status) + " at t = " +
                 spec::fmt(t) + " s" + (last_message_.empty() ? " (it logged nothing)" : ": " + last_message_));
}

void FmuInstance::get(const std::vector<fmi2ValueReference>& vrs, double* values, double t) const {
  if (!vrs.empty()) check(api_.GetReal(component_, vrs.data(), vrs.size(), values), "fmi2GetReal", t);
}

void FmuInstance::set(const std::vector<fmi2ValueReference>& vrs, const double* values, double t) const {
  if (!vrs.empty()) check(api_.SetReal(component_, vrs.data(), vrs.size(), values), "fmi2SetReal", t);
}

}  // namespace resbed::fmu
