# planner: HAND MOTION (PMD subspace), roadmap in static buffers, local planner,
# graph search, FIND PATH, full-space baselines, smoothing. planner -> geometry.
handplan_core_library(planner DEPENDS handplan::geometry)
