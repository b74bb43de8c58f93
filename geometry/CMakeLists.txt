# geometry: math types, shapes, libccd glue, closed-form tests, kinematics,
# PMD map, collision world. Depends on config, Eigen, libccd only.
handplan_core_library(geometry DEPENDS handplan::config Eigen3::Eigen ccd)
