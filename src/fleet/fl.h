/* fl.h: the ALPHA paper's fleet rules: transmission, converter, final drive, roadload packages. */
#ifndef FL_H
#define FL_H

#include "bd_err.h"

/* ---- constants of the rules (source: ALPHA_PAPER.txt, sections named) ---- */
#define FL_TRANS_RATED_FACTOR 1.15 /* "Transmission Scaling": rated torque = 115 % of engine max */
#define FL_GEAR_INERTIA_EXP 1.5    /* "Transmission Scaling": gear inertias x factor^1.5 */
#define FL_STALL_RPM_TRUCK 3075.0  /* "Torque Converter K Factor": trucks, at rated torque */
#define FL_STALL_RPM_CAR 3250.0    /* same: all other vehicles */
#define FL_STALL_TR_TRUCK 2.3      /* same: stall torque ratio, trucks */
#define FL_STALL_TR_CAR 2.2        /* same: all other vehicles */
#define FL_FUTURE_DROP_RPM 250.0   /* "Final Drive Ratio": future = present - 250 rpm */
#define FL_CRR_BASE 0.01           /* "Roadloads for Future Vehicles": baseline Crr (Eq. 9) */
#define FL_G0 9.80665              /* m/s^2, standard gravity (1 lbf = 1 lb x g0: Eq. 9 in SI) */
#define FL_MPH60 26.8224           /* 60 mph in m/s (exact) */

#define FL_MAX_GEARS 16 /* gear-specific inertias a transmission may have */
#define FL_MAX_PTS 32   /* points of a pump loss curve */

/* Vehicle kind for the converter rules: the paper's trucks (Table 4 class TRUCK) or the rest. */
typedef enum fl_kind { FL_CAR = 0, FL_TRUCK = 1 } fl_kind;

/* The kind of a Table 4 class name ("TRUCK", case-insensitive: truck; any other: car). */
fl_kind fl_class_kind(const char *cls);

/* ---- transmission scaling ---- */

/* The scalable parameters of a transmission (diagrams/subsystems/transmission_at.xml). SI. */
typedef struct fl_trans {
  double rated_torque;        /* N*m: rated input torque */
  double spin0;               /* N*m: gearbox input torque loss (spin) at zero speed */
  double spin1;               /* N*m per rad/s: the spin loss's rise with input speed */
  int npump;                  /* points of the pump loss curve (0..FL_MAX_PTS) */
  double pump_loss[FL_MAX_PTS]; /* N*m: pump loss torque at the speed breakpoints (not scaled) */
  double line_pressure_index; /* N*m: AT line-pressure torque index; 0: the model has none */
  double J_pump;              /* kg*m^2: converter impeller (pump) inertia */
  double J_turbine;           /* kg*m^2: converter turbine inertia */
  double J_in;                /* kg*m^2: common input inertia (the paper does not scale it) */
  double J_out;               /* kg*m^2: common output inertia (not scaled either) */
  int ngear;                  /* gear-specific inertias (0..FL_MAX_GEARS) */
  double J_gear[FL_MAX_GEARS]; /* kg*m^2: inertia engaged with each gear */
  double efficiency;          /* torque (mesh) efficiency: a fraction of load, not scaled */
} fl_trans;

/* The transmission rated for an engine of maximum torque engine_max_torque [N*m]:
 * out->rated_torque = 1.15 x engine_max_torque, factor f = that / base->rated_torque; spin,
 * pump loss, line-pressure index and converter inertias x f, gear inertias x f^1.5, the
 * rest copied. Returns f. out may be base. Both torques > 0 (asserted). */
double fl_trans_scale(const fl_trans *base, double engine_max_torque, fl_trans *out);

/* A gearbox loss map under the same rule (efficiency against normalised load is kept): the
 * torque breakpoints and the torque losses x f, in place. Either array may be NULL. */
void fl_loss_map_scale(double f, double *torque_bp, int nbp, double *loss, int nloss);

/* The transmission rated torque for an engine: 1.15 x engine_max_torque. */
double fl_rated_torque(double engine_max_torque);

/* Converter stall speed [rpm], stall torque ratio, and the stall K-factor K = stall speed /
 * sqrt(rated torque) [rpm / sqrt(N*m)] at the transmission's rated torque [N*m]. */
double fl_stall_speed_rpm(fl_kind kind);
double fl_stall_torque_ratio(fl_kind kind);
double fl_k_factor(fl_kind kind, double rated_torque);

/* ---- driveline layout (paper, "Transmissions & Final Drive") ---- */
typedef enum fl_drive { FL_FWD = 0, FL_RWD = 1, FL_AWD = 2 } fl_drive;

/* The final_drive block's layout for a vehicle's driven axle(s) and the transmission's
 * origin (FL_FWD transaxle or FL_RWD gearbox): "fwd", "rwd", "fwd_rwd_trans",
 * "rwd_fwd_trans". The efficiencies (98 % in a FWD transaxle, 96.2 % for a separate
 * differential) live in that block (blocks/powertrain/final_drive.c), not here. An AWD
 * vehicle is taken as RWD (separate differentials; assumption, the paper is silent). NULL
 * for a transmission origin other than FWD or RWD. */
const char *fl_driveline_layout(fl_drive vehicle, fl_drive trans_origin);

/* Parse "F"/"fwd", "R"/"rwd", "A"/"4"/"awd"/"4wd" (the test car list's drive codes);
 * -1 if none. */
int fl_drive_parse(const char *s, fl_drive *out);

/* ---- final drive from a target engine speed at 60 mph (paper, "Final Drive Ratio") ---- */

/* One test-car-list row. */
typedef struct fl_nv_row {
  int line;        /* file line */
  double disp_L;   /* engine displacement, L */
  double nv;       /* N/V, engine rpm per mph in top gear */
  double axle;     /* axle ratio (0: not reported, or no axle_ratio column) */
  double rpm60;    /* engine speed at 60 mph in top gear: 60 x N/V, rpm */
  int manual;      /* trans_type_code M (manual); 0 without that column */
  int hybrid;      /* hybrid_suspect_reasons not empty; 0 without that column */
  int drive;       /* fl_drive from drive_code; -1 without that column */
} fl_nv_row;

typedef struct fl_nv_set {
  char *file;      /* path as given */
  int n;           /* rows */
  fl_nv_row *row;  /* n rows */
  int nskipped;    /* rows left out because their N/V is 0 (not reported) */
  int skipped_line; /* file line of the first of them */
} fl_nv_set;

/* Read the rows of a test-car-list CSV: columns displacement_L and n_v_ratio required;
 * axle_ratio, trans_type_code, drive_code and hybrid_suspect_reasons used when present; others
 * ignored. A row whose N/V is 0 (the list's "not reported") is left out and counted; an axle
 * ratio of 0 reads as not reported. A missing required column: "FILE:LINE: missing column ..."
 * (the header's line); a non-numeric or negative value (a displacement of 0 too), an unknown
 * drive code: "FILE:ROW: column N (NAME): ..."; NULL then. */
fl_nv_set *fl_nv_read(const char *path, bd_err *e);
void fl_nv_free(fl_nv_set *s); /* NULL allowed */

/* Which rows a fit uses. */
enum {
  FL_SEL_NO_HYBRID = 1, /* leave out hybrid-suspect rows */
  FL_SEL_NO_MANUAL = 2, /* leave out manual transmissions */
  FL_SEL_ONLY_MANUAL = 4, /* only manual transmissions */
  FL_SEL_ONLY_FWD = 8,    /* only drive code F */
  FL_SEL_ONLY_RWD = 16,   /* only drive code R */
  FL_SEL_ONLY_AWD = 32,   /* only drive codes A and 4 */
  FL_SEL_DEFAULT = FL_SEL_NO_HYBRID | FL_SEL_NO_MANUAL
};
/* 1 if row r is selected by sel. */
int fl_nv_selected(const fl_nv_row *r, unsigned sel);

/* The present target curve: rpm60 = c0 + c1 ln(disp / 1 L), least squares (GSL) over the
 * selected rows, and its scatter. */
typedef struct fl_fd_fit {
  double c0, c1;     /* rpm, rpm per unit ln(L) */
  double cov[2][2];  /* covariance of (c0, c1) from the residual variance */
  int n;             /* rows used */
  double rms;        /* root-mean-square residual, rpm */
  double sd;         /* residual standard deviation with n - 2 degrees of freedom, rpm */
  double r2;         /* coefficient of determination */
  double p5, p25, p50, p75, p95; /* residual percentiles, rpm */
  double disp_min, disp_max;     /* L: the range of the data */
} fl_fd_fit;

/* Fit the selected rows; -1 with a message if fewer than 3 rows or one displacement. */
int fl_fd_fit_rows(const fl_nv_set *s, unsigned sel, fl_fd_fit *fit, bd_err *e);
/* The same from arrays (disp in L, rpm60 in rpm), n >= 3. */
int fl_fd_fit_xy(const double *disp_L, const double *rpm60, int n, fl_fd_fit *fit, bd_err *e);

typedef enum fl_vintage { FL_PRESENT = 0, FL_FUTURE = 1 } fl_vintage;
/* Target engine speed at 60 mph in top gear [rpm] for a displacement [L]: the present curve
 * (past vintage too), or present - 250 rpm for future. */
double fl_fd_target_rpm(const fl_fd_fit *fit, double disp_L, fl_vintage v);
/* The axle ratio that gives rpm60 at 60 mph with top-gear ratio top and tire rolling radius
 * [m]: rpm60 x 2 pi / 60 x radius / (26.8224 m/s x top). */
double fl_fd_axle_ratio(double rpm60, double top, double radius);

/* ---- roadload packages (paper, "Roadloads for Future Vehicles", Eq. 8 and 9) ---- */

/* A vehicle's roadload and masses, SI (N, N/(m/s), N/(m/s)^2, kg). */
typedef struct fl_roadload {
  double A, B, C;   /* coastdown target coefficients */
  double m_static;  /* static mass (on the tires; Eq. 9's m) */
  double etw;       /* equivalent test weight */
  double m_dyn;     /* simulated dynamic mass, pertinent inertias included */
} fl_roadload;

/* A package's improvements, fractions in [0, 1) (Table 7's MR, AR, RR / 100). */
typedef struct fl_package {
  double mr; /* mass reduction */
  double ar; /* aerodynamic drag reduction */
  double rr; /* tire rolling resistance reduction */
} fl_package;

/* out = base with the package: the three masses x (1 - mr); C x (1 - ar) (Eq. 8);
 * A - Crr g (m_static - (1 - rr) m_static (1 - mr)) with Crr 0.01 (Eq. 9); B unchanged.
 * The ETW is scaled like the other masses, not put back into a test-weight class (the paper
 * scales it by the percentage). out may be base. -1 with a message on a fraction outside
 * [0, 1). */
int fl_roadload_apply(const fl_roadload *base, const fl_package *p, fl_roadload *out,
                      bd_err *e);

/* Eq. 8 and 9 alone, in any consistent units (Eq. 9: A and the mass x Crr in the same force
 * unit, e.g. lbf and lb). */
double fl_eq8_c(double c_orig, double imp_aero);
double fl_eq9_a(double a_orig, double m_orig, double m_new, double imp_crr, double g);

#endif
