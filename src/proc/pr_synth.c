/* pr_synth.c: `alphasim synth`: a measured test made from the model plus effects it does not
 * declare, read through a fuel meter (lag, averaging, noise, quantisation) at 1 Hz and written
 * in the Argonne D3 layout (Time[s], Eng_FuelFlow_Direct_DI[ccps], Dyno_Spd[mph]). */
#include "pr_synth.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "bd_netlist.h"
#include "pr_cycle.h"
#include "pr_edit.h"
#include "pr_run.h"


/* The vehicle's text with the effects wired in; malloc'd. */
static char *effects_text(const pr_synth_opts *o, size_t *len, int *soak, bd_err *e) {
  char veh[64];
  if (pr_effect_vehicle(o->vehicle, NULL, 0, veh, sizeof veh, e)) return NULL;
  pr_edit *ed = pr_edit_open(o->vehicle, e);
  if (!ed) return NULL;
  char *text = NULL;
  *soak = 0;
  for (int i = 0; i < o->nfx; i++) *soak |= o->fx[i].fx->soak;
  if (*soak && pr_edit_param(ed, "soak", "43200", "s", "engine-off time before the run", e))
    goto done;
  for (int i = 0; i < o->nfx; i++) {
    const pr_synth_fx *s = &o->fx[i];
    const char *pn[PR_SYNTH_MAX_PARAM + 2], *pv[PR_SYNTH_MAX_PARAM + 2],
        *pu[PR_SYNTH_MAX_PARAM + 2];
    int k = 0;
    for (int p = 0; p < s->nparam; p++) {
      pn[k] = s->name[p];
      pv[k] = s->value[p];
      pu[k++] = NULL;
    }
    if (s->fx->soak) {
      pn[k] = "soak";
      pv[k] = "soak";
      pu[k++] = NULL;
    }
    pn[k] = pv[k] = pu[k] = NULL;
    char name[64];
    if (pr_edit_unique_name(ed, s->fx->name, name, sizeof name)) {
      bd_err_set(e, o->vehicle, 0, "no free block name for effect '%s'", s->fx->name);
      goto done;
    }
    if (pr_effect_insert(ed, veh, s->fx, name, pn, pv, pu, 1, e)) goto done;
  }
  text = pr_edit_text(ed, len, e);
done:
  pr_edit_free(ed);
  return text;
}

static int simulate(const pr_synth_opts *o, const char *text, size_t len, int soak,
                    double end_s, pr_run *run, bd_err *e) {
  const char *set[66];
  int n = 0;
  for (int i = 0; i < o->nset && n < 64; i++) set[n++] = o->set[i];
  char s[64];
  if (soak) {
    snprintf(s, sizeof s, "soak=%g", o->warm ? 0.0 : 43200.0);
    set[n++] = s;
  }
  pr_vehicle v = {o->vehicle, o->registry, set, n, NULL, text, len};
  v.max_steps = o->max_steps;
  pr_model *pm = pr_model_load(&v, o->cycle, end_s, e);
  if (!pm) return -1;
  const int rc = pr_model_run(pm, end_s, 0, end_s, NULL, run, e);
  pr_model_free(pm);
  return rc;
}

/* The meter's reading at t: fuel averaged over [t - lag - win, t - lag], g/s. */
static double reading(const pr_trace *tr, double t, double lag, double win) {
  const double tb = t - lag;
  if (win > 1e-9)
    return 1e3 * (pr_trace_at(tr, tr->m_fuel, tb) - pr_trace_at(tr, tr->m_fuel, tb - win)) / win;
  const double h = tr->t[1] - tr->t[0];
  return 1e3 * (pr_trace_at(tr, tr->m_fuel, tb + h) - pr_trace_at(tr, tr->m_fuel, tb - h)) /
         (2 * h);
}

int pr_synth_run(const pr_synth_opts *o, const char *out, pr_synth_result *r, bd_err *e) {
  memset(r, 0, sizeof *r);
  if (bd_same_file(out, o->vehicle) || bd_same_file(out, o->cycle))
    return bd_err_set(e, out, 0, "-o names an input of this command; write the test to a new "
                      "file");
  if (!(o->lag_s >= 0 && o->lag_s + o->window_s <= 4.5))
    return bd_err_set(e, "command line", 0, "--lag and --window must be >= 0 with lag + window "
                      "<= 4.5 s (the run starts 5 s before the cycle)");
  double d0 = 0, d1 = 0, df = 0;
  if (o->drift && (sscanf(o->drift, "%lf:%lf:%lf", &d0, &d1, &df) != 3 || !(d1 > d0)))
    return bd_err_set(e, "command line", 0, "--drift '%s': expected T0:T1:FRACTION with T0 < T1",
                      o->drift);
  pr_cycle cyc;
  if (pr_cycle_read(o->cycle, &cyc, e)) return -1;
  const double end = pr_cycle_end_s(&cyc);
  pr_cycle_free(&cyc);
  size_t len = 0;
  int soak = 0;
  char *text = effects_text(o, &len, &soak, e);
  if (!text) return -1;
  pr_run with = {0}, base = {0};
  int rc = -1;
  FILE *f = NULL;
  char tmp[4200] = "";
  gsl_rng *rng = NULL;
  if (simulate(o, text, len, soak, end, &with, e) || simulate(o, NULL, 0, 0, end, &base, e))
    goto done;
  r->fuel_g = 1e3 * pr_trace_at(&with.tr, with.tr.m_fuel, end) -
              1e3 * pr_trace_at(&with.tr, with.tr.m_fuel, 0);
  r->fuel_base_g = 1e3 * pr_trace_at(&base.tr, base.tr.m_fuel, end) -
                   1e3 * pr_trace_at(&base.tr, base.tr.m_fuel, 0);
  r->effect_pct = 100 * (r->fuel_g - r->fuel_base_g) / r->fuel_base_g;
  rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (!rng) {
    bd_err_set(e, NULL, 0, "out of memory");
    goto done;
  }
  gsl_rng_set(rng, o->seed);
  snprintf(tmp, sizeof tmp, "%s.part-%ld", out, (long)getpid());
  f = fopen(tmp, "w");
  if (!f) {
    bd_err_set(e, out, 0, "cannot write: %s", strerror(errno));
    tmp[0] = '\0';
    goto done;
  }
  fprintf(f, "Time[s],Eng_FuelFlow_Direct_DI[ccps],Dyno_Spd[mph]%s\n",
          o->channels ? ",Eng_Spd[rpm],Gear" : "");
  const double g_per_cc = pr_fuel_density_kg_per_m3(o->fuel) * 1e-3;
  const double dt = o->dt_s > 0 ? o->dt_s : 1;
  double prev = 0;
  for (long i = 0;; i++) {
    const double t = (double)i * dt;
    if (t > end + 1e-9) break;
    double g = reading(&with.tr, t, o->lag_s, o->window_s);
    if (o->drift && t >= d0 && t <= d1) g *= 1 + df * (t - d0) / (d1 - d0);
    if (o->drift && t > d1) g *= 1 + df;
    if (g > 1e-9) {
      /* the noise of a flowing meter; zero flow reads zero (its offset is zeroed) */
      g += gsl_ran_gaussian(rng, 1) * o->noise_gps + gsl_ran_gaussian(rng, 1) * o->noise_rel * g;
      if (g < 0) g = 0;
    } else {
      g = 0;
    }
    double cc = g / g_per_cc;
    if (o->quantum_ccps > 0) cc = round(cc / o->quantum_ccps) * o->quantum_ccps;
    const double mph = pr_trace_at(&with.tr, with.tr.v, t) / PR_M_PER_S_PER_MPH;
    fprintf(f, "%.1f,%.6g,%.3f", t, cc, round(mph * 1000) / 1000);
    if (o->channels) { /* engine speed and the engaged gear as sampled */
      long a = 0, b = with.tr.n - 1;
      while (b - a > 1) {
        const long c = (a + b) / 2;
        if (with.tr.t[c] <= t) a = c;
        else b = c;
      }
      fprintf(f, ",%.1f,%.0f", pr_trace_at(&with.tr, with.tr.w_eng, t) * 30 / M_PI,
              with.tr.gear[a]);
    }
    fputc('\n', f);
    if (i > 0) r->meas_g += 0.5 * dt * (cc + prev) * g_per_cc;
    prev = cc;
    r->rows++;
  }
  if (fflush(f) != 0 || ferror(f) || fsync(fileno(f)) != 0) {
    bd_err_set(e, out, 0, "cannot write: %s", strerror(errno));
    goto done;
  }
  fclose(f);
  f = NULL;
  if (rename(tmp, out) != 0) {
    bd_err_set(e, out, 0, "cannot write: %s", strerror(errno));
    goto done;
  }
  tmp[0] = '\0';
  rc = 0;
done:
  if (f) fclose(f);
  if (tmp[0]) unlink(tmp);
  gsl_rng_free(rng);
  pr_run_free(&with);
  pr_run_free(&base);
  free(text);
  return rc;
}
