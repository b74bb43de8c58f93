# sim: software-in-the-loop mock of the hardware behind hal/; detects contact
# through the geometry collision world. sim -> hal, geometry.
handplan_core_library(sim DEPENDS handplan::hal handplan::geometry)
