#include "resbed/lmi/sdp_export.hpp"

namespace resbed::lmi {

nlohmann::json matrix_json(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) r.push_back(M(i, j));
    rows.push_back(std::move(r));
  }
  return rows;
}

nlohmann::json compiled_json(const lmi::CompiledProblem& cp) {
  nlohmann::json j;
  j["form"] = "minimise c^T z + c0 s.t. G_b0 + sum_j z_j G_bj >= margin_b I; y = y0 + N z";
  j["nz"] = cp.reduced();
  j["c"] = std::vector<double>(cp.c.data(), cp.c.data() + cp.c.size());
  j["c0"] = cp.c0;
  nlohmann::json blocks = nlohmann::json::array();
  for (const auto& b : cp.blocks) {
    nlohmann::json jb;
    jb["name"] = b.name;
    jb["size"] = b.size;
    jb["margin"] = b.margin;
    jb["g0"] = matrix_json(b.g0);
    nlohmann::json trip = nlohmann::json::array();  // [z index, row, col, value], both triangles
    for (int z = 0; z < cp.reduced(); ++z)
      for (int r = 0; r < b.size * b.size; ++r)
        if (const double v = b.coef(r, z); v != 0.0) trip.push_back({z, r % b.size, r / b.size, v});
    jb["coef"] = std::move(trip);
    blocks.push_back(std::move(jb));
  }
  j["blocks"] = std::move(blocks);
  return j;
}

nlohmann::json solved_sdp_json(const lmi::CompiledProblem& cp, const lmi::Solution& solution) {
  nlohmann::json j = compiled_json(cp);
  j["csdp"] = {{"status", lmi::to_string(solution.status)},
               {"code", solution.solver_code},
               {"objective", solution.objective},
               {"seconds", solution.seconds}};
  return j;
}

}  // namespace resbed::lmi
