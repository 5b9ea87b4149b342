/* fl_roadload.c: roadload packages: mass reduction, aero (Eq. 8), rolling resistance (Eq. 9). */
#include <assert.h>
#include <math.h>
#include <stddef.h>

#include "fl.h"

double fl_eq8_c(double c_orig, double imp_aero) { return c_orig * (1 - imp_aero); }

double fl_eq9_a(double a_orig, double m_orig, double m_new, double imp_crr, double g) {
  return a_orig - FL_CRR_BASE * g * (m_orig - (1 - imp_crr) * m_new);
}

static int fraction_ok(double x) { return isfinite(x) && x >= 0 && x < 1; }

int fl_roadload_apply(const fl_roadload *base, const fl_package *p, fl_roadload *out,
                      bd_err *e) {
  assert(base && p && out);
  if (!fraction_ok(p->mr) || !fraction_ok(p->ar) || !fraction_ok(p->rr))
    return bd_err_set(e, NULL, 0,
                      "roadload package: MR %g, AR %g, RR %g: each must be a fraction in [0, 1)",
                      p->mr, p->ar, p->rr);
  assert(base->m_static > 0 && base->etw > 0 && base->m_dyn > 0);
  fl_roadload b = *base;
  double k = 1 - p->mr;
  out->m_static = b.m_static * k;
  out->etw = b.etw * k;
  out->m_dyn = b.m_dyn * k;
  out->C = fl_eq8_c(b.C, p->ar);
  out->A = fl_eq9_a(b.A, b.m_static, out->m_static, p->rr, FL_G0);
  out->B = b.B;
  return 0;
}
