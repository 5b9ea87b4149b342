/* pr_diag.c: `alphasim diagnose` from start to end: the tests, the model before, the loop, the
 * model after on the calibration and validation tests, and the diagnosed diagram. */
#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "pr_diag_int.h"
#include "pr_edit.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int find_vehicle(pr_diag *D, bd_err *e) {
  return pr_effect_vehicle(D->o.vehicle, NULL, 0, D->vehicle_inst, sizeof D->vehicle_inst, e);
}

pr_diag *pr_diag_run(const pr_diag_opts *o, pr_diag_result *r, bd_err *e) {
  assert(o && o->vehicle && o->registry && r);
  const double t0 = now_s();
  memset(r, 0, sizeof *r);
  if (o->nfiles < 1) {
    bd_err_set(e, "command line", 0, "no measured test to diagnose");
    return NULL;
  }
  pr_diag *D = calloc(1, sizeof *D);
  if (!D) {
    bd_err_set(e, NULL, 0, "out of memory");
    return NULL;
  }
  D->o = *o;
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  D->jobs = o->jobs > 0 ? o->jobs : ncpu > 4 ? 4 : ncpu > 0 ? (int)ncpu : 1;
  if (D->jobs > 16) D->jobs = 16;
  if (find_vehicle(D, e) || dg_files_read(D, e)) goto fail;
  dg_classify(D);
  if (dg_segments(D, e)) goto fail;
  for (int k = 0; k < D->nf && r->nfiles < PR_DIAG_MAX_FILES; k++)
    if (!D->f[k].validation) {
      const dg_file *f = &D->f[k];
      snprintf(r->file[r->nfiles], sizeof r->file[0], "%s", f->name);
      for (int s = 0; s < f->m.nspike; s++) {
        size_t l = strlen(r->spikes);
        snprintf(r->spikes + l, sizeof r->spikes - l, "%s%s t=%.0f s %.2f g/s", l ? ";" : "",
                 f->name, f->m.spike[s].t_s, 1e3 * f->m.spike[s].fuel_kg_s);
        r->nspike++;
      }
      r->nfiles++;
    }
  if (o->verbose) fprintf(stderr, "diagnose: simulating the model on the measured traces\n");
  const int niter = DG_ILC_ITER;
  if (dg_simulate(D, 0, NULL, 0, 0, niter, 1, e)) goto fail;
  for (int k = 0, q = 0; k < D->nf; k++)
    if (!D->f[k].validation) {
      r->lag_s[q] = D->f[k].lag_s;
      r->window_s[q++] = D->f[k].win_s;
    }
  dg_state(D, 0, 0, &r->before);
  /* the loop leaves the calibration tests' after samples simulated with what it added */
  if (dg_loop(D, r, e)) goto fail;
  dg_state(D, 0, 1, &r->after);
  if (o->nvalidate) {
    r->nval = o->nvalidate;
    if (dg_simulate(D, 1, NULL, 0, 0, niter, 1, e)) goto fail;
    if (D->nadded && (dg_traces_reset(D, 1, e) ||
                      dg_simulate(D, 1, D->added, D->nadded, 1, niter, 0, e)))
      goto fail;
    if (!D->nadded) dg_after_is_before(D, 1);
    dg_state(D, 1, 0, &r->val_before);
    dg_state(D, 1, 1, &r->val_after);
  }
  r->sims = D->sims;
  r->wall_s = now_s() - t0;
  return D;
fail:
  pr_diag_free(D);
  return NULL;
}

void pr_diag_free(pr_diag *D) {
  if (!D) return;
  dg_files_free(D);
  free(D);
}

/* text made fit for an XML comment (no "--", no trailing '-'): file names are the user's */
static void comment_safe(char *s) {
  for (char *p = s; *p; p++)
    if (p[0] == '-' && (p[1] == '-' || p[1] == '\0')) *p = '_';
}

int pr_diag_write(pr_diag *D, const char *path, bd_err *e) {
  pr_edit *ed = pr_edit_open(D->o.vehicle, e);
  if (!ed) return -1;
  int rc = -1;
  char line[512];
  size_t l = 0;
  line[0] = '\0';
  for (int k = 0; k < D->nf; k++)
    if (!D->f[k].validation)
      l += (size_t)snprintf(line + l, l < sizeof line ? sizeof line - l : 0, "%s%s",
                            l ? ", " : "", D->f[k].name);
  char head[700];
  snprintf(head, sizeof head, "effects added by alphasim diagnose from %s: %d effect%s "
           "(doc/effects.md, doc/diagnose.md)", line, D->nadded, D->nadded == 1 ? "" : "s");
  comment_safe(head);
  if (pr_edit_comment(ed, head, e)) goto done;
  int cold = 0;
  for (int i = 0; i < D->nadded; i++) cold |= D->added[i].fx->soak;
  if (cold && pr_edit_param(ed, "soak", "43200", "s", "engine-off time before the run: "
                            "alphasim test and diagnose set it for each run (cold_start)", e))
    goto done;
  for (int i = 0; i < D->nadded; i++) {
    const dg_inst *in = &D->added[i];
    char c[600];
    snprintf(c, sizeof c, "%s: %s; %s", in->fx->name, in->fx->mechanism, in->note);
    /* the same insertion the loop simulated, after its comment */
    if (pr_edit_comment(ed, c, e) || dg_insert(D, ed, in, e)) goto done;
  }
  rc = pr_edit_write(ed, path, e);
done:
  pr_edit_free(ed);
  return rc;
}
