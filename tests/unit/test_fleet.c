/* test_fleet.c: the fleet rules (src/fleet) against hand values; one bad input per error class. */
#include <math.h>
#include <unistd.h>

#include "fl.h"
#include "testlib.h"

#define LB 0.45359237          /* kg */
#define LBF (LB * FL_G0)       /* N */

static char path[64];

static void write_file(const char *text) {
  snprintf(path, sizeof path, "/tmp/test_fleet_%d.csv", (int)getpid());
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
}

/* the message of reading text as a rows file ("" when it reads) */
static const char *read_err(const char *text) {
  static bd_err e;
  bd_err_clear(&e);
  write_file(text);
  fl_nv_set *s = fl_nv_read(path, &e);
  fl_nv_free(s);
  return e.set ? e.msg : "";
}

static void test_trans(void) {
  fl_trans b = {0};
  b.rated_torque = 300;
  b.spin0 = 0.5;
  b.spin1 = 0.003;
  b.npump = 3;
  b.pump_loss[0] = 1.0, b.pump_loss[1] = 2.0, b.pump_loss[2] = 3.0;
  b.line_pressure_index = 10;
  b.J_pump = 0.05, b.J_turbine = 0.02, b.J_in = 0.02, b.J_out = 0.03;
  b.ngear = 2;
  b.J_gear[0] = 0.005, b.J_gear[1] = 0.01;
  b.efficiency = 0.965;
  fl_trans s;
  double f = fl_trans_scale(&b, 200, &s);
  CHECK_NEAR(f, 230.0 / 300.0, 1e-15);
  CHECK_NEAR(s.rated_torque, 230, 1e-12); /* 1.15 x 200 */
  CHECK_NEAR(s.spin0, 0.5 * f, 1e-15);
  CHECK_NEAR(s.spin1, 0.003 * f, 1e-15);
  CHECK_NEAR(s.pump_loss[2], 3.0 * f, 1e-15);
  CHECK_NEAR(s.line_pressure_index, 10 * f, 1e-13);
  CHECK_NEAR(s.J_pump, 0.05 * f, 1e-15);
  CHECK_NEAR(s.J_turbine, 0.02 * f, 1e-15);
  CHECK_NEAR(s.J_gear[0], 0.003356447637121834, 1e-15); /* 0.005 x (230/300)^1.5 */
  CHECK_NEAR(s.J_gear[1], 0.01 * 0.6712895274243668, 1e-15);
  CHECK(s.J_in == 0.02 && s.J_out == 0.03 && s.efficiency == 0.965); /* not scaled */
  /* a transmission rated for the same engine is unchanged; in place works */
  fl_trans t = b;
  CHECK_NEAR(fl_trans_scale(&t, 300 / 1.15, &t), 1, 1e-15);
  CHECK_NEAR(t.J_gear[1], 0.01, 1e-15);
  /* loss map: torque axis and loss x f */
  double bp[2] = {0, 100}, loss[2] = {1, 3};
  fl_loss_map_scale(2, bp, 2, loss, 2);
  CHECK(bp[1] == 200 && loss[0] == 2 && loss[1] == 6);
}

static void test_converter(void) {
  CHECK(fl_class_kind("TRUCK") == FL_TRUCK && fl_class_kind("truck") == FL_TRUCK);
  CHECK(fl_class_kind("MPW_LRL") == FL_CAR);
  CHECK(fl_stall_speed_rpm(FL_TRUCK) == 3075 && fl_stall_speed_rpm(FL_CAR) == 3250);
  CHECK(fl_stall_torque_ratio(FL_TRUCK) == 2.3 && fl_stall_torque_ratio(FL_CAR) == 2.2);
  CHECK_NEAR(fl_k_factor(FL_TRUCK, 400), 153.75, 1e-12); /* 3075 / 20 */
  CHECK_NEAR(fl_k_factor(FL_CAR, 400), 162.5, 1e-12);    /* 3250 / 20 */
  /* the Camry's converter (doc/vehicles.md): 3250 / sqrt(1.15 x 246) */
  CHECK_NEAR(fl_k_factor(FL_CAR, fl_rated_torque(246)), 193.22658892992578, 1e-10);
  /* the K-factor's definition: at stall the input speed is K sqrt(input torque) */
  CHECK_NEAR(fl_k_factor(FL_CAR, 282.9) * sqrt(282.9), 3250, 1e-9);
}

static void test_driveline(void) {
  CHECK(!strcmp(fl_driveline_layout(FL_FWD, FL_FWD), "fwd"));
  CHECK(!strcmp(fl_driveline_layout(FL_RWD, FL_RWD), "rwd"));
  CHECK(!strcmp(fl_driveline_layout(FL_FWD, FL_RWD), "fwd_rwd_trans"));
  CHECK(!strcmp(fl_driveline_layout(FL_RWD, FL_FWD), "rwd_fwd_trans"));
  CHECK(!strcmp(fl_driveline_layout(FL_AWD, FL_RWD), "rwd"));
  CHECK(!strcmp(fl_driveline_layout(FL_AWD, FL_FWD), "rwd_fwd_trans"));
  CHECK(fl_driveline_layout(FL_FWD, FL_AWD) == NULL);
  fl_drive d;
  CHECK(fl_drive_parse("4", &d) == 0 && d == FL_AWD);
  CHECK(fl_drive_parse("R", &d) == 0 && d == FL_RWD);
  CHECK(fl_drive_parse("X", &d) == -1);
}

static void test_final_drive(void) {
  /* rows on the line rpm60 = 2000 - 300 ln(D); a manual and a hybrid row off it */
  write_file("mfr,displacement_L,n_v_ratio,axle_ratio,trans_type_code,drive_code,"
             "hybrid_suspect_reasons\n"
             "a,1.0,33.333333333333336,3.5,A,F,\n"
             "b,2.0,29.86759743053361,3.2,SA,R,\n"
             "c,4.0,26.40186152773388,3.0,CVT,4,\n"
             "\"d, quoted\",3.0,27.840271889992785,3.1,AMS,A,\n"
             "m,2.0,40,4.1,M,F,\n"
             "h,2.0,20,3.0,CVT,F,model_name\n"
             "z,3.6,0,0,SA,F,\n");
  bd_err e = {0};
  fl_nv_set *s = fl_nv_read(path, &e);
  CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "%s\n", e.msg);
    return;
  }
  CHECK(s->n == 6);
  CHECK(s->nskipped == 1 && s->skipped_line == 8); /* N/V 0: not reported */
  CHECK(s->row[0].line == 2 && s->row[5].line == 7);
  CHECK_NEAR(s->row[0].disp_L, 1.0, 1e-12); /* the L of the header, back from SI */
  CHECK_NEAR(s->row[0].rpm60, 2000, 1e-9);  /* 60 x N/V */
  CHECK(s->row[1].drive == FL_RWD && s->row[2].drive == FL_AWD);
  CHECK(s->row[4].manual && !s->row[4].hybrid && s->row[5].hybrid && !s->row[5].manual);
  CHECK(s->row[1].axle == 3.2);
  fl_fd_fit fit;
  CHECK(fl_fd_fit_rows(s, FL_SEL_DEFAULT, &fit, &e) == 0);
  CHECK(fit.n == 4);
  CHECK_NEAR(fit.c0, 2000, 1e-8);
  CHECK_NEAR(fit.c1, -300, 1e-8);
  CHECK(fit.rms < 1e-8 && fit.r2 > 1 - 1e-12);
  CHECK(fit.disp_min == 1.0 && fit.disp_max == 4.0);
  CHECK_NEAR(fl_fd_target_rpm(&fit, 2.0, FL_PRESENT), 2000 - 300 * log(2.0), 1e-8);
  CHECK_NEAR(fl_fd_target_rpm(&fit, 2.0, FL_FUTURE), 2000 - 300 * log(2.0) - 250, 1e-8);
  /* all rows (the manual and hybrid pull the curve) and the manual only */
  CHECK(fl_fd_fit_rows(s, 0, &fit, &e) == 0 && fit.n == 6 && fit.rms > 1);
  CHECK(fl_fd_fit_rows(s, FL_SEL_DEFAULT | FL_SEL_ONLY_AWD, &fit, &e) == -1); /* 2 rows */
  bd_err_clear(&e);
  CHECK(fl_fd_fit_rows(s, FL_SEL_ONLY_MANUAL, &fit, &e) == -1); /* one row: too few */
  CHECK_HAS(e.msg, "1 rows selected, at least 3");
  CHECK_HAS(e.msg, path);
  fl_nv_free(s);
  fl_nv_free(NULL);

  /* known residuals (10, -20, 10), orthogonal to [1, x] at x = ln D = -1, 0, 1 */
  double d[3] = {exp(-1), 1, exp(1)}, y[3] = {1000 - 100 + 10, 1000 - 20, 1000 + 100 + 10};
  CHECK(fl_fd_fit_xy(d, y, 3, &fit, &e) == 0);
  CHECK_NEAR(fit.c0, 1000, 1e-9);
  CHECK_NEAR(fit.c1, 100, 1e-9);
  CHECK_NEAR(fit.rms, sqrt(200.0), 1e-9);
  CHECK_NEAR(fit.sd, sqrt(600.0), 1e-9);
  double mean = (910 + 980 + 1110) / 3.0;
  double tss = (910 - mean) * (910 - mean) + (980 - mean) * (980 - mean) +
               (1110 - mean) * (1110 - mean);
  CHECK_NEAR(fit.r2, 1 - 600 / tss, 1e-12);
  CHECK_NEAR(fit.p50, 10, 1e-9);
  CHECK_NEAR(fit.p5, -17, 1e-9); /* -20 + 0.1 x 30 (GSL's interpolated quantile) */
  CHECK_NEAR(fit.p95, 10, 1e-9);
  double same[3] = {2, 2, 2};
  bd_err_clear(&e);
  CHECK(fl_fd_fit_xy(same, y, 3, &fit, &e) == -1);
  CHECK_HAS(e.msg, "same displacement");

  /* the axle ratio: the Camry's N/V 24.7 (1482 rpm), top gear 0.673, radius 0.326 m give
   * 2.80 (doc/vehicles.md); exactly: 1482 x 2 pi / 60 x 0.326 / (26.8224 x 0.673) */
  CHECK_NEAR(fl_fd_axle_ratio(1482, 0.673, 0.326), 2.8027329716782083, 1e-12);
}

static void test_read_errors(void) {
  /* one case per error class, each naming the row (file line) and the column */
  const char *m = read_err("displacement_L,axle_ratio\n2.0,3.1\n");
  CHECK_HAS(m, ":1: missing column 'n_v_ratio'");
  m = read_err("displacement_L,n_v_ratio\n2.0,25\n2.5,abc\n");
  CHECK_HAS(m, ":3: column 2 (n_v_ratio): not a number 'abc'");
  m = read_err("displacement_L,n_v_ratio\n2.0,25\n2.5,\n");
  CHECK_HAS(m, ":3: column 2 (n_v_ratio): empty cell");
  m = read_err("displacement_L,n_v_ratio\n2.0,25\n-2.5,24\n");
  CHECK_HAS(m, ":3: column 1 (displacement_L): must be > 0, got '-2.5'");
  m = read_err("displacement_L,n_v_ratio\n2.0,25\n2.5,-24\n");
  CHECK_HAS(m, ":3: column 2 (n_v_ratio): must be >= 0, got '-24'");
  m = read_err("displacement_L,n_v_ratio,drive_code\n2.0,25,F\n2.5,24,Q\n");
  CHECK_HAS(m, ":3: column 3 (drive_code): unknown drive code 'Q'");
  m = read_err("displacement_L,n_v_ratio,axle_ratio\n2.0,25,x3\n");
  CHECK_HAS(m, ":2: column 3 (axle_ratio): not a number 'x3'");
  m = read_err("displacement_L,n_v_ratio\n2.0,25,7\n");
  CHECK_HAS(m, ":2: ragged row");
  m = read_err("displacement[rpm],n_v_ratio\n2.0,25\n");
  CHECK_HAS(m, "column 1 (displacement[rpm]): not a volume");
  m = read_err("displacement_L,n_v_ratio\n2.0,25\n");
  CHECK(m[0] == '\0');
  bd_err e = {0};
  CHECK(fl_nv_read("/nonexistent/rows.csv", &e) == NULL);
  CHECK_HAS(e.msg, "/nonexistent/rows.csv");
}

static void test_roadload(void) {
  /* Eq. 8 and 9 in the paper's units, LPW_HRL of Table 4 (A 34.95 lbf, C 0.02526, ETW 3855 lb)
   * with MR 10 %, AR 20 %, RR 20 %: C 0.02526 x 0.8 = 0.020208; A 34.95 - 0.01 x (3855 - 0.8 x
   * 3469.5) = 34.95 - 10.794 = 24.156 lbf */
  CHECK_NEAR(fl_eq8_c(0.02526, 0.2), 0.020208, 1e-15);
  CHECK_NEAR(fl_eq9_a(34.95, 3855, 3469.5, 0.2, 1), 24.156, 1e-12);
  /* no rolling-resistance change: only the mass term, 0.01 x 385.5 */
  CHECK_NEAR(fl_eq9_a(34.95, 3855, 3469.5, 0, 1), 34.95 - 3.855, 1e-12);
  fl_roadload b = {34.95 * LBF, 0.0875 * LBF / 0.44704, 0.02526 * LBF / (0.44704 * 0.44704),
                   3855 * LB, 3855 * LB, 3855 * LB * 1.03};
  fl_package p = {0.10, 0.20, 0.20};
  fl_roadload r;
  bd_err e = {0};
  CHECK(fl_roadload_apply(&b, &p, &r, &e) == 0);
  CHECK_NEAR(r.A / LBF, 24.156, 1e-9);
  CHECK_NEAR(r.B, b.B, 0);
  CHECK_NEAR(r.C / LBF * 0.44704 * 0.44704, 0.020208, 1e-12);
  CHECK_NEAR(r.etw / LB, 3469.5, 1e-9);
  CHECK_NEAR(r.m_static / LB, 3469.5, 1e-9);
  CHECK_NEAR(r.m_dyn / (3855 * LB * 1.03), 0.9, 1e-12);
  /* the empty package changes nothing; in place works */
  fl_package none = {0, 0, 0};
  fl_roadload c = b;
  CHECK(fl_roadload_apply(&c, &none, &c, &e) == 0);
  CHECK(c.A == b.A && c.C == b.C && c.etw == b.etw);
  /* a fraction outside [0, 1) */
  fl_package bad = {10, 0.2, 0.2}; /* percent given as a fraction's place */
  CHECK(fl_roadload_apply(&b, &bad, &r, &e) == -1);
  CHECK_HAS(e.msg, "MR 10");
}

int main(void) {
  test_trans();
  test_converter();
  test_driveline();
  test_final_drive();
  test_read_errors();
  test_roadload();
  unlink(path);
  return tl_done("test_fleet");
}
