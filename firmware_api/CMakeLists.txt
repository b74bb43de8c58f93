# firmware_api: the C ABI a controller embeds. firmware_api -> planner, hal.
handplan_core_library(firmware_api DEPENDS handplan::planner handplan::hal)
target_compile_definitions(firmware_api PRIVATE HANDPLAN_VERSION_STRING="${PROJECT_VERSION}")
