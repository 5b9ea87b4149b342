/* test_effect_table.c: the effect library of diagnose (src/proc/pr_effect.c) agrees with the
 * effect blocks and the vehicle's attach ports: every block, port and parameter it names
 * exists, every calibrated parameter has bounds, every probe lies within them. */
#include "bd_netlist.h"
#include "blocks.h"
#include "pr_effect.h"
#include "testlib.h"

static int has_port(const bd_port_desc *p, int n, const char *name) {
  for (int i = 0; i < n; i++)
    if (!strcmp(p[i].name, name)) return 1;
  return 0;
}

static int has_nl_port(const bd_nl_port *p, int n, const char *name) {
  for (int i = 0; i < n; i++)
    if (!strcmp(p[i].name, name)) return 1;
  return 0;
}

int main(void) {
  const char *top = getenv("top_srcdir");
  char path[4096];
  snprintf(path, sizeof path, "%s/diagrams/subsystems/vehicle_conventional_at.xml", top ? top : ".");
  bd_err e = {0};
  bd_nl_set *nl = bd_nl_load(path, &e);
  CHECK(nl != NULL);
  if (!nl) {
    fprintf(stderr, "%s\n", e.msg);
    return 1;
  }
  const bd_nl_diagram *veh = nl->root;
  CHECK(pr_neffects == 13);
  static const char *const names[] = {"cold_start", "transient_fuel", "dfco_refuel",
                                      "upshift_fuel", "accessory_load", "mass_offset",
                                      "road_grade", "spin_loss", "tc_slip", "tire_slip",
                                      "neutral_idle", "shift_speed", "dfco_window"};
  for (int x = 0; x < pr_neffects; x++) {
    const pr_effect *fx = &pr_effects[x];
    CHECK(!strcmp(fx->name, names[x])); /* the names, in its order */
    CHECK(pr_effect_find(fx->name) == fx);
    const bd_type *t = bd_registry_find(bk_registry, fx->name);
    CHECK(t != NULL);
    if (!t) continue;
    CHECK(!strcmp(t->category, "effect"));
    for (int i = 0; i < fx->nin; i++) {
      CHECK(has_port(t->in, t->n_in, fx->in[i].port));
      CHECK(has_nl_port(veh->outports, veh->noutports, fx->in[i].from));
    }
    CHECK(fx->nout >= 1);
    for (int i = 0; i < fx->nout; i++) {
      CHECK(has_port(t->out, t->n_out, fx->out[i].port));
      CHECK(has_nl_port(veh->inports, veh->ninports, fx->out[i].to));
    }
    double lo[PR_FX_MAXP], hi[PR_FX_MAXP];
    for (int p = 0; p < fx->nparam; p++) {
      bd_err pe = {0};
      CHECK(pr_effect_bounds(bk_registry, fx, p, &lo[p], &hi[p], &pe) == 0);
      CHECK(lo[p] < hi[p]);
      CHECK(fx->param[p].scale > 0 && fx->param[p].step > 0);
    }
    CHECK(fx->nvar >= 1);
    for (int q = 0; q < fx->nvar; q++) {
      const pr_fx_var *v = &fx->var[q];
      CHECK(v->amp >= 0 && v->amp < fx->nparam && (v->cal >> v->amp & 1u));
      CHECK(v->v[v->amp] != 0);
      for (int p = 0; p < fx->nparam; p++) CHECK(v->v[p] >= lo[p] && v->v[p] <= hi[p]);
      if (fx->kind == PR_FX_FUEL) { /* the shapes the fuel calibration searches */
        CHECK(v->shape >= 0 && v->shape < fx->nparam && (v->cal >> v->shape & 1u));
        CHECK(v->amp2 < 0 || (v->shape2 >= 0 && (v->cal >> v->amp2 & 1u)));
      }
    }
  }
  CHECK(pr_effect_find("nosuch") == NULL);
  /* the diagnose-only bound of cold_start's tau is within the block's range */
  const pr_effect *cs = pr_effect_find("cold_start");
  double l, h;
  bd_err ce = {0};
  CHECK(pr_effect_bounds(bk_registry, cs, 1, &l, &h, &ce) == 0);
  CHECK_NEAR(l, 20, 1e-12);
  CHECK_NEAR(h, 900, 1e-12);
  bd_nl_free(nl);
  return tl_done("test_effect_table");
}
