/// @file provenance.cpp
#include "resbed/provenance.hpp"

namespace resbed {

const Provenance& provenance() {
  static const Provenance p = [] {
    Provenance out = detail::configured_provenance();
    const detail::GitRevision rev = detail::git_revision();
    out.commit = rev.commit;
    out.dirty = rev.dirty;
    return out;
  }();
  return p;
}

std::string provenance_text() {
  const Provenance& p = provenance();
  return "resbed " + p.release + " (commit " + p.commit + (p.dirty ? ", dirty" : "") + "; " + p.build_type +
         "; Fast DDS " + p.fastdds + ", Cyclone DDS " + p.cyclonedds + ", SUNDIALS " + p.sundials + ", Eigen " +
         p.eigen + ")";
}

nlohmann::json provenance_json() {
  const Provenance& p = provenance();
  return {{"release", p.release},       {"commit", p.commit},         {"dirty", p.dirty},
          {"build_type", p.build_type}, {"fastdds", p.fastdds},       {"cyclonedds", p.cyclonedds},
          {"sundials", p.sundials},     {"eigen", p.eigen}};
}

}  // namespace resbed
