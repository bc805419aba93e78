/// @file composite_plant_model.hpp
/// A PlantModel made of N independent body PlantModels (e.g. several agents'
/// own plants run by one plant process):
///
///   x = [x^(0); …; x^(N−1)],  u = [u^(0); …; u^(N−1)],  w = [w^(0); …; w^(N−1)]
///   ẋ^(b) = f^(b)(t, x^(b), u^(b), w^(b))
///   sensor a (composite agent id) of body b:  y_{a,c} = h^(b)_{s,c}(t, x^(b)),
///   where s is body b's own sensor id mapped to a.
///
/// Body b's state, input and noise occupy the contiguous ranges starting at
/// state_offset(b), input_offset(b) and noise_offset(b), in body order; its
/// input range is one actuation channel (input_channel(b)). State names are
/// "<label>.<body name>". Bodies do not interact (a coupling between bodies
/// is a model of its own). Pure and const, like its bodies.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "resbed/plant_model.hpp"

namespace resbed {

class CompositePlantModel final : public PlantModel {
 public:
  struct Body {
    std::shared_ptr<const PlantModel> model;
    std::string label;              ///< state-name prefix, unique
    std::map<int, int> sensor_ids;  ///< body sensor id -> composite agent id, one per body sensor
  };
  /// A contiguous input range of one body.
  struct InputChannel {
    int offset = 0;
    int size = 0;
  };

  /// @pre at least one body; every model non-null; every body sensor mapped
  /// exactly once; composite agent ids and labels unique. Violations throw
  /// resbed::Error.
  explicit CompositePlantModel(std::vector<Body> bodies);

  int state_size() const override { return state_offsets_.back(); }
  int input_size() const override { return input_offsets_.back(); }
  int noise_size() const override { return noise_offsets_.back(); }
  std::vector<std::string> state_names() const override;
  Eigen::VectorXd initial_state() const override;
  void derivatives(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                   Eigen::VectorXd& xdot) const override;
  std::vector<int> sensor_ids() const override;
  std::vector<int> channel_sizes(int sensor) const override;
  Eigen::VectorXd measure(double t, const Eigen::VectorXd& x, int sensor, int channel) const override;
  /// Block diagonal: every body's own Jacobians (true when every body has them).
  bool has_jacobian() const override;
  void jacobian(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& w,
                Eigen::MatrixXd& fx, Eigen::MatrixXd& fu) const override;
  Eigen::MatrixXd measurement_jacobian(double t, const Eigen::VectorXd& x, int sensor, int channel) const override;

  int body_count() const { return static_cast<int>(bodies_.size()); }
  const Body& body(int b) const { return bodies_.at(static_cast<size_t>(b)); }
  int state_offset(int b) const { return state_offsets_.at(static_cast<size_t>(b)); }
  int input_offset(int b) const { return input_offsets_.at(static_cast<size_t>(b)); }
  int noise_offset(int b) const { return noise_offsets_.at(static_cast<size_t>(b)); }
  InputChannel input_channel(int b) const;
  /// The body that owns composite sensor `agent`. @pre agent in sensor_ids().
  int body_of_sensor(int agent) const;

 private:
  struct Route {
    int body;
    int body_sensor;
  };
  const Route& route(int agent) const;
  std::vector<Body> bodies_;
  std::vector<int> state_offsets_, input_offsets_, noise_offsets_;  // N + 1 entries
  std::map<int, Route> routes_;
};

}  // namespace resbed
