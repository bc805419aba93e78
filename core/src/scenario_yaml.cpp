/// @file scenario_yaml.cpp
/// Canonical YAML of a validated Scenario: every default explicit,
/// agent_defaults merged in, topology as adjacency, attack selectors
/// expanded to explicit links. Doubles are written in shortest round-trip
/// form (std::to_chars), so loading the output again reproduces the
/// Scenario bit for bit.
#include <yaml-cpp/yaml.h>

#include <charconv>

#include "resbed/errors.hpp"
#include "resbed/scenario.hpp"

namespace resbed {

namespace {

std::string num(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void emit_vector(YAML::Emitter& e, const Eigen::VectorXd& v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) e << num(v(i));
  e << YAML::EndSeq;
}

void emit_matrix(YAML::Emitter& e, const Eigen::MatrixXd& M) {
  if (M.rows() == 0 || M.cols() == 0) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "zeros" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << M.rows() << M.cols() << YAML::EndSeq << YAML::EndMap;
    return;
  }
  if (M.rows() == 1) {
    e << YAML::Flow;
  }
  e << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < M.rows(); ++i) emit_vector(e, M.row(i).transpose());
  e << YAML::EndSeq;
}

template <typename T>
void kv(YAML::Emitter& e, const char* key, const T& value) {
  e << YAML::Key << key << YAML::Value << value;
}

void kv_num(YAML::Emitter& e, const char* key, double value) { kv(e, key, num(value)); }

void kv_matrix(YAML::Emitter& e, const char* key, const Eigen::MatrixXd& M) {
  e << YAML::Key << key << YAML::Value;
  emit_matrix(e, M);
}

void kv_vector(YAML::Emitter& e, const char* key, const Eigen::VectorXd& v) {
  e << YAML::Key << key << YAML::Value;
  emit_vector(e, v);
}

void emit_interval(YAML::Emitter& e, double a, double b) {
  e << YAML::Flow << YAML::BeginSeq << num(a) << num(b) << YAML::EndSeq;
}

void emit_integrator(YAML::Emitter& e, const IntegratorSpec& I) {
  e << YAML::Key << "integrator" << YAML::Value << YAML::BeginMap;
  kv_num(e, "rtol", I.rtol);
  kv_num(e, "atol", I.atol);
  kv_num(e, "max_internal_step", I.max_internal_step);
  kv(e, "max_num_steps", I.max_num_steps);
  e << YAML::EndMap;
}

/// The ch3_multi_disturbance plant in its own (per-sensor) form.
void emit_ch3_plant(YAML::Emitter& e, const PlantSpec& p) {
  const Ch3PlantSpec& c = p.ch3;
  kv_matrix(e, "A", p.linear.A);
  kv_matrix(e, "Bw", c.Bw);
  kv_matrix(e, "G", c.G);
  kv_matrix(e, "U1", c.U1);
  kv_matrix(e, "U2", c.U2);
  kv_num(e, "g_gain", c.g_gain);
  kv_num(e, "h_gain", c.h_gain);
  kv_num(e, "omega", c.omega);
  kv_num(e, "w_bound", c.w_bound);
  kv_num(e, "v_bound", c.v_bound);
  kv_vector(e, "x0", p.linear.x0);
  emit_integrator(e, p.integrator);
  e << YAML::Key << "sensors" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : p.linear.sensors) {
    e << YAML::BeginMap;
    kv(e, "agent", s.agent);
    kv_matrix(e, "C", s.channels.at(0).C);
    kv_matrix(e, "H", s.ch3.H);
    kv_matrix(e, "Dv", s.ch3.Dv);
    kv_matrix(e, "D1", s.ch3.D1);
    kv_matrix(e, "D2", s.ch3.D2);
    kv_matrix(e, "S", s.ch3.S);
    kv_vector(e, "d0", s.ch3.d0);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

void emit_ch3_agent(YAML::Emitter& e, const AgentSpec& a) {
  if (a.estimator == "hinf_baseline") {
    const HinfBaselineSpec& b = a.hinf_baseline;
    e << YAML::Key << "hinf_baseline" << YAML::Value << YAML::BeginMap;
    if (b.K.size()) kv_matrix(e, "K", b.K);
    if (b.M.size()) kv_matrix(e, "M", b.M);
    kv(e, "substeps", b.substeps);
    kv_vector(e, "x0", b.x0);
    e << YAML::EndMap;
    return;
  }
  const ThreeStageSpec& t = a.three_stage;
  e << YAML::Key << "three_stage" << YAML::Value << YAML::BeginMap;
  // Gains not designed yet stay absent (the loader accepts that; the estimator does not).
  for (const auto& [key, M] : {std::pair<const char*, const Eigen::MatrixXd*>{"K", &t.K}, {"M", &t.M}, {"L", &t.L},
                               {"Kn", &t.Kn}, {"Mn", &t.Mn}, {"J", &t.J}})
    if (M->size()) kv_matrix(e, key, *M);
  if (t.threshold > 0) kv_num(e, "threshold", t.threshold);
  kv_num(e, "epsilon", t.epsilon);
  kv_num(e, "M2", t.M2);
  kv_num(e, "switch_window", t.switch_window);
  kv_num(e, "switch_level", t.switch_level);
  kv_num(e, "switch_min_time", t.switch_min_time);
  kv_num(e, "alarm_hold", t.alarm_hold);
  kv(e, "substeps", t.substeps);
  kv_vector(e, "x0", t.x0);
  kv_vector(e, "d0", t.d0);
  e << YAML::EndMap;
}

}  // namespace

std::string scenario_to_yaml(const Scenario& sc) {
  YAML::Emitter e;
  e.SetIndent(2);
  e << YAML::BeginMap;
  kv(e, "name", sc.name);
  if (!sc.description.empty()) kv(e, "description", sc.description);
  kv_num(e, "duration", sc.duration);
  kv_num(e, "step", sc.step);
  kv(e, "seed", std::to_string(sc.seed));

  const LinearExosystemSpec& L = sc.plant.linear;
  e << YAML::Key << "plant" << YAML::Value << YAML::BeginMap;
  kv(e, "model", sc.plant.model);
  if (sc.plant.model == "ch3_multi_disturbance") emit_ch3_plant(e, sc.plant);
  else {
  kv_matrix(e, "A", L.A);
  kv_matrix(e, "B", L.B);
  kv_matrix(e, "S", L.S);
  kv_matrix(e, "F", L.F);
  kv_vector(e, "x0", L.x0);
  kv_vector(e, "d0", L.d0);
  e << YAML::Key << "noise" << YAML::Value << YAML::BeginMap;
  kv(e, "kind", L.noise.kind);
  kv_num(e, "bound_sq", L.noise.bound_sq);
  e << YAML::EndMap;
  e << YAML::Key << "integrator" << YAML::Value << YAML::BeginMap;
  kv_num(e, "rtol", sc.plant.integrator.rtol);
  kv_num(e, "atol", sc.plant.integrator.atol);
  kv_num(e, "max_internal_step", sc.plant.integrator.max_internal_step);
  kv(e, "max_num_steps", sc.plant.integrator.max_num_steps);
  e << YAML::EndMap;
  e << YAML::Key << "sensors" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : L.sensors) {
    e << YAML::BeginMap;
    kv(e, "agent", s.agent);
    e << YAML::Key << "channels" << YAML::Value << YAML::BeginSeq;
    for (const auto& c : s.channels) {
      e << YAML::BeginMap;
      kv_matrix(e, "C", c.C);
      kv_matrix(e, "D", c.D);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq;
  }  // linear_exosystem
  e << YAML::EndMap;  // plant

  e << YAML::Key << "topology" << YAML::Value << YAML::BeginMap;
  kv_matrix(e, "adjacency", sc.topology.adjacency);
  e << YAML::EndMap;

  e << YAML::Key << "agents" << YAML::Value << YAML::BeginSeq;
  for (const auto& a : sc.agents) {
    e << YAML::BeginMap;
    kv(e, "id", a.id);
    kv(e, "estimator", a.estimator);
    if (a.estimator == "three_stage" || a.estimator == "hinf_baseline") {
      emit_ch3_agent(e, a);
    } else if (a.estimator == "event_resilient") {
      const EventResilientSpec& er = a.event_resilient;
      e << YAML::Key << "event_resilient" << YAML::Value << YAML::BeginMap;
      kv_matrix(e, "K", er.K);
      kv_matrix(e, "G", er.G);
      kv_matrix(e, "M", er.M);
      kv_matrix(e, "J", er.J);
      kv_matrix(e, "W", er.W);
      kv_vector(e, "x0", er.x0);
      kv_vector(e, "d0", er.d0);
      kv_num(e, "eps_hat0", er.eps_hat0);
      kv(e, "compensation", er.compensation);
      kv_num(e, "compensation_sign", er.compensation_sign);
      kv_num(e, "a1", er.a1);
      kv_num(e, "a2", er.a2);
      kv_num(e, "epsilon", er.epsilon);
      kv(e, "phi", er.phi);
      if (er.compensation == "oracle") {
        kv(e, "oracle_signal", er.oracle_signal);
        kv_num(e, "oracle_from", er.oracle_from);
      }
      kv(e, "disturbance_observer", er.disturbance_observer ? "true" : "false");
      kv(e, "trigger", er.trigger);
      kv_num(e, "rho", er.rho);
      kv_num(e, "q", er.q);
      kv_num(e, "varsigma", er.varsigma);
      kv_num(e, "varpi0", er.varpi0);
      kv_num(e, "sigma", er.sigma);
      e << YAML::Key << "integrator" << YAML::Value << YAML::Flow << YAML::BeginMap;
      kv_num(e, "rtol", er.integrator.rtol);
      kv_num(e, "atol", er.integrator.atol);
      kv_num(e, "max_internal_step", er.integrator.max_internal_step);
      kv(e, "max_num_steps", er.integrator.max_num_steps);
      e << YAML::EndMap;
      e << YAML::EndMap;  // event_resilient
    } else {
    e << YAML::Key << "luenberger" << YAML::Value << YAML::BeginMap;
    kv(e, "augmented", a.luenberger.augmented ? "true" : "false");
    kv_matrix(e, "K", a.luenberger.K);
    kv_matrix(e, "L", a.luenberger.L);
    if (!a.luenberger.L_per_neighbour.empty()) {
      e << YAML::Key << "L_per_neighbour" << YAML::Value << YAML::BeginMap;
      for (const auto& [j, M] : a.luenberger.L_per_neighbour) {
        e << YAML::Key << j << YAML::Value;
        emit_matrix(e, M);
      }
      e << YAML::EndMap;
    }
    kv_vector(e, "z0", a.luenberger.z0);
    e << YAML::EndMap;  // luenberger
    }
    e << YAML::Key << "actuations" << YAML::Value;
    if (a.actuations.empty()) {
      e << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
    } else {
      e << YAML::BeginSeq;
      for (const auto& act : a.actuations) {
        e << YAML::Flow << YAML::BeginMap;
        kv(e, "channel", act.channel);
        kv_vector(e, "nominal", act.nominal);
        e << YAML::EndMap;
      }
      e << YAML::EndSeq;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;

  e << YAML::Key << "attacks" << YAML::Value;
  if (sc.attacks.empty()) {
    e << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
  } else {
    e << YAML::BeginSeq;
    for (const auto& at : sc.attacks) {
      e << YAML::BeginMap;
      kv(e, "name", at.name);
      kv(e, "kind", at.kind);
      e << YAML::Key << "links" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const auto& l : at.links) e << YAML::DoubleQuoted << to_string(l);
      e << YAML::EndSeq;
      if (!at.channels.empty()) {
        e << YAML::Key << "channels" << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (int c : at.channels) e << c;
        e << YAML::EndSeq;
      }
      const ActivationSpec& act = at.activation;
      switch (act.mode) {
        case ActivationSpec::Mode::kAlways: break;
        case ActivationSpec::Mode::kIntervals:
          e << YAML::Key << "intervals" << YAML::Value << YAML::Flow << YAML::BeginSeq;
          for (const auto& [a, b] : at.dos.intervals) emit_interval(e, a, b);
          e << YAML::EndSeq;
          break;
        case ActivationSpec::Mode::kFrom: kv_num(e, "from", act.from); break;
        case ActivationSpec::Mode::kRandom:
          e << YAML::Key << "random" << YAML::Value << YAML::Flow << YAML::BeginMap;
          kv_num(e, "min_duration", act.min_duration);
          kv_num(e, "max_duration", act.max_duration);
          kv_num(e, "min_gap", act.min_gap);
          kv_num(e, "max_gap", act.max_gap);
          kv_num(e, "start", act.start);
          if (act.end > 0.0) kv_num(e, "end", act.end);
          e << YAML::EndMap;
          break;
        case ActivationSpec::Mode::kPeriodic:
          e << YAML::Key << "periodic" << YAML::Value << YAML::Flow << YAML::BeginMap;
          kv_num(e, "period", act.period);
          kv_num(e, "on_time", act.on);
          kv_num(e, "phase", act.phase);
          kv_num(e, "start", act.start);
          if (act.end > 0.0) kv_num(e, "end", act.end);
          e << YAML::EndMap;
          break;
      }
      if (at.kind == "dos" && at.drop_probability != 1.0) kv_num(e, "probability", at.drop_probability);
      if (at.kind == "fdi" && at.fdi_mode != "signal") kv_num(e, at.fdi_mode.c_str(), at.fdi_value);
      if ((at.kind == "fdi" || at.kind == "sparse") && at.fdi_mode == "signal")
        e << YAML::Key << "signal" << YAML::Value << YAML::DoubleQuoted << at.signal;
      if (at.kind == "replay") {
        e << YAML::Key << "record" << YAML::Value;
        emit_interval(e, at.record.first, at.record.second);
        kv_num(e, "play_at", at.play_at);
      }
      if (at.kind == "actuator_fault") kv_num(e, "delta", at.delta);
      if (at.kind == "delay") kv(e, "steps", at.delay_steps);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }

  e << YAML::Key << "recording" << YAML::Value << YAML::BeginMap;
  kv(e, "every", sc.recording.every);
  e << YAML::EndMap;
  e << YAML::Key << "lockstep" << YAML::Value << YAML::BeginMap;
  kv_num(e, "step_timeout", sc.lockstep.step_timeout_s);
  kv_num(e, "discovery_timeout", sc.lockstep.discovery_timeout_s);
  e << YAML::EndMap;
  e << YAML::Key << "metrics" << YAML::Value << YAML::BeginMap << YAML::Key << "windows" << YAML::Value;
  if (sc.metric_windows.empty()) {
    e << YAML::Flow << YAML::BeginMap << YAML::EndMap;
  } else {
    e << YAML::BeginMap;
    for (const auto& w : sc.metric_windows) {
      e << YAML::Key << w.name << YAML::Value;
      emit_interval(e, w.start, w.end);
    }
    e << YAML::EndMap;
  }
  e << YAML::EndMap;  // metrics
  if (sc.design && sc.design->kind.rfind("ch3_", 0) == 0) {
    const Ch3DesignSpec& c = sc.design->ch3;
    e << YAML::Key << "design" << YAML::Value << YAML::BeginMap;
    kv(e, "kind", sc.design->kind);
    kv_num(e, "gamma", c.gamma);
    kv_num(e, "gamma_n", c.gamma_n);
    kv_num(e, "gamma_factor", c.gamma_factor);
    kv(e, "uncertainty", c.uncertainty);
    kv_num(e, "decay", c.decay);
    kv_matrix(e, "M_inf", c.M_inf);
    kv_num(e, "margin", sc.design->margin);
    kv_num(e, "bound", sc.design->bound);
    kv_num(e, "p_min", c.p_min);
    kv_num(e, "varepsilon", c.varepsilon);
    kv_num(e, "detector_bound", c.detector_bound);
    kv_num(e, "M2", c.M2);
    e << YAML::EndMap;
  } else if (sc.design) {
    e << YAML::Key << "design" << YAML::Value << YAML::BeginMap;
    const DesignSpec& d = *sc.design;
    kv(e, "kind", d.kind);
    if (d.kind == "event_resilient") {  // this kind's keys only (the parser rejects the others)
      kv_num(e, "margin", d.margin);
      kv_num(e, "bound", d.bound);
      kv_num(e, "Theta", d.Theta);
      kv_num(e, "theta1_max", d.theta1_max);
      kv_num(e, "theta3_min", d.theta3_min);
      kv_num(e, "theta2", d.theta2);
      kv_num(e, "p_min", d.p_min);
      kv(e, "design_W", d.design_W ? "true" : "false");
      kv_num(e, "rho", d.rho);
      kv_num(e, "q", d.q);
      kv_num(e, "sigma", d.sigma);
      kv_num(e, "a1", d.a1);
      kv_num(e, "varrho0_ratio", d.varrho0_ratio);
      if (!d.design_W) {
        e << YAML::Key << "W" << YAML::Value << YAML::BeginSeq;
        for (const auto& w : d.W) emit_vector(e, Eigen::VectorXd(w.transpose()));
        e << YAML::EndSeq;
      }
    } else {
      kv_num(e, "decay", d.decay);
      kv_num(e, "margin", d.margin);
      kv_num(e, "bound", d.bound);
      kv(e, "design_L", d.design_L ? "true" : "false");
    }
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  if (!e.good()) throw Error("scenario_to_yaml: " + e.GetLastError());
  return std::string(e.c_str()) + "\n";
}

}  // namespace resbed
