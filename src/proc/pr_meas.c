/* pr_meas.c: measured chassis-dynamometer tests: columns recognised and checked, runs split at
 * engine-off soaks, runs recognised as reference cycles, phases (bags), isolated fuel spikes. */
#include "pr_meas.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "bd_csv.h"
#include "pr_cycle.h"
#include "pr_fuel.h"

/* ---- thresholds (doc/measured.md explains each) ------------------------------------------- */

/* A speed below -1e-9 m/s is an error; above it, a negative reading is rounding and is read
 * as 0 (assumption: the brief's tolerance; a roll speed has no physical negative here). */
#define NEG_SPEED_TOL_MPS 1e-9
/* Fuel readings from -0.05 g/s up to 0 are a meter's zero noise: clipped to 0 and counted;
 * below that an error (assumption: the brief's bound; the D3 Camry files have none). */
#define FUEL_CLIP_KG_S 5e-5
/* An engine-off sample: roll speed below 0.1 mph and fuel flow below 0.02 g/s (assumption:
 * the D3 soak reads exactly 0 mph and 0 cm^3/s; 0.02 g/s is a seventh of the Camry's
 * measured idle fuel, 0.140 g/s in doc/validation.md). */
#define OFF_SPEED_MPS (0.1 * PR_M_PER_S_PER_MPH)
#define OFF_FUEL_KG_S 2e-5
/* Isolated spike: sample i with f_i > 3 g/s and f_i > 10 max(f_{i-1}, f_{i+1}) + 1 g/s
 * (assumption, chosen on the D3 Camry files: it flags the 10.713 cm^3/s sample at t = 311 s
 * of 61811012, 7.9 times over the bound, and nothing else; the closest other sample reaches
 * 73 % of it, t = 2802 s of 61811011). */
#define SPIKE_MIN_KG_S 3e-3
#define SPIKE_FACTOR 10.0
#define SPIKE_ADD_KG_S 1e-3
/* Cycle recognition: the cycle's t = 0 may sit up to 30 s after the run's first sample (the
 * engine idles before the trace starts); a match needs an RMS speed difference below 1 mph
 * (the D3 Camry UDDS runs give at most 0.46 mph) and the run must cover the cycle's length
 * minus 2 s (assumptions: the brief's values). */
#define CYCLE_SHIFT_MAX_S 30.0
#define CYCLE_RMS_MAX_MPS (1.0 * PR_M_PER_S_PER_MPH)
#define CYCLE_SHORT_S 2.0
#define MIN_SAMPLES 10

/* ---- channels ----------------------------------------------------------------------------- */

enum { CH_TIME, CH_SPEED, CH_FUEL, CH_WENG, CH_GEAR, CH_TORQUE, CH_CURRENT, CH_N };

/* What a channel is called and what dimension it must have. */
typedef struct chan_def {
  const char *what;          /* for messages: "time", "speed", ... */
  const char *option;        /* the option that names it ("--time") */
  const char *names[6];      /* recognised names, in order, NULL-terminated */
  signed char dim[BD_NDIM];  /* expected dimension (L, M, T, K, I); fuel: see fuel_kind */
  const char *example;       /* a header with a unit of that dimension */
  int required;              /* the file must have it */
} chan_def;

static const chan_def chans[CH_N] = {
    [CH_TIME] = {"time", "--time", {"Time", "time", "t", NULL}, {0, 0, 1}, "time[s]", 1},
    [CH_SPEED] = {"speed", "--speed", {"Dyno_Spd", "speed", "vehicle_speed", "v", NULL},
                  {1, 0, -1}, "speed[mph]", 1},
    [CH_FUEL] = {"fuel", "--fuel-column",
                 {"Eng_FuelFlow_Direct_DI", "fuel", "fuel_rate", "Eng_FuelFlow", NULL},
                 {0, 1, -1}, "fuel[g/s] or fuel[ccps]", 1},
    [CH_WENG] = {"engine speed", "--engine-speed", {"Eng_Spd", "Eng_Speed", "engine_speed", NULL},
                 {0, 0, -1}, "Eng_Spd[rpm]", 0},
    [CH_GEAR] = {"gear", "--gear", {"Gear", "gear", "Trans_Gear", NULL}, {0}, "Gear", 0},
    [CH_TORQUE] = {"torque", "--torque", {"Eng_Trq", "engine_torque", NULL}, {2, 1, -2},
                   "Eng_Trq[Nm]", 0},
    [CH_CURRENT] = {"battery current", "--current", {"Batt_Curr", "battery_current", NULL},
                    {0, 0, 0, 0, 1}, "Batt_Curr[A]", 0},
};

/* "a, b, c": the file's column headers, for messages (cut: bd_csv_columns_str). */
static void list_columns(const bd_csv *c, char *buf, size_t n) { bd_csv_columns_str(c, buf, n); }

static void list_names(const chan_def *d, char *buf, size_t n) {
  size_t k = 0;
  buf[0] = '\0';
  for (int i = 0; d->names[i] && k < n; i++) {
    int w = snprintf(buf + k, n - k, "%s%s", i ? ", " : "", d->names[i]);
    if (w < 0) break;
    k += (size_t)w;
  }
}

/* Column of channel ch: the one named by the option, else (option NULL, or "" for a required
 * channel) the first recognised name; an optional channel named "" or "-" is not read.
 * Returns the index, -1 when an optional channel is absent or not to be read, -2 on error. */
static int find_channel(const bd_csv *c, int ch, const char *given, bd_err *e) {
  const chan_def *d = &chans[ch];
  char cols[1024];
  if (given && !d->required && (!*given || !strcmp(given, "-"))) return -1; /* never read */
  if (given && *given) {
    int k = bd_csv_find(c, given);
    if (k >= 0) return k;
    list_columns(c, cols, sizeof cols);
    bd_err_set(e, c->file, c->header_line, "%s column '%s' (%s) not in the file (columns: %s)",
               d->what, given, d->option, cols);
    return -2;
  }
  for (int i = 0; d->names[i]; i++) {
    int k = bd_csv_find(c, d->names[i]);
    if (k >= 0) return k;
  }
  if (!d->required) return -1;
  char names[256];
  list_names(d, names, sizeof names);
  list_columns(c, cols, sizeof cols);
  bd_err_set(e, c->file, c->header_line,
             "no %s column: none of %s (name one with %s COLUMN; columns: %s)", d->what, names,
             d->option, cols);
  return -2;
}

static int dim_is(const bd_unit *u, const signed char *dim) {
  for (int k = 0; k < BD_NDIM; k++)
    if (u->dim[k] != dim[k]) return 0;
  return 1;
}

/* Check that column col has the dimension of channel ch (the fuel: a mass or volume flow,
 * *volumetric set). -1 with "FILE:LINE: column N (header): ..." otherwise. */
static int check_dim(const bd_csv *c, int ch, int col, int *volumetric, bd_err *e) {
  const chan_def *d = &chans[ch];
  const bd_unit *u = &c->unit[col];
  static const signed char vol_flow[BD_NDIM] = {3, 0, -1};
  int ok;
  if (ch == CH_FUEL) {
    *volumetric = dim_is(u, vol_flow);
    ok = *volumetric || dim_is(u, d->dim);
  } else {
    ok = dim_is(u, d->dim);
  }
  if (ok) return 0;
  const int dimless = bd_unit_is_dimensionless(u);
  if (!c->has_unit[col] && dimless)
    return bd_err_set(e, c->file, c->header_line,
                      "column %d (%s): no unit in the header; the %s column needs one, e.g. %s",
                      col + 1, c->header[col], d->what, d->example);
  char si[64];
  bd_unit_si_name(u, si, sizeof si);
  if (ch == CH_FUEL)
    return bd_err_set(e, c->file, c->header_line,
                      "column %d (%s): the fuel column must be a mass flow (kg/s, e.g. g/s) or a "
                      "volume flow (m^3/s, e.g. ccps), not %s",
                      col + 1, c->header[col], si);
  if (ch == CH_GEAR)
    return bd_err_set(e, c->file, c->header_line,
                      "column %d (%s): the gear column is a number without dimension, not %s",
                      col + 1, c->header[col], si);
  bd_unit want = {1, 0, {0}};
  memcpy(want.dim, d->dim, sizeof want.dim);
  char ws[64];
  bd_unit_si_name(&want, ws, sizeof ws);
  return bd_err_set(e, c->file, c->header_line,
                    "column %d (%s): the %s column needs a unit of %s (e.g. %s), not %s", col + 1,
                    c->header[col], d->what, ws, d->example, si);
}

/* ---- helpers ------------------------------------------------------------------------------ */

void pr_meas_free(pr_meas *m) {
  if (!m) return;
  free(m->path);
  free(m->t);
  free(m->v);
  free(m->fuel);
  free(m->w_eng);
  free(m->gear);
  free(m->T_eng);
  free(m->I_batt);
  free(m->line);
  memset(m, 0, sizeof *m);
}

/* k-th smallest of a[0..n-1] (reorders a; Hoare's selection, O(n) on average). */
static double select_kth(double *a, long n, long k) {
  assert(n > 0 && k >= 0 && k < n);
  long lo = 0, hi = n - 1;
  while (lo < hi) {
    const double p = a[lo + (hi - lo) / 2];
    long i = lo, j = hi;
    while (i <= j) {
      while (a[i] < p) i++;
      while (a[j] > p) j--;
      if (i <= j) {
        double x = a[i];
        a[i] = a[j];
        a[j] = x;
        i++;
        j--;
      }
    }
    if (k <= j)
      hi = j;
    else if (k >= i)
      lo = i;
    else
      break;
  }
  return a[k];
}

/* Median sample interval (n >= 2). */
static int median_dt(pr_meas *m, bd_err *e) {
  double *d = malloc(sizeof(double) * (size_t)(m->n - 1));
  if (!d) return bd_err_set(e, m->path, 0, "out of memory");
  for (long i = 1; i < m->n; i++) d[i - 1] = m->t[i] - m->t[i - 1];
  const long nd = m->n - 1;
  double med = select_kth(d, nd, nd / 2);
  if (nd % 2 == 0) { /* even count: mean of the two middle values */
    double lo = d[0];
    for (long i = 1; i < nd / 2; i++) /* the largest of the lower half */
      if (d[i] > lo) lo = d[i];
    med = 0.5 * (med + lo);
  }
  free(d);
  m->dt_s = med;
  return 0;
}

/* Cycle name: the file's stem before the first '_' (".../udds_mph.csv" -> "udds"). */
static void cycle_name(const char *path, char *buf, size_t n) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  size_t k = strcspn(b, "_.");
  if (k == 0) k = strlen(b);
  if (k >= n) k = n - 1;
  memcpy(buf, b, k);
  buf[k] = '\0';
}

/* Trace speed at cycle time tc (linear, held beyond the ends); *h is a search hint that only
 * moves forward while tc increases. */
static double trace_at(const pr_cycle *c, double tc, long *h) {
  if (tc <= c->t_s[0]) return c->v_mps[0];
  if (tc >= c->t_s[c->n - 1]) return c->v_mps[c->n - 1];
  while (*h + 1 < c->n - 1 && c->t_s[*h + 1] <= tc) (*h)++;
  const long k = *h;
  return c->v_mps[k] + (c->v_mps[k + 1] - c->v_mps[k]) * (tc - c->t_s[k]) /
                           (c->t_s[k + 1] - c->t_s[k]);
}

/* Best start of cycle c in run r: the sample time s (within CYCLE_SHIFT_MAX_S of the run's
 * start, with the run covering s + length - CYCLE_SHORT_S) of least RMS speed difference over
 * the measured samples in [s, s + length]. 0 with *rms, *shift; -1 if no start qualifies. */
static int match_cycle(const pr_meas *m, const pr_meas_run *r, const pr_cycle *c, double *rms,
                       double *shift) {
  const double len = pr_cycle_end_s(c);
  double best = INFINITY, bs = 0;
  for (long k = r->i0; k <= r->i1 && m->t[k] - r->t0 <= CYCLE_SHIFT_MAX_S + 1e-9; k++) {
    const double s = m->t[k];
    if (r->t1 < s + len - CYCLE_SHORT_S) break; /* later starts cover even less */
    double sum = 0;
    long cnt = 0, h = 0;
    for (long i = k; i <= r->i1 && m->t[i] <= s + len + 1e-9; i++, cnt++) {
      const double d = m->v[i] - trace_at(c, m->t[i] - s, &h);
      sum += d * d;
    }
    const double q = sqrt(sum / (double)cnt);
    if (q < best) {
      best = q;
      bs = s;
    }
  }
  if (!isfinite(best)) return -1;
  *rms = best;
  *shift = bs;
  return 0;
}

static int is_off(const pr_meas *m, long i) {
  return m->v[i] < OFF_SPEED_MPS && m->fuel[i] < OFF_FUEL_KG_S;
}

static int add_run(pr_meas *m, long i0, long i1, double soak_min, bd_err *e) {
  assert(i0 <= i1);
  if (m->nrun >= PR_MEAS_MAX_RUN)
    return bd_err_set(e, m->path, m->line[i0],
                      "more than %d runs (engine-off soaks of at least %g s split the file)",
                      PR_MEAS_MAX_RUN, soak_min);
  pr_meas_run *r = &m->run[m->nrun];
  memset(r, 0, sizeof *r);
  r->i0 = i0;
  r->i1 = i1;
  r->t0 = m->t[i0];
  r->t1 = m->t[i1];
  r->soak_s = m->nrun ? r->t0 - m->run[m->nrun - 1].t1 : -1;
  r->cycle_shift_s = r->t0;
  r->cycle_ref = -1;
  m->nrun++;
  return 0;
}

/* Split the samples at engine-off stretches spanning at least soak_min seconds. */
static int split_runs(pr_meas *m, double soak_min, bd_err *e) {
  long start = 0, i = 0;
  while (i < m->n) {
    if (!is_off(m, i)) {
      i++;
      continue;
    }
    const long a = i;
    while (i + 1 < m->n && is_off(m, i + 1)) i++;
    const long b = i++;
    if (m->t[b] - m->t[a] >= soak_min) {
      if (a > start && add_run(m, start, a - 1, soak_min, e)) return -1;
      start = b + 1;
    }
  }
  if (start < m->n && add_run(m, start, m->n - 1, soak_min, e)) return -1;
  if (m->nrun == 0)
    return bd_err_set(e, m->path, m->line[0],
                      "no run: the engine is off throughout (speed below 0.1 mph and fuel "
                      "below 0.02 g/s for %g s or more)",
                      soak_min);
  return 0;
}

/* Recognise each run as one of the reference cycles. */
static int recognise(pr_meas *m, const char *const *refs, bd_err *e) {
  int nc = 0;
  while (refs[nc]) nc++;
  if (!nc) return 0;
  pr_cycle *cyc = calloc((size_t)nc, sizeof *cyc);
  if (!cyc) return bd_err_set(e, m->path, 0, "out of memory");
  int rc = 0;
  for (int j = 0; j < nc && !rc; j++) rc = pr_cycle_read(refs[j], &cyc[j], e);
  for (int r = 0; r < m->nrun && !rc; r++) {
    pr_meas_run *run = &m->run[r];
    int best = -1;
    double brms = INFINITY, bshift = 0;
    for (int j = 0; j < nc; j++) {
      double q, s;
      if (match_cycle(m, run, &cyc[j], &q, &s) == 0 && q < brms) {
        best = j;
        brms = q;
        bshift = s;
      }
    }
    if (best >= 0 && brms < CYCLE_RMS_MAX_MPS) {
      cycle_name(refs[best], run->cycle, sizeof run->cycle);
      run->cycle_rms_mps = brms;
      run->cycle_shift_s = bshift;
      run->cycle_ref = best;
    }
  }
  for (int j = 0; j < nc; j++) pr_cycle_free(&cyc[j]);
  free(cyc);
  return rc;
}

static int add_phase(pr_meas *m, const char *name, int run, double t0, double t1, bd_err *e) {
  if (m->nphase >= PR_MEAS_MAX_PHASE)
    return bd_err_set(e, m->path, 0, "more than %d phases", PR_MEAS_MAX_PHASE);
  pr_meas_phase *p = &m->phase[m->nphase++];
  snprintf(p->name, sizeof p->name, "%s", name);
  p->run = run;
  p->t0 = t0;
  p->t1 = t1;
  return 0;
}

/* Phases from the recognised cycles: UDDS bags 1/2, 3/4, then uddsK_a/_b; HWFET, US06 and any
 * other cycle one phase over its length (name, then name_2, name_3 when it repeats); an
 * unrecognised run one phase "runK" over the whole run. Cycle times become file times. */
static int auto_phases(pr_meas *m, bd_err *e) {
  const pr_test_def *ftp = &pr_tests[PR_FTP];
  for (int r = 0; r < m->nrun; r++) {
    const pr_meas_run *run = &m->run[r];
    char name[sizeof m->phase[0].name];
    if (!run->cycle[0]) {
      snprintf(name, sizeof name, "run%d", r + 1);
      if (add_phase(m, name, r, run->t0, run->t1, e)) return -1;
      continue;
    }
    int k = 1; /* occurrence of this cycle in the file */
    for (int q = 0; q < r; q++) k += !strcmp(m->run[q].cycle, run->cycle);
    const double s = run->cycle_shift_s;
    if (!strcasecmp(run->cycle, "udds")) {
      for (int b = 0; b < 2; b++) {
        const pr_seg *g = &ftp->phase[b].seg[0]; /* bag 1: 0-505 s, bag 2: 505-1369 s */
        if (k <= 2)
          snprintf(name, sizeof name, "bag%d", 2 * (k - 1) + b + 1);
        else
          snprintf(name, sizeof name, "udds%d_%c", k, 'a' + b);
        const double t0 = fmax(s + g->t0_s, run->t0), t1 = fmin(s + g->t1_s, run->t1);
        if (t1 > t0 && add_phase(m, name, r, t0, t1, e)) return -1;
      }
      continue;
    }
    double len = -1;
    if (!strcasecmp(run->cycle, "hwfet")) len = pr_tests[PR_HWFET].cycle_end_s;
    if (!strcasecmp(run->cycle, "us06")) len = pr_tests[PR_US06].cycle_end_s;
    if (k == 1)
      snprintf(name, sizeof name, "%s", run->cycle);
    else
      snprintf(name, sizeof name, "%s_%d", run->cycle, k);
    const double t1 = len > 0 ? fmin(s + len, run->t1) : run->t1;
    if (t1 > s && add_phase(m, name, r, fmax(s, run->t0), t1, e)) return -1;
  }
  return 0;
}

/* --phases "NAME:T0-T1,...": each item checked, in the given order. */
static int user_phases(pr_meas *m, const char *text, bd_err *e) {
  char *buf = strdup(text);
  if (!buf) return bd_err_set(e, m->path, 0, "out of memory");
  int rc = 0, item = 0;
  char *p = buf;
  for (;;) {
    char *end = strchr(p, ',');
    if (end) *end = '\0';
    item++;
    while (*p == ' ') p++;
    size_t l = strlen(p);
    while (l > 0 && p[l - 1] == ' ') p[--l] = '\0';
#define PHASE_ERR(...)                                                                   \
  do {                                                                                   \
    char what_[256];                                                                     \
    snprintf(what_, sizeof what_, __VA_ARGS__);                                          \
    rc = bd_err_set(e, m->path, 0, "--phases item %d '%s': %s", item, p, what_);         \
    goto done;                                                                           \
  } while (0)
    if (!*p) PHASE_ERR("empty item (syntax NAME:T0-T1[,NAME:T0-T1...])");
    char *colon = strchr(p, ':');
    if (!colon) PHASE_ERR("expected NAME:T0-T1 (no ':')");
    const size_t nl = (size_t)(colon - p);
    if (nl == 0) PHASE_ERR("empty name");
    if (nl >= sizeof m->phase[0].name)
      PHASE_ERR("name longer than %d characters", (int)sizeof m->phase[0].name - 1);
    for (size_t i = 0; i < nl; i++) {
      const char ch = p[i];
      if (!((ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
            ch == '_' || ch == '-'))
        PHASE_ERR("name character '%c' is not one of A-Z a-z 0-9 _ -", ch);
    }
    char name[sizeof m->phase[0].name];
    memcpy(name, p, nl);
    name[nl] = '\0';
    char *q = colon + 1, *qe;
    const double t0 = strtod(q, &qe);
    if (qe == q || *qe != '-') PHASE_ERR("expected T0-T1 after the name (times in s)");
    q = qe + 1;
    const double t1 = strtod(q, &qe);
    if (qe == q || *qe) PHASE_ERR("expected T0-T1 after the name (times in s)");
    if (!isfinite(t0) || !isfinite(t1)) PHASE_ERR("times must be finite");
    if (!(t0 < t1)) PHASE_ERR("T0 must be less than T1");
    if (t0 < m->t[0] || t1 > m->t[m->n - 1])
      PHASE_ERR("outside the data (t = %g to %g s)", m->t[0], m->t[m->n - 1]);
    int run = -1;
    for (int r = 0; r < m->nrun; r++)
      if (m->run[r].t0 <= t0 && t1 <= m->run[r].t1) run = r;
    if (run < 0) {
      char runs[160];
      size_t k = 0;
      runs[0] = '\0';
      for (int r = 0; r < m->nrun && k < sizeof runs; r++) {
        int w = snprintf(runs + k, sizeof runs - k, "%s%g-%g s", r ? ", " : "", m->run[r].t0,
                         m->run[r].t1);
        if (w < 0) break;
        k += (size_t)w;
      }
      PHASE_ERR("not inside one run (runs: %s)", runs);
    }
    for (int j = 0; j < m->nphase; j++) {
      const pr_meas_phase *o = &m->phase[j];
      if (!strcmp(o->name, name)) PHASE_ERR("duplicate name (item %d)", j + 1);
      if (t0 < o->t1 && o->t0 < t1)
        PHASE_ERR("overlaps item %d (%s:%g-%g)", j + 1, o->name, o->t0, o->t1);
    }
    if (add_phase(m, name, run, t0, t1, e)) {
      rc = -1;
      goto done;
    }
#undef PHASE_ERR
    if (!end) break;
    p = end + 1;
  }
done:
  free(buf);
  return rc;
}

static void find_spikes(pr_meas *m) {
  for (long i = 1; i + 1 < m->n; i++) {
    const double f = m->fuel[i], nb = fmax(m->fuel[i - 1], m->fuel[i + 1]);
    if (!(f > SPIKE_MIN_KG_S && f > SPIKE_FACTOR * nb + SPIKE_ADD_KG_S)) continue;
    if (m->nspike < PR_MEAS_MAX_SPIKE)
      m->spike[m->nspike++] = (pr_meas_spike){i, m->line[i], m->t[i], f};
    m->nspike_total++;
  }
}

/* ---- reading ------------------------------------------------------------------------------ */

/* Copy and check the rows: time strictly increasing without gaps, no negative speed or fuel
 * (tiny negative fuel clipped). */
static int read_rows(pr_meas *m, const bd_csv *c, const int *col, double rho, bd_err *e) {
  const int ct = col[CH_TIME], cv = col[CH_SPEED], cf = col[CH_FUEL];
  for (long i = 0; i < m->n; i++) {
    const int row = (int)i, ln = c->line[i];
    m->line[i] = ln;
    const double t = bd_csv_at(c, row, ct);
    m->t[i] = t;
    if (i > 0) {
      const double tp = m->t[i - 1], dt = t - tp;
      if (dt == 0)
        return bd_err_set(e, c->file, ln,
                          "column %d (%s): duplicate time %g s (the row before has the same "
                          "time)",
                          ct + 1, c->header[ct], t);
      if (dt < 0)
        return bd_err_set(e, c->file, ln, "column %d (%s): time goes backwards: %g s after %g s",
                          ct + 1, c->header[ct], t, tp);
      if (dt > PR_MEAS_MAX_DT_S)
        return bd_err_set(e, c->file, ln,
                          "column %d (%s): gap of %g s after t = %g s (longest interval "
                          "accepted: %g s)",
                          ct + 1, c->header[ct], dt, tp, PR_MEAS_MAX_DT_S);
    }
    double v = bd_csv_at(c, row, cv);
    if (v < -NEG_SPEED_TOL_MPS)
      return bd_err_set(e, c->file, ln, "column %d (%s): negative speed %g (%g m/s)", cv + 1,
                        c->header[cv], bd_unit_from_si(&c->unit[cv], v), v);
    m->v[i] = v < 0 ? 0 : v;
    const double f = bd_csv_at(c, row, cf) * rho;
    if (f < -FUEL_CLIP_KG_S)
      return bd_err_set(e, c->file, ln,
                        "column %d (%s): negative fuel flow %g (%g g/s; readings down to "
                        "-0.05 g/s are clipped to 0 as meter noise)",
                        cf + 1, c->header[cf], bd_unit_from_si(&c->unit[cf], f / rho), f * 1e3);
    if (f < 0) m->nfuel_clipped++;
    m->fuel[i] = f < 0 ? 0 : f;
  }
  double *opt[CH_N] = {[CH_WENG] = m->w_eng, [CH_GEAR] = m->gear, [CH_TORQUE] = m->T_eng,
                       [CH_CURRENT] = m->I_batt};
  for (int ch = CH_WENG; ch < CH_N; ch++)
    if (opt[ch])
      for (long i = 0; i < m->n; i++) opt[ch][i] = bd_csv_at(c, (int)i, col[ch]);
  return 0;
}

static int read_table(const bd_csv *c, const pr_meas_opts *o, pr_meas *m, bd_err *e) {
  const char *given[CH_N] = {o->time_col,  o->speed_col,  o->fuel_col,  o->engine_speed_col,
                             o->gear_col,  o->torque_col, o->current_col};
  int col[CH_N];
  for (int ch = 0; ch < CH_N; ch++) {
    col[ch] = find_channel(c, ch, given[ch], e);
    if (col[ch] == -2) return -1;
  }
  int vol = 0;
  for (int ch = 0; ch < CH_N; ch++)
    if (col[ch] >= 0 && check_dim(c, ch, col[ch], &vol, e)) return -1;
  double rho = 1; /* factor from the fuel column's SI value to kg/s */
  if (vol) {
    /* the D3 fuel column's test fuel is documented (Tier 2 certification fuel, PROVENANCE.md):
     * its density applies unless one is given */
    const int d3 = !strcmp(c->name[col[CH_FUEL]], "Eng_FuelFlow_Direct_DI");
    rho = o->density_kg_m3 > 0 ? o->density_kg_m3 : d3 ? o->d3_density_kg_m3 : 0;
    if (!(rho > 0))
      return bd_err_set(e, c->file, c->header_line,
                        "column %d (%s): volumetric fuel needs a density: give --density or "
                        "--test-fuel NAME (its specific gravity in fuels.csv)",
                        col[CH_FUEL] + 1, c->header[col[CH_FUEL]]);
    m->density_kg_m3 = rho;
  }
  m->fuel_volumetric = vol;
  /* the first bad cell (empty, not a number, NaN, Inf) of the columns read, by row */
  int bad = -1;
  for (int ch = 0; ch < CH_N; ch++) {
    const int k = col[ch];
    if (k >= 0 && c->bad[k].row && (bad < 0 || c->bad[k].row < c->bad[bad].row)) bad = k;
  }
  if (bad >= 0) return bd_csv_check_numeric(c, bad, e);
  snprintf(m->col_time, sizeof m->col_time, "%s", c->header[col[CH_TIME]]);
  snprintf(m->col_speed, sizeof m->col_speed, "%s", c->header[col[CH_SPEED]]);
  snprintf(m->col_fuel, sizeof m->col_fuel, "%s", c->header[col[CH_FUEL]]);
  m->n = c->nrows;
  const size_t nd = sizeof(double) * (size_t)m->n;
  m->t = malloc(nd);
  m->v = malloc(nd);
  m->fuel = malloc(nd);
  m->line = malloc(sizeof(int) * (size_t)m->n);
  int oom = !m->t || !m->v || !m->fuel || !m->line;
  double **opt[CH_N] = {[CH_WENG] = &m->w_eng, [CH_GEAR] = &m->gear, [CH_TORQUE] = &m->T_eng,
                        [CH_CURRENT] = &m->I_batt};
  for (int ch = CH_WENG; ch < CH_N; ch++)
    if (col[ch] >= 0) oom |= !(*opt[ch] = malloc(nd));
  if (oom) return bd_err_set(e, c->file, 0, "out of memory");
  if (read_rows(m, c, col, rho, e)) return -1;
  if (m->n < MIN_SAMPLES)
    return bd_err_set(e, c->file, m->line[m->n - 1], "only %ld samples (at least %d needed)",
                      m->n, MIN_SAMPLES);
  return 0;
}

int pr_meas_read(const char *path, const pr_meas_opts *o, pr_meas *m, bd_err *e) {
  assert(path && m);
  static const pr_meas_opts none = {0};
  if (!o) o = &none;
  memset(m, 0, sizeof *m);
  bd_csv *c = bd_csv_read(path, e);
  if (!c) return -1;
  m->path = strdup(path);
  int rc = m->path ? 0 : bd_err_set(e, path, 0, "out of memory");
  if (!rc) rc = read_table(c, o, m, e);
  bd_csv_free(c);
  const double soak_min = o->soak_min_s > 0 ? o->soak_min_s : PR_MEAS_SOAK_MIN_S;
  if (!rc) rc = median_dt(m, e);
  if (!rc) rc = split_runs(m, soak_min, e);
  if (!rc && o->ref_cycles) rc = recognise(m, o->ref_cycles, e);
  if (!rc) rc = o->phases ? user_phases(m, o->phases, e) : auto_phases(m, e);
  if (!rc) find_spikes(m);
  if (rc) pr_meas_free(m);
  return rc;
}

/* ---- integrals ---------------------------------------------------------------------------- */

/* Trapezoid integral of y over [t0, t1] clipped to the data, the ends interpolated. */
static double integrate(const pr_meas *m, const double *y, double t0, double t1) {
  assert(m->n >= 2);
  const double *t = m->t;
  if (t0 < t[0]) t0 = t[0];
  if (t1 > t[m->n - 1]) t1 = t[m->n - 1];
  if (!(t1 > t0)) return 0;
  long lo = 0, hi = m->n - 1; /* first k with t[k] > t0: t[lo] <= t0 < t[hi] */
  while (hi - lo > 1) {
    const long mid = lo + (hi - lo) / 2;
    if (t[mid] > t0)
      hi = mid;
    else
      lo = mid;
  }
  long k = hi;
  double ta = t0, ya = y[k - 1] + (y[k] - y[k - 1]) * (t0 - t[k - 1]) / (t[k] - t[k - 1]);
  double s = 0;
  for (; k < m->n && t[k] < t1; k++) {
    s += 0.5 * (ya + y[k]) * (t[k] - ta);
    ta = t[k];
    ya = y[k];
  }
  assert(k < m->n && k >= 1);
  const double yb = y[k - 1] + (y[k] - y[k - 1]) * (t1 - t[k - 1]) / (t[k] - t[k - 1]);
  return s + 0.5 * (ya + yb) * (t1 - ta);
}

double pr_meas_fuel_kg(const pr_meas *m, double t0_s, double t1_s) {
  return integrate(m, m->fuel, t0_s, t1_s);
}

double pr_meas_distance_m(const pr_meas *m, double t0_s, double t1_s) {
  return integrate(m, m->v, t0_s, t1_s);
}
