/* test_tstcar.c: the tstcar rules and row reader without simulating: engine families and
 * scale, ratio sets, tire radius from N/V (and its clamp), vintage, drive losses, hybrids by
 * name, the --set strings, bad cells naming row and column, missing header columns, and the
 * error statistics (GSL median and P90). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tc.h"
#include "testlib.h"

static char path_buf[4096];
static const char *src(const char *rel) {
  const char *top = getenv("top_srcdir");
  snprintf(path_buf, sizeof path_buf, "%s/%s", top && *top ? top : ".", rel);
  return path_buf;
}

static tc_row camry(void) {
  tc_row r;
  memset(&r, 0, sizeof r);
  r.row = 1;
  strcpy(r.model, "CAMRY XLE/XSE");
  r.disp_L = 2.487;
  r.rated_hp = 203;
  r.etw_lb = 3625;
  r.axle = 2.80;
  r.nv = 24.7;
  r.A_lbf = 26.509;
  r.B_lbf_mph = 0.19851;
  r.C_lbf_mph2 = 0.016476;
  r.gears = 8;
  strcpy(r.trans, "A");
  strcpy(r.drive, "F");
  return r;
}

static void rules(const tc_families *fam) {
  tc_row r = camry();
  tc_spec s;
  char msg[TC_MSG];
  CHECK(tc_rules_apply(&r, fam, &s, msg) == 0);
  CHECK(!strcmp(s.fam->map, "2018_Toyota_2.5L_A25A-FKS_map.csv"));
  CHECK_NEAR(s.scale, 203 * 745.69987158227022 / s.fam->p_max_W, 1e-12);
  CHECK_NEAR(s.fam->p_max_W / 745.7, 200.1, 0.1); /* the map's WOT power */
  CHECK(s.kind == TC_AT && s.ngear == 8);
  CHECK_NEAR(s.ratios[7], 0.673, 0);
  CHECK_NEAR(s.radius_m, 0.3257, 5e-4); /* doc/vehicles.md: 0.326 m */
  CHECK(s.future);                      /* 1482 rpm at 60 mph, 1725 for 2.5 L */
  CHECK(s.fd_efficiency == 0);
  char buf[4096];
  const char *set[TC_NSET];
  const int n = tc_spec_sets(&r, &s, "/d", buf, sizeof buf, set);
  CHECK(n > 0);
  int seen = 0;
  for (int i = 0; i < n; i++) {
    seen += !strcmp(set[i], "etw=3625[lb]");
    seen += !strcmp(set[i], "engine_map=/d/engines/2018_Toyota_2.5L_A25A-FKS_map.csv");
    seen += !strcmp(set[i], "ratios=[5.5190000000000001 3.1840000000000002 2.0499999999999998 "
                            "1.492 1.2350000000000001 1 0.80100000000000005 "
                            "0.67300000000000004]");
    seen += !strcmp(set[i], "vintage=future");
  }
  CHECK(seen == 4);
  CHECK(tc_spec_sets(&r, &s, "/d", buf, 64, set) == -1); /* too short a buffer */

  /* RWD turbo 8-speed: ZF set, the RWD differential */
  r = camry();
  r.disp_L = 2.0;
  r.rated_hp = 255;
  strcpy(r.drive, "R");
  strcpy(r.trans, "SA");
  CHECK(tc_rules_apply(&r, fam, &s, msg) == 0);
  CHECK(strstr(s.fam->name, "turbo") != NULL);
  CHECK(!strcmp(s.ratio_source, "ZF 8HP 8AT"));
  CHECK_NEAR(s.fd_efficiency, 0.962 / 0.98, 1e-12);
  /* a CVT: 12 steps over the CVT8 range; a manual: clutch launch, raised shift speeds */
  r = camry();
  strcpy(r.trans, "CVT");
  r.gears = 1;
  CHECK(tc_rules_apply(&r, fam, &s, msg) == 0);
  CHECK(s.kind == TC_CVT && s.ngear == 12);
  CHECK_NEAR(s.ratios[0] / s.ratios[11], 2.631 / 0.378, 1e-9);
  r = camry();
  strcpy(r.trans, "M");
  r.gears = 6;
  CHECK(tc_rules_apply(&r, fam, &s, msg) == 0);
  CHECK(s.kind == TC_MT && s.locked_gear == 1 && s.launch_rpm > 0 && s.shift_offset_rpm > 0);
  /* a radius outside the range: held, ratios rescaled to keep N/V */
  r = camry();
  r.axle = 1.5;
  CHECK(tc_rules_apply(&r, fam, &s, msg) == 0);
  CHECK_NEAR(s.radius_m, 0.28, 1e-12);
  const double nv = s.ratios[7] * s.final_drive * 0.44704 * 60 / (2 * M_PI * s.radius_m);
  CHECK_NEAR(nv, 24.7, 1e-9);
  /* unknown N/V: ALPHA's 1725 rpm at 60 mph for 2.5 L (interpolated) */
  r = camry();
  r.nv = 0;
  CHECK(tc_rules_apply(&r, fam, &s, msg) == 0);
  CHECK(!s.future);
  /* refusals */
  r = camry();
  strcpy(r.model, "CAMRY HYBRID LE");
  CHECK(tc_rules_apply(&r, fam, &s, msg) == -1);
  CHECK_HAS(msg, "hybrid");
  strcpy(r.model, "LC 500h");
  CHECK(tc_rules_apply(&r, fam, &s, msg) == -1);
  strcpy(r.model, "F150 4X4H"); /* not a number + h */
  CHECK(tc_rules_apply(&r, fam, &s, msg) == 0);
  r = camry();
  strcpy(r.trans, "X");
  CHECK(tc_rules_apply(&r, fam, &s, msg) == -1);
  CHECK_HAS(msg, "trans_type_code 'X'");
  r = camry();
  r.gears = 3;
  CHECK(tc_rules_apply(&r, fam, &s, msg) == -1);
  CHECK_HAS(msg, "no 3-speed");
  r.gears = 4;
  CHECK(tc_rules_apply(&r, fam, &s, msg) == 0);
  strcpy(r.trans, "AV-S");
  CHECK(tc_rules_apply(&r, fam, &s, msg) == 0 && s.kind == TC_CVT);
}

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (!f) exit(99);
  fputs(text, f);
  fclose(f);
}

static void rows_and_stats(void) {
  char path[] = "/tmp/test_tstcar_XXXXXX";
  int fd = mkstemp(path);
  if (fd < 0) exit(99);
  const char *hdr = "model,displacement_L,rated_hp,trans_type_code,gears,drive_code,etw_lb,"
                    "axle_ratio,n_v_ratio,target_A_lbf,target_B_lbf_per_mph,"
                    "target_C_lbf_per_mph2,ftp_co2_g_per_mi,hwy_co2_g_per_mi\r\n";
  char text[2048];
  snprintf(text, sizeof text, "%s"
           "\"A, \"\"quoted\"\"\",2.5,203,A,8,F,3625,2.8,24.7,26.5,0.2,0.016,238.8,151.6\r\n"
           "# a comment\r\n"
           "B,2.5,203,A,8,F,x,2.8,24.7,26.5,0.2,0.016,238.8,151.6\r\n"
           "C,2.5,,A,8,F,3625,2.8,24.7,26.5,0.2,0.016,,\r\n", hdr);
  write_text(path, text);
  tc_rows rows;
  bd_err e = {0};
  CHECK(tc_rows_read(path, &rows, &e) == 0);
  CHECK(rows.n == 3 && rows.has_measured);
  if (rows.n == 3) {
    CHECK(!strcmp(rows.r[0].model, "A, \"quoted\"") && !rows.r[0].err[0]);
    CHECK_NEAR(rows.r[0].etw_lb, 3625, 0);
    CHECK(rows.r[0].line == 2 && rows.r[1].line == 4);
    CHECK_HAS(rows.r[1].err, ":4: row 2: column 'etw_lb': not a number 'x'");
    CHECK_HAS(rows.r[2].err, "row 3: column 'rated_hp': empty");
    CHECK(isnan(rows.r[2].ftp_meas));
    /* statistics over the results */
    tc_result res[3];
    memset(res, 0, sizeof res);
    res[0].ok = res[1].ok = res[2].ok = 1;
    res[0].err_pct = -4;
    res[1].err_pct = 2;
    res[2].err_pct = NAN; /* no measured value: left out */
    double med, p90;
    CHECK(tc_error_stats(&rows, res, NULL, NULL, &med, &p90) == 2);
    CHECK_NEAR(med, 3, 1e-12);
    CHECK_NEAR(p90, 2 + 0.9 * 2, 1e-12);
    CHECK(tc_error_stats(&rows, res, "CVT", NULL, &med, &p90) == 0 && isnan(med));
  }
  tc_rows_free(&rows);
  /* a missing header column: the file fails */
  write_text(path, "model,displacement_L\nA,2.5\n");
  bd_err e2 = {0};
  CHECK(tc_rows_read(path, &rows, &e2) == -1);
  CHECK_HAS(e2.msg, "no column 'rated_hp'");
  bd_err e3 = {0};
  CHECK(tc_rows_read("/nonexistent/rows.csv", &rows, &e3) == -1);
  unlink(path);
}

int main(void) {
  tc_families fam;
  bd_err e = {0};
  CHECK(tc_families_load(src("data"), &fam, &e) == 0);
  if (!e.set) rules(&fam);
  rows_and_stats();
  return tl_done("test_tstcar");
}
