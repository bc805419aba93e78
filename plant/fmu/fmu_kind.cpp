/// @file fmu_kind.cpp
/// Plant kind `fmu` (fmu_spec.hpp): its field list, the validation of the
/// FMU against the scenario before anything starts, descriptor and model.
#include <algorithm>
#include <cstdlib>
#include <map>
#include <filesystem>

#include "plant/fmu/fmu_archive.hpp"
#include "plant/fmu/fmu_plant.hpp"
#include "plant/reference_kinds.hpp"
#include "resbed/registry.hpp"
#include "resbed/spec/archives.hpp"
#include "resbed/spec/reader.hpp"

namespace resbed {

namespace {

using spec::Archive;
using spec::field;

/// The largest modelDescription.xml read (a limit, like every file resbed reads).
constexpr std::size_t kMaxModelDescription = std::size_t{16} << 20;

void names_field(Archive& a, const std::string& key, std::vector<std::string>& names, spec::FieldOptions o) {
  a.visit_list(key, names, [](Archive& a, std::string& s, std::size_t) { a.visit("", s, field("an FMU variable name").not_empty()); }, o);
}

/// A list of channels, each a list of FMU variable names.
void channels_field(Archive& a, const std::string& key, std::vector<std::vector<std::string>>& channels,
                    spec::FieldOptions o) {
  a.visit_list(key, channels, [](Archive& a, std::vector<std::string>& ch, std::size_t) {
    names_field(a, "", ch, field("the channel's variables, in row order"));
  }, o);
}

void fmu_fields(Archive& a, FmuSpec& s, const PlantParseContext& ctx) {
  a.visit("path", s.path, field("the .fmu file (FMI 2.0), relative to the scenario file").required().not_empty());
  a.visit("interface", s.interface, kFmuInterfaces,
          field("model_exchange (resbed's CVODE) or co_simulation (fmi2DoStep per step); default: what the FMU "
                "offers, Model Exchange preferred"));
  a.visit_list("parameters", s.parameters, [](Archive& a, FmuParameter& p, std::size_t) {
    a.visit("name", p.name, field("an FMU variable (a parameter or a variable with a start value)").required().not_empty());
    a.visit("value", p.value, field("its value, set before initialisation").required());
  }, field("FMU variables set before fmi2EnterInitializationMode"));
  channels_field(a, "inputs", s.inputs, field("per actuation channel, the FMU input variables it drives"));
  // At most one sensor per agent; an agent without one (a leader that only
  // transmits) has none here.
  std::map<int, std::size_t> seen;
  const std::string n = std::to_string(ctx.agent_count);
  a.visit_list("sensors", s.sensors, [&](Archive& a, FmuSensorSpec& sensor, std::size_t i) {
    a.visit("agent", sensor.agent, field("the agent that receives this sensor").required());
    a.check(sensor.agent >= 1 && sensor.agent <= ctx.agent_count, "agent",
            "agent id must be in 1.." + n + ", got " + std::to_string(sensor.agent));
    const auto [first, fresh] = seen.emplace(sensor.agent, i);
    a.check(fresh, "agent", "duplicate sensor for agent " + std::to_string(sensor.agent) + " (also sensors[" +
                                std::to_string(first->second) + "])");
    channels_field(a, "channels", sensor.channels, field("the sensor's channels, each a list of FMU output variables").required());
    a.check(!sensor.channels.empty(), "channels", "a sensor needs at least one channel");
  }, field("the sensors: at most one per agent, each {agent, channels}").required());
  if (a.reading())
    std::stable_sort(s.sensors.begin(), s.sensors.end(), [](const FmuSensorSpec& x, const FmuSensorSpec& y) { return x.agent < y.agent; });
  names_field(a, "state_names", s.state_names, field("the recorded true state: FMU variables (default: the continuous states)"));
  a.visit("compared_states", s.compared_states,
          field("the leading state_names entries the agents estimate (mse metrics; 0: none)").non_negative());
  a.visit_map("noise", s.noise, [&](Archive& a, FmuNoiseSpec& n) {
    a.visit("kind", n.noise.kind, kNoiseKinds, field("w: none, or uniform in the ball ||w||^2 <= bound_sq"));
    const bool ball = n.noise.kind == NoiseSpec::Kind::kUniformBall;
    a.visit("bound_sq", n.noise.bound_sq, (ball ? field("w_m^2").required() : field("w_m^2")).non_negative());
    names_field(a, "inputs", n.inputs, ball ? field("the FMU input variables w is written to").required()
                                            : field("the FMU input variables w is written to"));
    a.check(!ball || !n.inputs.empty(), "inputs", "uniform_ball noise needs at least one FMU input variable");
    a.check(ball || n.noise.bound_sq == 0.0, "bound_sq", "has no effect with kind: none (set kind: uniform_ball)");
  }, field("process noise w, drawn by the plant node, written to FMU inputs"));
}

std::string folder_of_file(const std::string& file) {
  const std::size_t slash = file.rfind('/');
  return slash == std::string::npos ? std::string() : file.substr(0, slash + 1);
}

/// The variable `name` at `key`, with "did you mean" when it is not in the model.
const fmu::ScalarVariable& variable(const fmu::ModelDescription& md, const std::string& name, const std::string& key,
                                    const spec::FieldOrigins& at) {
  const fmu::ScalarVariable* v = md.find(name);
  if (v == nullptr)
    at.fail(key, "the FMU '" + md.model_name + "' has no variable '" + name + "'" + spec::suggestion(name, md.names()));
  if (!v->real) at.fail(key, "'" + name + "' is not a Real variable (resbed exchanges Real variables only)");
  return *v;
}

void require_causality(const fmu::ScalarVariable& v, const std::string& causality, const std::string& key,
                       const spec::FieldOrigins& at) {
  if (v.causality != causality)
    at.fail(key, "'" + v.name + "' is not an " + causality + " of the FMU (its causality is " + v.causality + ")");
}

void fmu_validate(FmuSpec& s, const PlantParseContext&, const spec::FieldOrigins& at) {
  namespace fs = std::filesystem;
  // path: relative to the file it is written in; absolute from here on (the
  // processes read the resolved scenario in the run directory).
  const spec::Node* pn = at.node("path");
  std::string path = s.path;
  if (path[0] != '/') {
    const std::string base = pn != nullptr && pn->file != "--set" ? folder_of_file(pn->file) : std::string();
    path = fs::absolute(fs::path(base + path)).lexically_normal().string();
  }
  s.path = path;
  try {
    fmu::FmuArchive archive(path);
    if (!archive.has("modelDescription.xml")) at.fail("path", "'" + path + "' has no modelDescription.xml (not an FMU)");
    s.description = fmu::parse_model_description(archive.read("modelDescription.xml", kMaxModelDescription));
    const fmu::ModelDescription& md = s.description;
    if (s.interface == FmuInterfaceChoice::kDefault)
      s.interface = md.model_exchange ? FmuInterfaceChoice::kModelExchange : FmuInterfaceChoice::kCoSimulation;
    const fmu::Interface iface = s.chosen();
    const fmu::InterfaceInfo* info = md.offers(iface);
    if (info == nullptr)
      at.fail(at.has("interface") ? "interface" : "path",
              std::string("the FMU '") + md.model_name + "' does not offer " + fmu::interface_name(iface) + " (it offers " +
                  (md.model_exchange ? "model_exchange" : "co_simulation") + ")");
    if (info->needs_execution_tool)
      at.fail("path", "the FMU '" + md.model_name + "' needs its modelling tool to run (needsExecutionTool); resbed "
                      "runs self-contained FMUs only");
    const std::string binary = "binaries/linux64/" + info->model_identifier + ".so";
    if (!archive.has(binary))
      at.fail("path", "'" + path + "' has no " + binary + " (no Linux 64-bit binary of " + fmu::interface_name(iface) + ")");
    if (iface == fmu::Interface::kModelExchange && md.states.empty())
      at.fail(at.has("interface") ? "interface" : "path",
              "the FMU '" + md.model_name + "' has no continuous states: use interface: co_simulation");
  } catch (const fmu::FmuError& e) {
    at.fail("path", e.what());
  }
  const fmu::ModelDescription& md = s.description;
  for (std::size_t i = 0; i < s.parameters.size(); ++i) {
    const std::string key = "parameters[" + std::to_string(i) + "].name";
    const fmu::ScalarVariable& v = variable(md, s.parameters[i].name, key, at);
    const bool settable = v.variability != "constant" &&
                          (v.causality == "parameter" || v.causality == "input" || v.initial == "exact" ||
                           v.initial == "approx" || (v.initial.empty() && v.start.has_value()));
    if (!settable)
      at.fail(key, "'" + v.name + "' cannot be set before initialisation (causality " + v.causality + ", variability " +
                       v.variability + (v.initial.empty() ? "" : ", initial " + v.initial) + ")");
  }
  for (std::size_t c = 0; c < s.inputs.size(); ++c)
    for (std::size_t r = 0; r < s.inputs[c].size(); ++r) {
      const std::string key = "inputs[" + std::to_string(c) + "][" + std::to_string(r) + "]";
      require_causality(variable(md, s.inputs[c][r], key, at), "input", key, at);
    }
  for (std::size_t r = 0; r < s.noise.inputs.size(); ++r) {
    const std::string key = "noise.inputs[" + std::to_string(r) + "]";
    require_causality(variable(md, s.noise.inputs[r], key, at), "input", key, at);
  }
  for (std::size_t k = 0; k < s.sensors.size(); ++k)
    for (std::size_t c = 0; c < s.sensors[k].channels.size(); ++c)
      for (std::size_t r = 0; r < s.sensors[k].channels[c].size(); ++r) {
        const std::string key =
            "sensors[" + std::to_string(k) + "].channels[" + std::to_string(c) + "][" + std::to_string(r) + "]";
        require_causality(variable(md, s.sensors[k].channels[c][r], key, at), "output", key, at);
      }
  if (s.state_names.empty())
    for (int i : md.states) s.state_names.push_back(md.variables[static_cast<std::size_t>(i)].name);
  for (std::size_t i = 0; i < s.state_names.size(); ++i) variable(md, s.state_names[i], "state_names[" + std::to_string(i) + "]", at);
  if (s.state_names.empty()) at.fail("state_names", "the FMU has no continuous states: name the variables to record");
  if (s.compared_states > static_cast<int>(s.state_names.size()))
    at.fail("compared_states", "is " + std::to_string(s.compared_states) + ", but state_names has " +
                                   std::to_string(s.state_names.size()) + " entries");
}

PlantDescriptor fmu_describe(const FmuSpec& s) {
  PlantDescriptor d;
  d.state_names = s.state_names;
  d.compared_state_size = s.compared_states;
  for (const auto& channel : s.inputs) d.input_channel_sizes.push_back(static_cast<int>(channel.size()));
  for (const FmuSensorSpec& sensor : s.sensors) {
    SensorDescriptor sd;
    sd.agent = sensor.agent;
    for (const auto& channel : sensor.channels) sd.channel_sizes.push_back(static_cast<int>(channel.size()));
    d.sensors.push_back(sd);
  }
  d.noise = s.noise.noise;
  return d;
}

}  // namespace

void register_fmu(Registry& registry) {
  PlantKind<FmuSpec> kind;
  kind.name = "fmu";
  kind.summary = "an FMI 2.0 FMU (Model Exchange through CVODE, or Co-Simulation): inputs, outputs as sensors";
  kind.fields = fmu_fields;
  kind.validate = fmu_validate;
  kind.describe = fmu_describe;
  kind.make_model = [](const FmuSpec& spec, const PlantSetup& setup) -> std::shared_ptr<const PlantModel> {
    namespace fs = std::filesystem;
    std::string folder;
    if (!setup.work_directory.empty()) {
      folder = setup.work_directory + "/fmu";
    } else {
      std::string pattern = (fs::temp_directory_path() / "resbed-fmu-XXXXXX").string();
      if (mkdtemp(pattern.data()) == nullptr) throw Error("fmu plant: cannot create a temporary folder");
      folder = pattern;
    }
    fs::remove_all(folder);
    return std::make_shared<fmu::FmuPlantModel>(spec, fs::absolute(folder).string(), setup.duration);
  };
  registry.add_plant(std::move(kind));
}

}  // namespace resbed
