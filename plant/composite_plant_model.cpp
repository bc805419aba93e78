#include "plant/composite_plant_model.hpp"

#include <set>
#include <utility>

#include "resbed/errors.hpp"

namespace resbed {

CompositePlantModel::CompositePlantModel(std::vector<Body> bodies) : bodies_(std::move(bodies)) {
  if (bodies_.empty()) throw Error("CompositePlantModel: no bodies");
  state_offsets_ = input_offsets_ = noise_offsets_ = {0};
  std::set<std::string> labels;
  for (size_t b = 0; b < bodies_.size(); ++b) {
    const Body& body = bodies_[b];
    const std::string where = "CompositePlantModel: body " + std::to_string(b);
    if (!body.model) throw Error(where + ": null model");
    if (!labels.insert(body.label).second) throw Error(where + ": duplicate label '" + body.label + "'");
    const std::vector<int> own = body.model->sensor_ids();
    if (own.size() != body.sensor_ids.size())
      throw Error(where + ": " + std::to_string(own.size()) + " sensors but " +
                  std::to_string(body.sensor_ids.size()) + " mapped");
    for (int s : own) {
      const auto it = body.sensor_ids.find(s);
      if (it == body.sensor_ids.end()) throw Error(where + ": sensor " + std::to_string(s) + " is not mapped");
      if (!routes_.emplace(it->second, Route{static_cast<int>(b), s}).second)
        throw Error(where + ": composite sensor id " + std::to_string(it->second) + " used twice");
    }
    state_offsets_.push_back(state_offsets_.back() + body.model->state_size());
    input_offsets_.push_back(input_offsets_.back() + body.model->input_size());
    noise_offsets_.push_back(noise_offsets_.back() + body.model->noise_size());
  }
}

std::vector<std::string> CompositePlantModel::state_names() const {
  std::vector<std::string> names;
  for (const Body& body : bodies_)
    for (const std::string& n : body.model->state_names()) names.push_back(body.label + "." + n);
  return names;
}

Eigen::VectorXd CompositePlantModel::initial_state() const {
  Eigen::VectorXd x(state_size());
  for (int b = 0; b < body_count(); ++b)
    x.segment(state_offset(b), bodies_[static_cast<size_t>(b)].model->state_size()) =
        bodies_[static_cast<size_t>(b)].model->initial_state();
  return x;
}

void CompositePlantModel::derivatives(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                      const Eigen::VectorXd& w, Eigen::VectorXd& xdot) const {
  if (x.size() != state_size() || u.size() != input_size() || w.size() != noise_size())
    throw Error("CompositePlantModel::derivatives: expected x(" + std::to_string(state_size()) + "), u(" +
                std::to_string(input_size()) + "), w(" + std::to_string(noise_size()) + ")");
  xdot.resize(state_size());
  Eigen::VectorXd part;
  for (int b = 0; b < body_count(); ++b) {
    const PlantModel& m = *bodies_[static_cast<size_t>(b)].model;
    m.derivatives(t, x.segment(state_offset(b), m.state_size()), u.segment(input_offset(b), m.input_size()),
                  w.segment(noise_offset(b), m.noise_size()), part);
    xdot.segment(state_offset(b), m.state_size()) = part;
  }
}

bool CompositePlantModel::has_jacobian() const {
  for (const Body& b : bodies_)
    if (!b.model->has_jacobian()) return false;
  return true;
}

void CompositePlantModel::jacobian(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                   const Eigen::VectorXd& w, Eigen::MatrixXd& fx, Eigen::MatrixXd& fu) const {
  if (x.size() != state_size() || u.size() != input_size() || w.size() != noise_size())
    throw Error("CompositePlantModel::jacobian: wrong sizes");
  fx = Eigen::MatrixXd::Zero(state_size(), state_size());
  fu = Eigen::MatrixXd::Zero(state_size(), input_size());
  Eigen::MatrixXd bx, bu;
  for (int b = 0; b < body_count(); ++b) {
    const PlantModel& m = *bodies_[static_cast<size_t>(b)].model;
    m.jacobian(t, x.segment(state_offset(b), m.state_size()), u.segment(input_offset(b), m.input_size()),
               w.segment(noise_offset(b), m.noise_size()), bx, bu);
    fx.block(state_offset(b), state_offset(b), m.state_size(), m.state_size()) = bx;
    fu.block(state_offset(b), input_offset(b), m.state_size(), m.input_size()) = bu;
  }
}

Eigen::MatrixXd CompositePlantModel::measurement_jacobian(double t, const Eigen::VectorXd& x, int sensor,
                                                          int channel) const {
  if (x.size() != state_size()) throw Error("CompositePlantModel::measurement_jacobian: x has the wrong size");
  const Route& r = route(sensor);
  const PlantModel& m = *bodies_[static_cast<size_t>(r.body)].model;
  const Eigen::MatrixXd part =
      m.measurement_jacobian(t, x.segment(state_offset(r.body), m.state_size()), r.body_sensor, channel);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(part.rows(), state_size());
  out.middleCols(state_offset(r.body), m.state_size()) = part;
  return out;
}

std::vector<int> CompositePlantModel::sensor_ids() const {
  std::vector<int> ids;
  for (const auto& [agent, r] : routes_) ids.push_back(agent);  // std::map: ascending
  return ids;
}

const CompositePlantModel::Route& CompositePlantModel::route(int agent) const {
  const auto it = routes_.find(agent);
  if (it == routes_.end()) throw Error("CompositePlantModel: no sensor " + std::to_string(agent));
  return it->second;
}

std::vector<int> CompositePlantModel::channel_sizes(int sensor) const {
  const Route& r = route(sensor);
  return bodies_[static_cast<size_t>(r.body)].model->channel_sizes(r.body_sensor);
}

Eigen::VectorXd CompositePlantModel::measure(double t, const Eigen::VectorXd& x, int sensor, int channel) const {
  if (x.size() != state_size()) throw Error("CompositePlantModel::measure: x has the wrong size");
  const Route& r = route(sensor);
  const PlantModel& m = *bodies_[static_cast<size_t>(r.body)].model;
  return m.measure(t, x.segment(state_offset(r.body), m.state_size()), r.body_sensor, channel);
}

CompositePlantModel::InputChannel CompositePlantModel::input_channel(int b) const {
  return {input_offset(b), bodies_.at(static_cast<size_t>(b)).model->input_size()};
}

int CompositePlantModel::body_of_sensor(int agent) const { return route(agent).body; }

}  // namespace resbed
