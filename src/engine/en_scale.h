/* en_scale.h: engine scaling (paper, "Engine Scaling"): proportional resizing, then the
 * heat-transfer (Eq. 1), friction (Eq. 2) and knock (Eq. 4-7) adjustments of a gridded map;
 * the BSFC difference of two maps (Figure 11, Table 5). doc/engine-scaling.md. */
#ifndef EN_SCALE_H
#define EN_SCALE_H

#include "en_map.h"

/* Constants of the paper's equations (section "Engine Scaling"). */
#define EN_HT_EXP (1.0 / 11.5)  /* Eq. 1: fuel x (V_new/V_orig)^(-1/11.5) at 1250 rpm */
#define EN_HT_RPM 1250.0        /* Eq. 1: the speed of Novak & Blumberg's point, rpm */
#define EN_KNOCK_EXP (1.0 / 3.0) /* Eq. 4-5: mass / surface area goes as x^(1/3) */
#define EN_KNOCK_NCOEF 4        /* Eq. 6: b1 + b2 tau + b3 N + b4 tau N */

/* Limits of a scaling (assumptions, doc/engine-scaling.md). */
#define EN_SCALE_MIN_VCYL 1e-4  /* m^3 (0.1 L) per cylinder: Eq. 2 is for light-duty engines */
#define EN_SCALE_MAX_VCYL 2e-3  /* m^3 (2 L) per cylinder */
#define EN_SCALE_MAX_X 4.0      /* cylinder volume ratio within [1/4, 4] */
#define EN_SCALE_MIN_RPM 100.0  /* Eq. 1 grows as 1/N: a map with lower speeds is refused */
#define EN_KNOCK_MIN_POINTS 8   /* Eq. 6 is fitted only on at least this many points */

/* The adjustments after the proportional resizing (flags). */
#define EN_SCALE_HEAT 1u      /* Eq. 1 */
#define EN_SCALE_FRICTION 2u  /* Eq. 2 */
#define EN_SCALE_KNOCK 4u     /* Eq. 4-7, applied only when the cylinder volume grows */
#define EN_SCALE_ALL (EN_SCALE_HEAT | EN_SCALE_FRICTION | EN_SCALE_KNOCK)

/* What to scale to. */
typedef struct en_scale_opts {
  double displacement;  /* target swept volume, m^3 */
  int cylinders;        /* target cylinder count: 3, 4, 6 or 8 (the rows of Eq. 2) */
  unsigned steps;       /* EN_SCALE_* flags: the adjustments made (0: proportional only) */
  double dT;            /* torque step of the written grid, N*m (0: the source's first step) */
} en_scale_opts;

/* What a scaling did (for the map's header and the report). */
typedef struct en_scale_info {
  double k;             /* displacement ratio V_d,new / V_d,orig: torques and fuel x k */
  double x;             /* cylinder volume ratio V_cyl,new / V_cyl,orig (Eq. 1, 4-7) */
  double ht_lo, ht_hi;  /* Eq. 1 fuel factor at the lowest and highest grid speed (1: off) */
  double fmep0, fmep1;  /* Eq. 2 FMEP of the source and the scaled engine, Pa */
  double dT_fric;       /* Eq. 2 brake torque change of the scaled engine, N*m (0: off) */
  int knock_done;       /* 1 when Eq. 7 was applied */
  int knock_n;          /* source points with fratio > 1 (Eq. 5), the data of Eq. 6 */
  double b[EN_KNOCK_NCOEF]; /* Eq. 6 coefficients; tau in N*m of the source engine, N rpm */
  double knock_max;     /* largest Eq. 7 factor at a grid point between CT and WOT */
  double knock_w, knock_T; /* its speed (rad/s) and torque (N*m) on the scaled map */
  const char *knock_why; /* why Eq. 7 was not applied (static text), NULL if it was */
} en_scale_info;

/* Eq. 1: the heat-transfer fuel factor 1 + (x^(-1/11.5) - 1) 1250 rpm / N at speed w (rad/s,
 * > 0) for a cylinder volume ratio x (> 0). */
double en_ht_factor(double x, double w);

/* Eq. 2: the brake torque change, N*m, of an engine resized from (cyl0, disp0) to (cyl1,
 * disp1) (displacements in m^3, cylinder counts known to en_arch_known) at equal indicated
 * work: -(FMEP1 - FMEP0) disp1 / (4 pi); negative when the new engine has more friction. */
double en_fric_dtorque(int cyl0, double disp0, int cyl1, double disp1);

/* Eq. 5 at one point of map m (whose CT gives the indicated torque): the fuel at indicated
 * torque tau x^(1/3) over x^(1/3) times the fuel at tau, at the speed breakpoint i and brake
 * torque T (CT < T). NAN when tau x^(1/3) lies above the WOT torque of that speed. */
double en_knock_fratio(const en_map *m, int i, double T, double x);

/* Scale src (read by en_map_read, with displacement and cylinders) as o says: the same
 * speeds; torque breakpoints, WOT and CT times k then shifted by the Eq. 2 torque; fuel times
 * k, the Eq. 1 factor of its speed and the Eq. 7 factor, interpolated along each speed line of
 * src (Steffen's spline, gsl_interp_steffen) onto multiples of the torque step. NULL with
 * "SRC: ..." when src lacks what a step needs or the result leaves the limits above or those of
 * an engine data file. info (may be NULL) receives what was done. */
en_map *en_map_scale(const en_map *src, const char *srcname, const en_scale_opts *o,
                     en_scale_info *info, bd_err *e);

/* The BSFC difference fuel_a / fuel_b - 1 of two maps at equal speed and brake torque (equal
 * power), sampled on nw x nt points over the speeds both maps cover and the torques from 0 to
 * the largest WOT of either; NAN above the lower of the two WOT curves. */
typedef struct en_diff {
  int nw, nt;           /* samples across speed and torque */
  double *w;            /* nw speeds, rad/s */
  double *T;            /* nt torques, N*m */
  double *d;            /* nw x nt differences (fraction), speed-major; NAN outside */
  double *wot_a, *wot_b; /* nw WOT torques of each map */
  int n;                /* samples inside both envelopes */
  double mean, rms;     /* of d over them (fractions) */
  double min, max;      /* extremes, with their places: */
  double w_min, T_min, w_max, T_max;
} en_diff;

/* NULL with a message when the maps share no speed range or no positive torque. */
en_diff *en_diff_alloc(const en_map *a, const en_map *b, int nw, int nt, bd_err *e);
void en_diff_free(en_diff *d);

#endif
