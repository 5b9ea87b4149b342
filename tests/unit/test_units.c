/* test_units.c: unit parsing and SI conversion against exact definitions (NIST SP 811). */
#include "bd_units.h"
#include "testlib.h"

static double si(const char *u, double v) {
  bd_unit x;
  if (bd_unit_parse(u, &x)) return NAN;
  return bd_unit_to_si(&x, v);
}

int main(void) {
  CHECK_NEAR(si("mph", 60), 26.8224, 1e-12);            /* 60 mi/h = 26.8224 m/s exactly */
  CHECK_NEAR(si("km/h", 36), 10.0, 1e-12);
  CHECK_NEAR(si("kph", 36), 10.0, 1e-12);
  CHECK_NEAR(si("lb", 3625), 1644.27234125, 1e-8);     /* 3625 * 0.45359237 */
  CHECK_NEAR(si("lbf", 1), 4.4482216152605, 1e-12);
  CHECK_NEAR(si("lbf/mph", 1), 4.4482216152605 / 0.44704, 1e-10);
  CHECK_NEAR(si("lbf/mph^2", 1), 4.4482216152605 / (0.44704 * 0.44704), 1e-9);
  CHECK_NEAR(si("rpm", 60), 2 * M_PI, 1e-12);
  CHECK_NEAR(si("Hz", 1), si("rpm", 60), 1e-12); /* a revolution per second, as rpm counts */
  CHECK_NEAR(si("degC", 20), 293.15, 1e-12);
  CHECK_NEAR(si("degF", 212), 373.15, 1e-10);
  CHECK_NEAR(si("%", 65), 0.65, 1e-15);
  CHECK_NEAR(si("g/s", 1), 1e-3, 1e-18);
  CHECK_NEAR(si("g/kWh", 3.6e6), 1e-3, 1e-15);         /* 1 g/kWh = 1e-3/3.6e6 kg/J */
  CHECK_NEAR(si("kg*m^2", 2), 2, 0);
  CHECK_NEAR(si("kg*m2", 2), 2, 0);
  CHECK_NEAR(si("gal", 1), 3.785411784e-3, 1e-15);
  CHECK_NEAR(si("BTU/lbm", 18344), 42.670e6, 0.01e6);  /* Tier II fuel LHV, PROVENANCE.md */
  CHECK_NEAR(si("ccps", 1), 1e-6, 1e-20);
  CHECK_NEAR(si("hp", 1), 745.69987158227022, 1e-9);
  CHECK_NEAR(si("", 5), 5, 0);
  CHECK_NEAR(si("-", 5), 5, 0);
  CHECK_NEAR(si("1", 5), 5, 0);
  CHECK_NEAR(si("rpm/sqrt(N*m)", 1), (2 * M_PI / 60), 1e-12);

  bd_unit a, b;
  CHECK(bd_unit_parse("N*m", &a) == 0 && bd_unit_parse("J", &b) == 0 && bd_unit_same_dim(&a, &b));
  CHECK(bd_unit_parse("Nm", &a) == 0 && bd_unit_parse("lbft", &b) == 0 && bd_unit_same_dim(&a, &b));
  CHECK(bd_unit_parse("kg", &a) == 0 && bd_unit_parse("lbf", &b) == 0 && !bd_unit_same_dim(&a, &b));
  CHECK(bd_unit_parse("rad/s", &a) == 0 && bd_unit_parse("rpm", &b) == 0 && bd_unit_same_dim(&a, &b));
  CHECK(bd_unit_parse("furlong", &a) == -1);
  CHECK(bd_unit_parse("kg/", &a) == -1);
  CHECK(bd_unit_parse("degC/s", &a) == -1); /* affine units only stand alone */
  CHECK(bd_unit_parse("m^", &a) == -1);
  /* nesting is bounded (300,000 parentheses overflowed the stack) */
  CHECK(bd_unit_parse("((((m))))", &a) == 0 && a.dim[BD_DIM_L] == 1);
  {
    size_t depth = 300000;
    char *deep = malloc(2 * depth + 2);
    if (deep) {
      memset(deep, '(', depth);
      deep[depth] = 'm';
      memset(deep + depth + 1, ')', depth);
      deep[2 * depth + 1] = '\0';
      CHECK(bd_unit_parse(deep, &a) == BD_UNIT_TOO_DEEP);
      CHECK(bd_unit_parse(deep + depth - BD_UNIT_MAX_DEPTH, &a) == -1); /* unbalanced */
      deep[depth + 1 + BD_UNIT_MAX_DEPTH] = '\0';
      CHECK(bd_unit_parse(deep + depth - BD_UNIT_MAX_DEPTH, &a) == 0); /* at the limit */
      free(deep);
    }
  }

  char nm[64];
  bd_unit_parse("N*m", &a);
  bd_unit_si_name(&a, nm, sizeof nm);
  CHECK(!strcmp(nm, "kg*m^2/s^2"));

  int has;
  CHECK(bd_unit_from_header("speed[mph]", nm, sizeof nm, &a, &has) == 0 && has && !strcmp(nm, "speed"));
  CHECK_NEAR(bd_unit_to_si(&a, 1), 0.44704, 1e-15);
  CHECK(bd_unit_from_header("fuel_g_per_s", nm, sizeof nm, &a, &has) == 0 && has && !strcmp(nm, "fuel"));
  CHECK_NEAR(bd_unit_to_si(&a, 1), 1e-3, 1e-18);
  CHECK(bd_unit_from_header("bsfc_g_per_kWh", nm, sizeof nm, &a, &has) == 0 && has && !strcmp(nm, "bsfc"));
  CHECK(bd_unit_from_header("time_s", nm, sizeof nm, &a, &has) == 0 && has && !strcmp(nm, "time"));
  CHECK(bd_unit_from_header("speed_ratio", nm, sizeof nm, &a, &has) == 0 && !has &&
        !strcmp(nm, "speed_ratio"));
  CHECK(bd_unit_from_header("phase", nm, sizeof nm, &a, &has) == 0 && !has);
  CHECK(bd_unit_from_header("Eng_FuelFlow_Direct_DI[ccps]", nm, sizeof nm, &a, &has) == 0 && has &&
        !strcmp(nm, "Eng_FuelFlow_Direct_DI"));
  CHECK(bd_unit_from_header("x[furlong]", nm, sizeof nm, &a, &has) == -1);
  return tl_done("test_units");
}
