/* pr_diag_stat.c: where the residual sits: phases, driving modes, speed bands, fuel cut, the
 * FTP-75 composite, for the model before and after the loop. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pr_diag_int.h"

/* Mode and speed band of every analysis sample, from the measured speed. */
void dg_classify(pr_diag *D) {
  for (int k = 0; k < D->nf; k++) {
    dg_file *f = &D->f[k];
    const pr_meas *m = &f->m;
    for (long a = 0; a < f->na; a++) {
      const long i = f->ai[a];
      const long i0 = i > 0 ? i - 1 : i, i1 = i + 1 < m->n ? i + 1 : i;
      const double acc = i1 > i0 ? (m->v[i1] - m->v[i0]) / (m->t[i1] - m->t[i0]) : 0;
      const double v = m->v[i];
      f->mode[a] = v < DG_STOP_MPS ? 0 : acc > DG_ACCEL_MPS2 ? 2 : acc < -DG_ACCEL_MPS2 ? 3 : 1;
      const double mph = v / PR_M_PER_S_PER_MPH;
      f->band[a] = v < DG_STOP_MPS ? 0 : mph < 20 ? 1 : mph < 40 ? 2 : mph < 60 ? 3 : 4;
    }
  }
}

int dg_segments(pr_diag *D, bd_err *e) {
  free(D->seg);
  free(D->dtv);
  free(D->mseg);
  free(D->tmpS);
  D->seg = malloc(sizeof(long) * (size_t)(D->N ? D->N : 1));
  D->dtv = malloc(sizeof(double) * (size_t)(D->N ? D->N : 1));
  D->mseg = malloc(sizeof(double) * (size_t)(D->N ? D->N : 1));
  D->tmpS = malloc(sizeof(double) * (size_t)(D->N ? D->N : 1));
  if (!D->seg || !D->dtv || !D->mseg || !D->tmpS) return bd_err_set(e, NULL, 0, "out of memory");
  long S = 0;
  for (int k = 0; k < D->nf; k++) {
    const dg_file *f = &D->f[k];
    if (f->validation) continue;
    long start = -1, len = 0;
    int mode = -1;
    for (long a = 0; a < f->na; a++) {
      const long g = f->off + a;
      const long i = f->ai[a];
      D->dtv[g] = i > 0 ? f->m.t[i] - f->m.t[i - 1] : f->m.dt_s;
      if (!(D->dtv[g] > 0) || D->dtv[g] > PR_MEAS_MAX_DT_S) D->dtv[g] = f->m.dt_s;
      /* an isolated spike (pr_meas) stays in every reported figure but carries no weight in
       * the fit: one sample of a meter glitch would otherwise outweigh minutes of driving */
      for (int q = 0; q < f->m.nspike; q++)
        if (f->m.spike[q].i == i) D->dtv[g] = 0;
      /* a new segment at a new run, a change of mode (once the segment has its minimum), or
       * at the maximum length */
      const int new_run = a == 0 || f->arun[a] != f->arun[a - 1] || f->ai[a] != f->ai[a - 1] + 1;
      if (new_run || len >= DG_SEG_MAX_N || (f->mode[a] != mode && len >= DG_SEG_MIN_N)) {
        start = S++;
        len = 0;
        mode = f->mode[a];
      }
      D->seg[g] = start;
      len++;
    }
  }
  D->Sseg = S;
  /* then one entry per phase of the calibration tests: its total */
  free(D->pidx);
  D->pidx = malloc(sizeof(long) * (size_t)(D->N ? D->N : 1));
  long P = 0;
  for (int k = 0; k < D->nf; k++)
    if (!D->f[k].validation) P += D->f[k].m.nphase;
  free(D->pw);
  D->pw = malloc(sizeof(double) * (size_t)(S + P + 1));
  double *tmp = realloc(D->mseg, sizeof(double) * (size_t)(S + P + 1));
  double *tmp2 = realloc(D->tmpS, sizeof(double) * (size_t)(S + P + 1));
  if (tmp) D->mseg = tmp;
  if (tmp2) D->tmpS = tmp2;
  if (!D->pidx || !D->pw || !tmp || !tmp2) return bd_err_set(e, NULL, 0, "out of memory");
  for (long q = 0; q < S + P; q++) D->pw[q] = 1;
  long base = S;
  for (int k = 0; k < D->nf; k++) {
    const dg_file *f = &D->f[k];
    if (f->validation) continue;
    for (long a = 0; a < f->na; a++) D->pidx[f->off + a] = base + f->phase[a];
    for (int p = 0; p < f->m.nphase; p++) { /* segments in the phase */
      long nseg = 0, last = -1;
      for (long a = 0; a < f->na; a++)
        if (f->phase[a] == p && D->seg[f->off + a] != last) {
          last = D->seg[f->off + a];
          nseg++;
        }
      D->pw[base + p] = nseg ? DG_PHASE_W / sqrt((double)nseg) : 0;
    }
    base += f->m.nphase;
  }
  D->S = S + P;
  dg_agg(D, D->meas, D->mseg);
  return 0;
}

void dg_agg(const pr_diag *D, const double *x, double *out) {
  for (long s = 0; s < D->S; s++) out[s] = 0;
  for (long i = 0; i < D->N; i++) {
    const double v = x[i] * D->dtv[i];
    out[D->seg[i]] += v;
    out[D->pidx[i]] += v;
  }
  for (long s = D->Sseg; s < D->S; s++) out[s] *= D->pw[s];
}

/* Trapezoid integral of y (g/s) over the samples of file f with t in [t0, t1]. */
static double trapz(const dg_file *f, const double *y, int scale_meas, double t0, double t1) {
  const pr_meas *m = &f->m;
  double s = 0;
  for (long i = 0; i + 1 < m->n; i++) {
    if (m->t[i] < t0 - 1e-9 || m->t[i + 1] > t1 + 1e-9) continue;
    const double a = scale_meas ? 1e3 * m->fuel[i] : y[i];
    const double b = scale_meas ? 1e3 * m->fuel[i + 1] : y[i + 1];
    if (isnan(a) || isnan(b)) continue;
    s += 0.5 * (m->t[i + 1] - m->t[i]) * (a + b);
  }
  return s;
}

static void err_finish(pr_diag_err *e) {
  e->error_pct = e->meas_g > 0 ? 100 * (e->sim_g - e->meas_g) / e->meas_g : NAN;
  e->rmse_gps = e->n ? sqrt(e->ss / (double)e->n) : NAN;
}

void dg_state(const pr_diag *D, int validation, int after, pr_diag_state *s) {
  memset(s, 0, sizeof *s);
  double wss = 0, gin = 0;
  long wn = 0, gn = 0;
  for (int k = 0; k < D->nf; k++) {
    const dg_file *f = &D->f[k];
    if (f->validation != validation) continue;
    const double *y = after ? f->after : f->before;
    const pr_meas *m = &f->m;
    const double dt = m->dt_s > 0 ? m->dt_s : 1;
    int b1 = -1, b2 = -1, b3 = -1;
    for (int p = 0; p < m->nphase; p++) {
      pr_diag_phase *ph = &s->phase[s->nphase];
      snprintf(ph->file, sizeof ph->file, "%s", f->name);
      snprintf(ph->name, sizeof ph->name, "%s", m->phase[p].name);
      ph->err.meas_g = trapz(f, NULL, 1, m->phase[p].t0, m->phase[p].t1);
      ph->err.sim_g = trapz(f, y, 0, m->phase[p].t0, m->phase[p].t1);
      ph->err.dist_mi = pr_meas_distance_m(m, m->phase[p].t0, m->phase[p].t1) / PR_M_PER_MI;
      for (long a = 0; a < f->na; a++)
        if (f->phase[a] == p) {
          const double r = 1e3 * m->fuel[f->ai[a]] - y[f->ai[a]];
          ph->err.ss += r * r;
          ph->err.n++;
        }
      err_finish(&ph->err);
      s->total.meas_g += ph->err.meas_g;
      s->total.sim_g += ph->err.sim_g;
      s->total.dist_mi += ph->err.dist_mi;
      s->total.ss += ph->err.ss;
      s->total.n += ph->err.n;
      if (!strcmp(ph->name, "bag1")) b1 = s->nphase;
      if (!strcmp(ph->name, "bag2")) b2 = s->nphase;
      if (!strcmp(ph->name, "bag3")) b3 = s->nphase;
      s->nphase++;
    }
    for (long a = 0; a < f->na; a++) {
      const long i = f->ai[a];
      const double mg = 1e3 * m->fuel[i], sg = y[i], r = mg - sg;
      pr_diag_cell *c[2] = {&s->mode[f->mode[a]], &s->band[f->band[a]]};
      for (int q = 0; q < 2; q++) {
        c[q]->time_s += dt;
        c[q]->meas_g += mg * dt;
        c[q]->sim_g += sg * dt;
        c[q]->ss += r * r;
        c[q]->n++;
      }
      if (m->v[i] >= 2 * PR_M_PER_S_PER_MPH) {
        if (mg < 1e3 * DG_CUT_KGPS) s->cut_meas_s += dt;
        if (sg < 1e3 * DG_CUT_KGPS) s->cut_sim_s += dt;
      }
      const double *w = after ? f->wa : f->wb, *g = after ? f->ga : f->gb;
      if (w && !isnan(w[i])) {
        const double d = (w[i] - m->w_eng[i]) * 30 / M_PI;
        wss += d * d;
        wn++;
      }
      /* the gear while moving in a gear (0: neutral or mid-shift on either side) */
      if (g && !isnan(g[i]) && m->v[i] >= 2 * PR_M_PER_S_PER_MPH && m->gear[i] >= 0.5 &&
          g[i] >= 0.5) {
        gin += lround(g[i]) == lround(m->gear[i]);
        gn++;
      }
    }
    if (b1 >= 0 && b2 >= 0 && b3 >= 0 && !s->has_ftp) {
      /* 40 CFR 1066.605: 0.43 (b1 + b2)/(d1 + d2) + 0.57 (b3 + b2)/(d3 + d2) */
      const pr_diag_err *e1 = &s->phase[b1].err, *e2 = &s->phase[b2].err, *e3 = &s->phase[b3].err;
      const double dc = e1->dist_mi + e2->dist_mi, dh = e3->dist_mi + e2->dist_mi;
      s->has_ftp = 1;
      s->ftp_meas_gpm = PR_FTP_W_COLD * (e1->meas_g + e2->meas_g) / dc +
                        PR_FTP_W_HOT * (e3->meas_g + e2->meas_g) / dh;
      s->ftp_sim_gpm = PR_FTP_W_COLD * (e1->sim_g + e2->sim_g) / dc +
                       PR_FTP_W_HOT * (e3->sim_g + e2->sim_g) / dh;
      s->ftp_error_pct = 100 * (s->ftp_sim_gpm - s->ftp_meas_gpm) / s->ftp_meas_gpm;
    }
  }
  err_finish(&s->total);
  s->w_rmse_rpm = wn ? sqrt(wss / (double)wn) : NAN;
  s->gear_pct = gn ? 100 * gin / (double)gn : NAN;
}
