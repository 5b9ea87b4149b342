/* effect.h: constants shared by the effect blocks (blocks/effects/, category "effect"). */
#ifndef BK_EFFECT_H
#define BK_EFFECT_H

#include <math.h>

/* rad/s per rpm, written as the unit table's factor (src/bd/bd_units.c), so that a range bound
 * such as -600 * BK_RPM equals the value "-600[rpm]" bit for bit */
#define BK_RPM (2 * M_PI / 60)

/* Timers compare elapsed major-step times with this fraction of a step as tolerance, so a
 * duration that is a multiple of the step ends at exactly that step despite rounding. */
#define BK_EFFECT_TOL 1e-6

#endif
