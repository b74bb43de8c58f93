// SimClock is header-only; this unit keeps the sim library a real archive.
#include "handplan/sim/sim_clock.hpp"
