// The full-space baselines at the default capacities, compiled once here with
// the core's flags (no exceptions, no RTTI); other capacities are instantiated
// where they are used.
#include "handplan/planner/pmd_connect.hpp"
#include "handplan/planner/prm_planner.hpp"
#include "handplan/planner/rrt_connect.hpp"

namespace handplan {

template class PrmPlanner<kRoadmapNodes, kRoadmapEdges>;
template class RrtConnectPlanner<kRoadmapNodes>;
template class PmdConnectPlanner<kConnectNodes>;

}  // namespace handplan
