//! Benchmark logs in OMPL's format (Planner Arena), so runs of linkwork planners can be compared with OMPL's.
