/* pr_effect.c: the effect library of `alphasim diagnose` (doc/effects.md): wiring, calibrated
 * parameters and probe variants of the effect blocks in blocks/effects/. */
#include "pr_effect.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bd_netlist.h"
#include "pr_edit.h"

#define RPM (M_PI / 30.0)
#define B(p) (1u << (p))

/* Probe magnitudes are typical values of each mechanism (doc/effects.md gives their sources);
 * they only need to move fuel clearly above the rounding of a run, the fit then scales them. */
const pr_effect pr_effects[] = {
    {"cold_start", PR_FX_FUEL,
     "warm-up penalty after a cold start: friction of cold oil, catalyst heating, decaying with "
     "running time or engine work",
     2, {{"running", "running"}, {"E", "E_brake"}}, 1, {{"fuel_adj", "fuel_adj"}}, 1,
     /* tau and E_warm: at most what warms an engine within a test (doc/effects.md: the
        paper's Table 6 bag ratios give about 350 s), and tau at most half the test, so the
        warm-up cannot pose as a constant multiplier over a short test */
     5, {{"gain", "", 1, 0.02}, {"tau", "s", 1, 10, 20, 900, 1}, {"gain_cat", "", 1, 0.1},
         {"tau_cat", "s", 1, 2}, {"E_warm", "MJ", 1e6, 0.3e6, 2e5, 15e6, 2}},
     5, {{"time, tau 60 s", {0.3, 60, 0, 20, 5e6}, 0, B(0) | B(1), NULL, 1, -1, -1},
         {"time, tau 250 s", {0.3, 250, 0, 20, 5e6}, 0, B(0) | B(1), NULL, 1, -1, -1},
         {"time, tau 800 s", {0.3, 800, 0, 20, 5e6}, 0, B(0) | B(1), NULL, 1, -1, -1},
         {"energy, E_warm 3 MJ", {0.3, 250, 0, 20, 3e6}, 0, B(0) | B(4), "basis=energy", 4, -1,
          -1},
         {"catalyst heating and warm-up", {0.15, 250, 2, 20, 5e6}, 0,
          B(0) | B(1) | B(2) | B(3), NULL, 1, 2, 3}}},
    {"transient_fuel", PR_FX_FUEL, "enrichment while the engine power rises",
     2, {{"w", "w_engine"}, {"T", "T_engine"}}, 1, {{"fuel_adj", "fuel_adj"}}, 0,
     2, {{"k", "s", 1, 0.05}, {"tau", "s", 1, 0.05}},
     2, {{"tau 0.3 s", {0.5, 0.3}, 0, B(0) | B(1), NULL, 1, -1, -1},
         {"tau 1.5 s", {0.5, 1.5}, 0, B(0) | B(1), NULL, 1, -1, -1}}},
    {"dfco_refuel", PR_FX_FUEL, "extra fuel when fuelling resumes after a long fuel cut",
     1, {{"dfco", "dfco"}}, 1, {{"fuel_adj", "fuel_adj"}}, 0,
     3, {{"gain", "", 1, 0.05}, {"t_decay", "s", 1, 0.2}, {"t_min", "s", 1, 0.5}},
     2, {{"decay 1 s", {0.5, 1, 1}, 0, B(0) | B(1), NULL, 1, -1, -1},
         {"decay 4 s", {0.5, 4, 1}, 0, B(0) | B(1), NULL, 1, -1, -1}}},
    {"upshift_fuel", PR_FX_FUEL, "spark-retard fuel penalty at upshifts",
     1, {{"gear", "gear"}}, 1, {{"fuel_adj", "fuel_adj"}}, 0,
     2, {{"gain", "", 1, 0.03}, {"duration", "s", 1, 0.1}},
     2, {{"0.5 s", {0.3, 0.5}, 0, B(0) | B(1), NULL, 1, -1, -1},
         {"1.5 s", {0.3, 1.5}, 0, B(0) | B(1), NULL, 1, -1, -1}}},
    {"accessory_load", PR_FX_LOAD, "an accessory load on the crankshaft while the engine runs",
     2, {{"w", "w_engine"}, {"running", "running"}}, 1, {{"T", "T_load"}}, 0,
     1, {{"P", "W", 1, 20}},
     1, {{"300 W", {300}, 0, B(0), NULL, -1, -1, -1}}},
    {"mass_offset", PR_FX_LOAD, "a test mass (dynamometer inertia) unlike the model's",
     0, {{0}}, 1, {{"m", "m_extra"}}, 0,
     1, {{"dm", "kg", 1, 10}},
     1, {{"150 kg", {150}, 0, B(0), NULL, -1, -1, -1}}},
    {"road_grade", PR_FX_LOAD, "a constant extra road force (a grade, or a road-load A offset)",
     0, {{0}}, 1, {{"grade", "grade"}}, 0,
     /* step 0.02 %: about 0.3-0.5 % of the fuel of the EPA cycles on the Camry (a 0.1 % grade
        moves the HWFET's by 2.6 %, the UDDS's by 1.5 %) */
     1, {{"grade", "%", 0.01, 0.0002}},
     1, {{"0.5 %", {0.005}, 0, B(0), NULL, -1, -1, -1}}},
    {"spin_loss", PR_FX_LOAD, "extra drag in the transmission, growing with its input speed",
     1, {{"w", "w_turbine"}}, 1, {{"T", "T_drag"}}, 0,
     1, {{"T_ref", "N*m", 1, 0.2}},
     1, {{"2 N*m at 1000 rpm", {2}, 0, B(0), NULL, -1, -1, -1}}},
    {"tc_slip", PR_FX_LOAD, "the converter's lockup clutch slips while locked",
     0, {{0}}, 1, {{"slip", "tc_slip"}}, 0,
     1, {{"slip", "rpm", RPM, 5 * RPM}},
     1, {{"40 rpm", {40 * RPM}, 0, B(0), NULL, -1, -1, -1}}},
    {"tire_slip", PR_FX_LOAD, "more tire (or roll) slip than the model's force-slip curve",
     0, {{0}}, 1, {{"gain", "slip_gain"}}, 0,
     1, {{"gain", "", 1, 0.1}},
     /* two probes: the fuel grows faster than the gain (the equivalent mass has (1 + slip)^2
        in it, the engine turns faster through the whole acceleration), so one probe's linear
        fit undersells a large slip */
     2, {{"slip x 2", {1}, 0, B(0), NULL, -1, -1, -1},
         {"slip x 5", {4}, 0, B(0), NULL, -1, -1, -1}}},
    {"neutral_idle", PR_FX_LOAD, "the converter is decoupled (neutral) at stops",
     2, {{"v", "v"}, {"brake", "brake"}}, 1, {{"open", "tc_open"}}, 0,
     2, {{"fraction", "", 1, 0.05}, {"delay", "s", 1, 0.3}},
     1, {{"80 % after 1 s", {0.8, 1}, 0, B(0) | B(1), NULL, -1, -1, -1}}},
    {"shift_speed", PR_FX_LOAD, "shift points at other engine speeds than the model's",
     0, {{0}}, 1, {{"dw", "shift_dw"}}, 0,
     1, {{"dw", "rpm", RPM, 25 * RPM}},
     2, {{"+150 rpm", {150 * RPM}, 0, B(0), NULL, -1, -1, -1},
         {"-150 rpm", {-150 * RPM}, 0, B(0), NULL, -1, -1, -1}}},
    {"dfco_window", PR_FX_LOAD, "fuel-cut enable speed and delay unlike the model's",
     0, {{0}}, 2, {{"dw", "dfco_dw"}, {"dt", "dfco_dt"}}, 0,
     2, {{"dw", "rpm", RPM, 50 * RPM}, {"dt", "s", 1, 0.3}},
     4, {{"enable speed -250 rpm", {-250 * RPM, 0}, 0, B(0) | B(1), NULL, -1, -1, -1},
         {"enable speed +250 rpm", {250 * RPM, 0}, 0, B(0) | B(1), NULL, -1, -1, -1},
         {"delay -1.5 s", {0, -1.5}, 1, B(0) | B(1), NULL, -1, -1, -1},
         {"delay +2 s", {0, 2}, 1, B(0) | B(1), NULL, -1, -1, -1}}},
};
const int pr_neffects = (int)(sizeof pr_effects / sizeof pr_effects[0]);

const pr_effect *pr_effect_find(const char *name) {
  for (int i = 0; i < pr_neffects; i++)
    if (!strcmp(pr_effects[i].name, name)) return &pr_effects[i];
  return NULL;
}

int pr_effect_bounds(const bd_type *const *reg, const pr_effect *fx, int p, double *lo,
                     double *hi, bd_err *e) {
  const bd_type *t = bd_registry_find(reg, fx->name);
  if (!t) return bd_err_set(e, NULL, 0, "effect '%s': no block type of that name", fx->name);
  for (int i = 0; i < t->n_params; i++)
    if (!strcmp(t->params[i].name, fx->param[p].name)) {
      if (!bd_param_has_range(&t->params[i]))
        return bd_err_set(e, NULL, 0, "effect '%s': parameter '%s' has no range", fx->name,
                          fx->param[p].name);
      *lo = t->params[i].min;
      *hi = t->params[i].max;
      const pr_fx_param *q = &fx->param[p];
      if (q->lo < q->hi) { /* diagnose's own, within the block's */
        *lo = q->lo > *lo ? q->lo : *lo;
        *hi = q->hi < *hi ? q->hi : *hi;
      }
      return 0;
    }
  return bd_err_set(e, NULL, 0, "effect '%s': block has no parameter '%s'", fx->name,
                    fx->param[p].name);
}

int pr_effect_vehicle(const char *path, const char *text, size_t len, char *buf, size_t n,
                      bd_err *e) {
  bd_nl_set *nl = bd_nl_load_text(path, text, len, e);
  if (!nl) return -1;
  int found = 0;
  for (int i = 0; i < nl->root->ninsts && !found; i++) {
    const bd_nl_inst *in = &nl->root->insts[i];
    if (in->kind != BD_NL_SUBSYSTEM || !in->def) continue;
    for (int p = 0; p < in->def->ninports && !found; p++)
      if (!strcmp(in->def->inports[p].name, "fuel_adj")) {
        snprintf(buf, n, "%s", in->name);
        found = 1;
      }
  }
  bd_nl_free(nl);
  if (!found)
    return bd_err_set(e, path, 0, "no subsystem at the diagram's root offers the ports effects "
                      "attach to (fuel_adj, T_load, F_road, ...): effects need a vehicle built "
                      "on diagrams/subsystems/vehicle_conventional_at.xml or one with the same "
                      "ports (doc/effects.md)");
  return 0;
}

int pr_effect_insert(pr_edit *ed, const char *vehicle, const pr_effect *fx, const char *name,
                     const char *const *names, const char *const *values,
                     const char *const *units, int wired, bd_err *e) {
  if (pr_edit_block(ed, name, fx->name, names, values, units, e)) return -1;
  char from[192], to[192];
  for (int i = 0; i < fx->nin; i++) {
    snprintf(from, sizeof from, "%s.%s", vehicle, fx->in[i].from);
    snprintf(to, sizeof to, "%s.%s", name, fx->in[i].port);
    if (pr_edit_attach(ed, from, to, e)) return -1;
  }
  for (int i = 0; wired && i < fx->nout; i++) {
    snprintf(from, sizeof from, "%s.%s", name, fx->out[i].port);
    snprintf(to, sizeof to, "%s.%s", vehicle, fx->out[i].to);
    if (pr_edit_attach(ed, from, to, e)) return -1;
  }
  return 0;
}
