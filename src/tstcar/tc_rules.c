/* tc_rules.c: the rules that turn a test-car-list row into the generic vehicle's parameters:
 * engine family and scale, gearbox by type and gear count, tire radius, driveline layout,
 * vintage. Global rules tuned on the shared rows, never per row (doc/tstcar.md). */
#include <assert.h>
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bd_csv.h"
#include "tc.h"

#define TC_W_PER_HP 745.69987158227022 /* mechanical horsepower, 550 ft*lbf/s */
#define TC_MPH 0.44704                 /* m/s */

/* ---- engine families ------------------------------------------------------------------ */

/* The maps of data/engines (displacements from data/engines/maps.txt), lowest specific
 * power first within each kind. */
/* The fuel of a family's engines in the fleet relative to its measured map (calibration on
 * the shared rows, doc/tstcar.md): fuel x fuel_factor x (1 + resize_k x |ln scale|). The
 * A25A-FKS (40 % peak efficiency) is exactly right only at its own size: the NA engines of
 * 76-95 hp/L far from 2.5 L (V6, V8, small fours) use more fuel than it resized says; the
 * rows on the Mazda map come out about 3 % high. */
static const struct {
  const char *name, *map;
  double disp_L, fuel_factor, resize_k;
} family_table[] = {
    {"Mazda 2.5 NA", "2018_Mazda_2.5L_Skyactiv-G_map.csv", 2.488, 0.97, 0},
    {"A25A-FKS 2.5 NA", "2018_Toyota_2.5L_A25A-FKS_map.csv", 2.487, 1.0, 0.08},
    {"Ford 1.6 turbo", "2013_Ford_1.6L_EcoBoost_map.csv", 1.596, 1.0, 0},
    {"Honda 1.5 turbo", "2016_Honda_1.5L_L15B7_map.csv", 1.498, 1.0, 0},
};
enum { FAM_MAZDA, FAM_A25A, FAM_FORD, FAM_HONDA, FAM_N };

int tc_families_load(const char *data_dir, tc_families *fam, bd_err *e) {
  assert(FAM_N <= (int)(sizeof fam->f / sizeof fam->f[0]));
  memset(fam, 0, sizeof *fam);
  for (int i = 0; i < FAM_N; i++) {
    char path[4096];
    snprintf(path, sizeof path, "%s/engines/%s", data_dir, family_table[i].map);
    bd_csv *c = bd_csv_read(path, e);
    if (!c) return -1;
    const int cs = bd_csv_column(c, "speed", e), cw = cs < 0 ? -1 : bd_csv_column(c, "wot", e);
    if (cw < 0) {
      bd_csv_free(c);
      return -1;
    }
    tc_family *f = &fam->f[i];
    f->name = family_table[i].name;
    f->map = family_table[i].map;
    f->disp_L = family_table[i].disp_L;
    f->fuel_factor = family_table[i].fuel_factor;
    f->resize_k = family_table[i].resize_k;
    for (int k = 0; k < c->nrows; k++) { /* SI: rad/s, N*m */
      const double w = bd_csv_at(c, k, cs), t = bd_csv_at(c, k, cw);
      if (w * t > f->p_max_W) f->p_max_W = w * t;
      if (t > f->t_max_Nm) f->t_max_Nm = t;
    }
    bd_csv_free(c);
    if (!(f->p_max_W > 0 && f->t_max_Nm > 0))
      return bd_err_set(e, path, 0, "the map's WOT curve has no positive power");
    fam->n++;
  }
  return 0;
}

/* Specific power at and above which an engine takes a turbocharged map, hp/L: the naturally
 * aspirated maps have 71 and 80 hp/L, the turbocharged ones 109 and 116. */
#define TC_TURBO_HP_PER_L 95.0
/* Below this (NA) the Mazda map, above it the A25A-FKS. */
#define TC_NA_SPLIT_HP_PER_L 76.0
/* Below this (turbo) the Ford map, above it the Honda. */
#define TC_TURBO_SPLIT_HP_PER_L 112.0

static int family_choose(double hp_per_L) {
  if (hp_per_L >= TC_TURBO_HP_PER_L) return hp_per_L < TC_TURBO_SPLIT_HP_PER_L ? FAM_FORD : FAM_HONDA;
  return hp_per_L < TC_NA_SPLIT_HP_PER_L ? FAM_MAZDA : FAM_A25A;
}

/* The engine's resizing: proportional (every torque and the fuel rate x scale, the BSFC at a
 * speed and BMEP unchanged) to the row's rated power. The one place the scaling is chosen. */
static double engine_scale(const tc_row *r, const tc_family *f) {
  return r->rated_hp * TC_W_PER_HP / f->p_max_W;
}

/* ---- gearboxes ------------------------------------------------------------------------- */

/* Ratio sets of well-known transmissions by gear count (doc/tstcar.md cites each). */
typedef struct ratio_set {
  int n;
  int rwd;          /* 1: for R/A/4 layouts, 0: for F, -1: any */
  const char *name;
  double r[TC_MAX_GEARS];
} ratio_set;
static const ratio_set ratio_sets[] = {
    {4, -1, "GM 4L60-E 4AT", {3.06, 1.62, 1.00, 0.70}},
    {5, -1, "Toyota A750 5AT", {3.520, 2.042, 1.400, 1.000, 0.716}},
    {6, -1, "GM 6T40 6AT", {4.584, 2.964, 1.912, 1.446, 1.000, 0.746}},
    {7, -1, "Mercedes 7G-Tronic 7AT", {4.377, 2.859, 1.921, 1.368, 1.000, 0.820, 0.728}},
    {8, 0, "Aisin AWF8F35 8AT", {5.519, 3.184, 2.050, 1.492, 1.235, 1.000, 0.801, 0.673}},
    {8, 1, "ZF 8HP 8AT", {4.696, 3.130, 2.104, 1.667, 1.285, 1.000, 0.839, 0.667}},
    {9, 0, "ZF 9HP 9AT", {4.70, 2.84, 1.91, 1.38, 1.00, 0.81, 0.70, 0.58, 0.48}},
    {9, 1, "Mercedes 9G-Tronic 9AT", {5.503, 3.333, 2.315, 1.661, 1.211, 1.000, 0.865, 0.717, 0.601}},
    {10, -1, "Ford/GM 10R80 10AT",
     {4.696, 2.985, 2.146, 1.769, 1.520, 1.275, 1.000, 0.854, 0.689, 0.636}},
};

/* A CVT as a stepped automatic: TC_CVT_STEPS ratios spaced geometrically over the ratio
 * range of the Jatco CVT8 (2.631 to 0.378, the paper's benchmarked Altima CVT). */
#define TC_CVT_STEPS 12
#define TC_CVT_LOW 2.631
#define TC_CVT_HIGH 0.378

/* A manual is driven on the test by the manufacturer's shift schedule, not by ALPHAshift's
 * lowest-consumption choice: its minimum engine speeds are raised by this (assumption). */
#define TC_MT_SHIFT_OFFSET_RPM 400.0

/* Tire rolling radius range, m: a radius from N/V, the axle and the ratio set's top gear
 * outside it means that the set's top gear is not the row's; the radius is then held at the
 * nearer end and the ratios rescaled so that top gear x axle still gives the row's N/V.
 * A row without an axle ratio (0) takes TC_RADIUS_DEFAULT and the final drive from N/V. */
#define TC_RADIUS_MIN 0.28
#define TC_RADIUS_MAX 0.40
#define TC_RADIUS_DEFAULT 0.33

/* Per kind: gearbox torque efficiency, pump loss x the Camry's, shift time, lockup from gear
 * (-1: vintage), clutch launch speed (0: none). Assumptions, doc/tstcar.md. */
static const struct {
  double eff, pump, shift_s;
  int locked_gear;
  double launch_rpm, shift_offset_rpm;
} kind_table[] = {
    [TC_AT] = {0.965, 1.0, 0.5, -1, 0, 0},
    [TC_CVT] = {0.935, 2.0, 0.2, 2, 0, 0},
    [TC_MT] = {0.975, 0.0, 0.5, 1, 1000, TC_MT_SHIFT_OFFSET_RPM},
    [TC_DCT] = {0.970, 0.5, 0.3, 1, 1000, 0},
};

/* Final drive efficiency by drive code (paper, "Transmissions & Final Drive": a RWD
 * differential 96.2 %, the FWD transaxle's 98 % is in the gearbox's efficiency); AWD and 4WD
 * add a transfer case and second axle (assumption: 99 %). */
#define TC_FD_RWD (0.962 / 0.98)
#define TC_FD_AWD_EXTRA 0.99

/* ALPHA's engine speed at 60 mph in top gear for past and present vintages against
 * displacement (doc/vehicles.md): a row this far or more below it is of the future vintage
 * (half the paper's 250 rpm future downspeeding). */
static const double n60_disp_L[] = {1.4, 1.6, 1.8, 2.2, 2.5, 2.8, 3.4, 4.0, 4.3};
static const double n60_rpm[] = {2050, 1950, 1850, 1740, 1725, 1710, 1660, 1600, 1570};
#define TC_FUTURE_MARGIN_RPM 125.0

static double n60_present(double disp_L) {
  const int n = (int)(sizeof n60_rpm / sizeof n60_rpm[0]);
  if (disp_L <= n60_disp_L[0]) return n60_rpm[0];
  for (int i = 1; i < n; i++)
    if (disp_L <= n60_disp_L[i])
      return n60_rpm[i - 1] + (n60_rpm[i] - n60_rpm[i - 1]) * (disp_L - n60_disp_L[i - 1]) /
                                  (n60_disp_L[i] - n60_disp_L[i - 1]);
  return n60_rpm[n - 1];
}

/* A hybrid (the generic vehicle is conventional): by its model name, the only input that
 * tells. Words matched case-insensitively; also a number followed by 'h' ("LC 500h"). */
static const char *const hybrid_words[] = {"hybrid", "hev", "phev", "prius", "prime",
                                           "insight", "ioniq", "niro", NULL};

static int is_hybrid(const char *model) {
  char w[TC_LABEL];
  const char *p = model;
  while (*p) {
    while (*p && !isalnum((unsigned char)*p)) p++;
    size_t n = 0;
    while (isalnum((unsigned char)p[n]) && n + 1 < sizeof w) {
      w[n] = (char)tolower((unsigned char)p[n]);
      n++;
    }
    w[n] = '\0';
    p += n;
    if (!n) break;
    for (int i = 0; hybrid_words[i]; i++)
      if (!strcmp(w, hybrid_words[i])) return 1;
    if (n >= 2 && w[n - 1] == 'h' && isdigit((unsigned char)w[n - 2])) {
      size_t k = 0;
      while (k < n - 1 && isdigit((unsigned char)w[k])) k++;
      if (k == n - 1) return 1;
    }
  }
  return 0;
}

/* The test car list's codes, and the fuel economy guide's spellings of the same kinds (AV,
 * AV-S: variable ratio; AM-S: automated manual with select shift; S: select shift). */
static const struct {
  const char *code;
  tc_kind kind;
} kind_codes[] = {
    {"A", TC_AT},    {"SA", TC_AT},   {"S", TC_AT},      {"CVT", TC_CVT}, {"SCV", TC_CVT},
    {"AV", TC_CVT},  {"AV-S", TC_CVT}, {"AVS", TC_CVT},  {"M", TC_MT},    {"AM", TC_DCT},
    {"AMS", TC_DCT}, {"AM-S", TC_DCT},
};

static int kind_of(const char *code, tc_kind *k) {
  for (size_t i = 0; i < sizeof kind_codes / sizeof kind_codes[0]; i++)
    if (!strcmp(code, kind_codes[i].code)) {
      *k = kind_codes[i].kind;
      return 0;
    }
  return -1;
}

int tc_rules_apply(const tc_row *r, const tc_families *fam, tc_spec *s, char *msg) {
  assert(r && fam && s && msg && fam->n == FAM_N);
  memset(s, 0, sizeof *s);
  if (r->err[0]) return snprintf(msg, TC_MSG, "%s", r->err), -1;
  if (is_hybrid(r->model))
    return snprintf(msg, TC_MSG, "row %d: '%s' is a hybrid by its name; alphasim tstcar builds "
                    "conventional vehicles only", r->row, BD_QUOTE(r->model)), -1;
  if (kind_of(r->trans, &s->kind))
    return snprintf(msg, TC_MSG, "row %d: trans_type_code '%s' is not one alphasim tstcar "
                    "builds (A, SA, S, CVT, SCV, AV, AV-S, M, AM, AMS, AM-S)", r->row, BD_QUOTE(r->trans)), -1;
  const int rwd = !strcmp(r->drive, "R"), awd = !strcmp(r->drive, "A") || !strcmp(r->drive, "4");
  if (!rwd && !awd && strcmp(r->drive, "F"))
    return snprintf(msg, TC_MSG, "row %d: drive_code '%s' is not F, R, A or 4", r->row,
                    BD_QUOTE(r->drive)), -1;
  /* engine */
  s->fam = &fam->f[family_choose(r->rated_hp / r->disp_L)];
  s->scale = engine_scale(r, s->fam);
  s->fuel_factor = s->fam->fuel_factor * (1 + s->fam->resize_k * fabs(log(s->scale)));
  /* gearbox */
  if (s->kind == TC_CVT) {
    s->ngear = TC_CVT_STEPS;
    for (int i = 0; i < TC_CVT_STEPS; i++)
      s->ratios[i] = TC_CVT_LOW * pow(TC_CVT_HIGH / TC_CVT_LOW, (double)i / (TC_CVT_STEPS - 1));
    s->ratio_source = "CVT (Jatco CVT8 range, 12 steps)";
  } else {
    const ratio_set *best = NULL;
    for (size_t i = 0; i < sizeof ratio_sets / sizeof ratio_sets[0]; i++) {
      const ratio_set *q = &ratio_sets[i];
      if (q->n == r->gears && (q->rwd < 0 || q->rwd == (rwd || awd))) best = q;
    }
    if (!best)
      return snprintf(msg, TC_MSG, "row %d: no %d-speed gear ratio set (alphasim tstcar has "
                      "4 to 10 speeds)", r->row, r->gears), -1;
    s->ngear = best->n;
    memcpy(s->ratios, best->r, sizeof(double) * (size_t)best->n);
    s->ratio_source = best->name;
  }
  /* tire: N/V = top gear x axle x wheel rpm per mph, i.e. top x axle / radius is fixed */
  /* N/V 0 (unknown): ALPHA's engine speed at 60 mph for the displacement (the paper's final
   * drive rule) */
  const double nv = r->nv > 0 ? r->nv : n60_present(r->disp_L) / 60.0;
  const double top_per_radius = nv * 2 * M_PI / (TC_MPH * 60.0); /* overall ratio per m */
  if (r->axle > 0) {
    s->final_drive = r->axle;
    s->radius_m = s->ratios[s->ngear - 1] * r->axle / top_per_radius;
    const double rr = fmin(fmax(s->radius_m, TC_RADIUS_MIN), TC_RADIUS_MAX);
    if (rr != s->radius_m) { /* rescale the set: its top gear is not the row's */
      const double k = rr * top_per_radius / (s->ratios[s->ngear - 1] * r->axle);
      for (int i = 0; i < s->ngear; i++) s->ratios[i] *= k;
      s->radius_m = rr;
    }
  } else {
    s->radius_m = TC_RADIUS_DEFAULT;
    s->final_drive = top_per_radius * s->radius_m / s->ratios[s->ngear - 1];
  }
  s->future = nv * 60.0 <= n60_present(r->disp_L) - TC_FUTURE_MARGIN_RPM;
  s->tx_efficiency = kind_table[s->kind].eff;
  s->pump_scale = kind_table[s->kind].pump;
  s->shift_time_s = kind_table[s->kind].shift_s;
  s->locked_gear = kind_table[s->kind].locked_gear;
  s->launch_rpm = kind_table[s->kind].launch_rpm;
  s->shift_offset_rpm = kind_table[s->kind].shift_offset_rpm;
  s->fd_efficiency = rwd ? TC_FD_RWD : awd ? TC_FD_RWD * TC_FD_AWD_EXTRA : 0;
  s->J_wheels = awd ? 3.2 : 1.6; /* kg*m^2: four wheels turn on an AWD dynamometer */
  return 0;
}

int tc_spec_sets(const tc_row *r, const tc_spec *s, const char *data_dir, char *buf, size_t n,
                 const char **set) {
  size_t k = 0;
  int ns = 0;
#define ADD(...)                                                            \
  do {                                                                      \
    int w_ = snprintf(buf + k, n - k, __VA_ARGS__);                         \
    if (w_ < 0 || (size_t)w_ >= n - k || ns >= TC_NSET) return -1;          \
    set[ns++] = buf + k;                                                    \
    k += (size_t)w_ + 1;                                                    \
  } while (0)
  ADD("etw=%.17g[lb]", r->etw_lb);
  ADD("A_target=%.17g[lbf]", r->A_lbf);
  ADD("B_target=%.17g[lbf/mph]", r->B_lbf_mph);
  ADD("C_target=%.17g[lbf/mph^2]", r->C_lbf_mph2);
  ADD("engine_map=%s/engines/%s", data_dir, s->fam->map);
  ADD("engine_scale=%.17g", s->scale);
  ADD("fuel_factor=%.17g", s->fuel_factor);
  ADD("map_max_torque=%.17g", s->fam->t_max_Nm);
  ADD("map_displacement=%.17g[L]", s->fam->disp_L);
  {
    int w = snprintf(buf + k, n - k, "ratios=[");
    if (w < 0 || (size_t)w >= n - k || ns >= TC_NSET) return -1;
    size_t k0 = k;
    k += (size_t)w;
    for (int i = 0; i < s->ngear; i++) {
      w = snprintf(buf + k, n - k, "%s%.17g", i ? " " : "", s->ratios[i]);
      if (w < 0 || (size_t)w >= n - k) return -1;
      k += (size_t)w;
    }
    w = snprintf(buf + k, n - k, "]");
    if (w < 0 || (size_t)w >= n - k) return -1;
    k += (size_t)w + 1;
    set[ns++] = buf + k0;
  }
  ADD("final_drive=%.17g", s->final_drive);
  ADD("radius=%.17g[m]", s->radius_m);
  ADD("vintage=%s", s->future ? "future" : "present");
  ADD("tx_efficiency=%.17g", s->tx_efficiency);
  ADD("pump_scale=%.17g", s->pump_scale);
  ADD("shift_time=%.17g[s]", s->shift_time_s);
  ADD("locked_gear=%d", s->locked_gear);
  ADD("launch_speed=%.17g[rpm]", s->launch_rpm);
  ADD("fd_efficiency=%.17g", s->fd_efficiency);
  ADD("J_wheels=%.17g[kg*m^2]", s->J_wheels);
  ADD("shift_offset=%.17g[rpm]", s->shift_offset_rpm);
#undef ADD
  return ns;
}
