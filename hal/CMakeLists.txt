# hal: driver interfaces for the SAH hand and the arm joints.
handplan_core_library(hal DEPENDS handplan::config)
