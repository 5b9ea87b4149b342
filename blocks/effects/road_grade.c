/* road_grade.c: effect: a constant road grade (on a dyno: a constant road-load force offset). */
#include "bd_block.h"
#include "effect.h"

enum { P_GRADE };

static const bd_port_desc out[] = {
    {"grade", 1, 0, "rad", "road angle, positive uphill (to vehicle.grade)"},
};
static const bd_param_desc params[] = {
    {"grade", BD_REAL, "rad", "0.005", "road angle (assumption: 0.5 %, a force m g 0.005 of 80..90 N "
     "(18..20 lbf) for a 1600..1800 kg car, the order of a dyno set-up error in the A "
     "coefficient) (the range is about -5..5 %)", NULL, -0.05, 0.05},
};

static void output(bd_block *b, bd_ctx *c) {
  (void)c;
  b->y[0][0] = bd_real(b, P_GRADE);
}

const bd_type bk_road_grade = {
    .name = "road_grade",
    .category = "effect",
    .summary = "a constant road grade or road-load force offset",
    .doc = "Effect for `alphasim diagnose`: a constant road angle, grade = the parameter grade, "
           "fed to vehicle.grade. On a chassis dynamometer there is no grade, but a dyno set "
           "with a road-load offset (a wrong A coefficient, dyno losses, a warm-up state unlike "
           "the coastdown's) acts the same way: a constant force m g sin(grade) against the "
           "motion. Signature: extra tractive work in proportion to distance travelled, the "
           "same at every speed - so it shows at cruise and in accelerations alike, grows with "
           "distance (HWFET as much as UDDS per mile), and is absent at idle; it shortens "
           "coasts (less fuel cut). Unlike a spin loss, the force does not grow with speed; "
           "unlike a mass offset, it is there at steady cruise.",
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .flags = BD_TYPE_CONST,
    .output = output,
};
