/* bd_sim.c: the simulation loop: fixed-step RK4 / Euler and GSL odeiv2 variable-step solvers. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "bd_model.h"

/* The fixed-step RK4 is written out here rather than taken from gsl_odeiv2_step_rk4: GSL's
 * rk4 stepper always estimates its error by step doubling (three steps' work per step), which
 * a fixed-step run does not need. The variable-step solvers are GSL's. */

/* The per-step passes run schedules (bd_compile.c): runs of packed records of one block type,
 * computed by one call of the type's *_n callback, and runs of plain entries, one callback
 * each (a block with several sort nodes once per node). The runs hold the entries of
 * run_major (etc.) in that order. */
static inline int pass(const bd_sched *s, bd_ctx *c) {
  for (int i = 0; i < s->nseg; i++) {
    const bd_seg *g = &s->seg[i];
    if (g->type) {
      g->type->output_n(g->ops, g->n, g->variant, g->y, c);
      continue;
    }
    for (int k = 0; k < g->n; k++) {
      c->need = g->need[k];
      g->blocks[k]->type->output(g->blocks[k], c);
    }
  }
  c->need = ~(uint64_t)0;
  return c->failed;
}

static inline int derivs(bd_model *m, bd_ctx *c) {
  const bd_sched *s = &m->sched_deriv;
  for (int i = 0; i < s->nseg; i++) {
    const bd_seg *g = &s->seg[i];
    if (g->type)
      g->type->derivatives_n(g->ops, g->n, g->variant, c);
    else
      for (int k = 0; k < g->n; k++) g->blocks[k]->type->derivatives(g->blocks[k], c);
  }
  return c->failed;
}

static inline void updates(bd_model *m, bd_ctx *c) {
  const bd_sched *s = &m->sched_update;
  for (int i = 0; i < s->nseg; i++) {
    const bd_seg *g = &s->seg[i];
    if (g->type)
      g->type->update_n(g->ops, g->n, g->variant, c);
    else
      for (int k = 0; k < g->n; k++) g->blocks[k]->type->update(g->blocks[k], c);
  }
}

/* the once-per-run outputs (BD_TYPE_CONST) */
static int pass_list(bd_block **list, int n, bd_ctx *c) {
  c->need = ~(uint64_t)0;
  for (int i = 0; i < n; i++) list[i]->type->output(list[i], c);
  return c->failed;
}

static int check_states(bd_model *m, bd_ctx *c) {
  for (int i = 0; i < m->nx; i++) {
    if (isfinite(m->x[i])) continue;
    /* find the owner */
    for (int k = 0; k < m->nrun_deriv; k++) {
      bd_block *b = m->run_deriv[k];
      if (m->x + i >= b->x && m->x + i < b->x + b->nx) {
        bd_fail(c, b, "state %d became %s", (int)(m->x + i - b->x) + 1,
                isnan(m->x[i]) ? "NaN" : "infinite");
        return -1;
      }
    }
    bd_err_set(c->err, NULL, 0, "a state became non-finite at t=%g s", c->t);
    c->failed = 1;
    return -1;
  }
  return 0;
}

/* one fixed step of RK4 or Euler from t; outputs at t are current (major pass) */
static int step_fixed(bd_model *m, bd_ctx *c, double t, int rk4) {
  const double h = m->h;
  const int nx = m->nx;
  double *x = m->x, *dx = m->dx;
  c->major = 0;
  if (derivs(m, c)) return -1;
  if (!rk4) {
    for (int i = 0; i < nx; i++) x[i] += h * dx[i];
    return 0;
  }
  double *x0 = m->x0, *k1 = m->k1, *k2 = m->k2, *k3 = m->k3;
  memcpy(x0, x, sizeof(double) * (size_t)nx);
  memcpy(k1, dx, sizeof(double) * (size_t)nx);
  for (int i = 0; i < nx; i++) x[i] = x0[i] + 0.5 * h * k1[i];
  c->t = t + 0.5 * h;
  if (pass(&m->sched_minor, c) || derivs(m, c)) return -1;
  memcpy(k2, dx, sizeof(double) * (size_t)nx);
  for (int i = 0; i < nx; i++) x[i] = x0[i] + 0.5 * h * k2[i];
  if (pass(&m->sched_minor, c) || derivs(m, c)) return -1;
  memcpy(k3, dx, sizeof(double) * (size_t)nx);
  for (int i = 0; i < nx; i++) x[i] = x0[i] + h * k3[i];
  c->t = t + h;
  if (pass(&m->sched_minor, c) || derivs(m, c)) return -1;
  const double h6 = h / 6.0;
  for (int i = 0; i < nx; i++) x[i] = x0[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + dx[i]);
  return 0;
}

/* GSL odeiv2 system callback */
typedef struct gsl_sys {
  bd_model *m;
  bd_ctx *c;
} gsl_sys;

static int gsl_func(double t, const double y[], double dydt[], void *params) {
  gsl_sys *s = params;
  bd_model *m = s->m;
  memcpy(m->x, y, sizeof(double) * (size_t)m->nx);
  s->c->t = t;
  s->c->major = 0;
  if (pass(&m->sched_minor, s->c) || derivs(m, s->c)) return GSL_EBADFUNC;
  memcpy(dydt, m->dx, sizeof(double) * (size_t)m->nx);
  return GSL_SUCCESS;
}

int bd_sim_run(bd_model *m, bd_err *e) {
  if (!m->ok) return bd_err_set(e, m->nl->root->file, 0, "the model did not compile");
  bd_ctx c = {0};
  c.need = ~(uint64_t)0;
  c.err = e;
  c.h = m->h;
  c.t = m->t0;
  c.major = 1;
  memset(m->x, 0, sizeof(double) * (size_t)(m->nx ? m->nx : 1));
  memset(m->xd, 0, sizeof(double) * (size_t)(m->nxd ? m->nxd : 1));
  memset(m->sig, 0, sizeof(double) * (size_t)(m->nsig ? m->nsig : 1));
  for (int i = 0; i < m->nrun_init; i++) {
    m->run_init[i]->type->init(m->run_init[i], &c);
    if (c.failed) return -1;
  }
  if (pass_list(m->run_const, m->nrun_const, &c)) return -1;

  bd_logw *lw = NULL;
  if (m->nlogs > 0 && m->output) {
    lw = bd_log_open(m, e);
    if (!lw) return -1;
  }
  int variable = m->solver == BD_SOLVER_RKF45 || m->solver == BD_SOLVER_RKCK ||
                 m->solver == BD_SOLVER_RK8PD;
  gsl_odeiv2_driver *drv = NULL;
  gsl_sys sys = {m, &c};
  gsl_odeiv2_system gs = {gsl_func, NULL, (size_t)m->nx, &sys};
  double *gy = NULL;
  if (variable && m->nx > 0) {
    const gsl_odeiv2_step_type *st = m->solver == BD_SOLVER_RKF45  ? gsl_odeiv2_step_rkf45
                                     : m->solver == BD_SOLVER_RKCK ? gsl_odeiv2_step_rkck
                                                                   : gsl_odeiv2_step_rk8pd;
    drv = gsl_odeiv2_driver_alloc_y_new(&gs, st, m->h * 0.1, m->atol, m->rtol);
    gy = malloc(sizeof(double) * (size_t)m->nx);
    if (!drv || !gy) {
      bd_err_set(e, NULL, 0, "out of memory");
      goto fail;
    }
    if (m->max_step > 0) gsl_odeiv2_driver_set_hmax(drv, m->max_step);
    gsl_odeiv2_driver_set_nmax(drv, 10000000);
  }
  gsl_set_error_handler_off();

  const int rk4 = m->solver == BD_SOLVER_RK4;
  const long N = m->nsteps, dec = m->decimation;
  long k = 0;
  long rows = 0;
  for (k = 0;; k++) {
    const double t = m->t0 + (double)k * m->h;
    c.t = t;
    c.k = k;
    c.major = 1;
    if (variable) memcpy(m->xd_prev, m->xd, sizeof(double) * (size_t)m->nxd);
    if (pass(&m->sched_major, &c)) goto fail;
    if (lw && k % dec == 0) {
      if (bd_log_row(lw, t, e)) goto fail;
      rows++;
    }
    if (m->observer && m->observer(m->observer_ctx, t, k)) c.stop = 1;
    if (k >= N || c.stop) break;
    c.changed = 0;
    updates(m, &c);
    if (c.failed) goto fail;
    if (m->nx == 0) continue;
    if (c.changed) { /* a reset or mode change: derivatives must see the new outputs; a major
                        pass, so blocks downstream may latch their modes on them */
      c.major = 1;
      if (pass(&m->sched_minor, &c)) goto fail;
    }
    if (!variable) {
      if (step_fixed(m, &c, t, rk4)) goto fail;
    } else {
      double tt = t, t1 = m->t0 + (double)(k + 1) * m->h;
      memcpy(gy, m->x, sizeof(double) * (size_t)m->nx);
      /* GSL keeps the derivative from the end of the last interval, computed with the old
       * modes and discrete outputs: restart when any changed */
      if (c.changed || memcmp(m->xd_prev, m->xd, sizeof(double) * (size_t)m->nxd))
        gsl_odeiv2_driver_reset(drv);
      int st = gsl_odeiv2_driver_apply(drv, &tt, t1, gy);
      if (c.failed) goto fail;
      if (st != GSL_SUCCESS) {
        bd_err_set(e, m->nl->root->file, m->nl->root->solver.line,
                   "variable-step solver failed at t=%g s: %s (try a smaller rtol/atol or a "
                   "fixed-step solver)",
                   tt, gsl_strerror(st));
        goto fail;
      }
      memcpy(m->x, gy, sizeof(double) * (size_t)m->nx);
    }
    if (check_states(m, &c)) goto fail;
  }
  m->stats.steps = k + 1;
  m->stats.rows = rows;
  c.major = 1;
  for (int i = 0; i < m->nblocks; i++)
    if (m->blocks[i].type->terminate) m->blocks[i].type->terminate(&m->blocks[i], &c);
  if (drv) gsl_odeiv2_driver_free(drv);
  free(gy);
  if (c.failed) {
    bd_log_close(lw, 0, NULL);
    return -1;
  }
  return lw ? bd_log_close(lw, 1, e) : 0;
fail:
  if (!e->set) bd_err_set(e, m->nl->root->file, 0, "simulation failed at t=%g s", c.t);
  if (drv) gsl_odeiv2_driver_free(drv);
  free(gy);
  bd_log_close(lw, 0, NULL);
  return -1;
}
