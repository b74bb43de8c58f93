#include "planner_names.hpp"

namespace handplan::io {

const std::vector<PlannerInfo>& planner_infos() {
  static const std::vector<PlannerInfo> infos{
      {"pmd", "the paper's FIND PATH (PMD-subspace roadmap, the arm on the start-goal line)", true},
      {"pmd-connect", "RRT-Connect with the hand in the PMD subspace SC^j and the arm free", true},
      {"prm", "full-space PRM baseline", false},
      {"rrtc", "full-space RRT-Connect baseline", false},
  };
  return infos;
}

std::vector<std::string> planner_name_list() {
  std::vector<std::string> names;
  for (const PlannerInfo& p : planner_infos()) names.emplace_back(p.name);
  return names;
}

bool known_planner(const std::string& name) {
  for (const PlannerInfo& p : planner_infos()) {
    if (name == p.name) return true;
  }
  return false;
}

std::string planner_names() {
  std::string out;
  for (const PlannerInfo& p : planner_infos()) out += (out.empty() ? "" : ", ") + std::string(p.name);
  return out;
}

bool reports_dimension(const std::string& planner) {
  for (const PlannerInfo& p : planner_infos()) {
    if (planner == p.name) return p.reports_dimension;
  }
  return false;
}

const char* default_planner() { return "pmd-connect"; }

std::vector<std::string> planner_list() { return planner_name_list(); }

}  // namespace handplan::io
