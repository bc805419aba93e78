// Ch3NetworkModel of a scenario. See resbed/lmi/ch3_design.hpp.
#include "resbed/errors.hpp"
#include "resbed/lmi/ch3_design.hpp"

namespace resbed::lmi {

Ch3NetworkModel ch3_network_model(const Scenario& sc) {
  if (sc.plant.model != "ch3_multi_disturbance") throw Error("ch3 design: the plant model must be ch3_multi_disturbance");
  const Ch3PlantSpec& c = sc.plant.ch3;
  Ch3NetworkModel m;
  m.A = sc.plant.linear.A;
  m.Bw = c.Bw;
  m.G = c.G;
  m.U1 = c.U1;
  m.U2 = c.U2;
  m.g_gain = c.g_gain;
  m.h_gain = c.h_gain;
  m.adjacency = sc.topology.adjacency;
  for (const SensorSpec& s : sc.plant.linear.sensors) {
    m.ids.push_back(s.agent);
    m.C.push_back(s.channels.at(0).C);
    m.H.push_back(s.ch3.H);
    m.Dv.push_back(s.ch3.Dv);
    m.D1.push_back(s.ch3.D1);
    m.S.push_back(s.ch3.S);
    m.D2.push_back(s.ch3.D2);
  }
  return m;
}

}  // namespace resbed::lmi
