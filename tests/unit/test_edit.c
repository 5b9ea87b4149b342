/* test_edit.c: pr_edit: tree edits of a diagram that keep comments and layout; safe writes. */
#include <glob.h>
#include <limits.h>
#include <sys/stat.h>
#include <sys/time.h>

#include "bd_netlist.h"
#include "pr_edit.h"
#include "testlib.h"
#include "testsim.h"

static char tmp[64];        /* the scratch directory */
static char top[PATH_MAX / 2];  /* the source tree (absolute) */

/* ---- files ---------------------------------------------------------------------------------- */

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, n = 0;
  char *b = malloc(cap);
  size_t r;
  while ((r = fread(b + n, 1, cap - n - 1, f)) > 0) {
    n += r;
    if (n + 1 >= cap) b = realloc(b, cap *= 2);
  }
  fclose(f);
  b[n] = '\0';
  if (len) *len = n;
  return b;
}

static void put(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  if (!f) {
    perror(path);
    exit(99);
  }
  fputs(text, f);
  fclose(f);
}

static void copy(const char *from, const char *to) {
  char *t = slurp(from, NULL);
  if (!t) {
    perror(from);
    exit(99);
  }
  put(to, t);
  free(t);
}

static char *P(const char *rel) { /* a path in tmp (one static buffer per call site would do) */
  static char buf[8][PATH_MAX];
  static int k = 0;
  k = (k + 1) % 8;
  snprintf(buf[k], sizeof buf[k], "%s/%s", tmp, rel);
  return buf[k];
}

/* Every line of in appears in out, in order (other lines may come between). */
static int lines_in_order(const char *in, const char *out) {
  const char *o = out;
  for (const char *p = in; *p;) {
    const char *nl = strchr(p, '\n');
    size_t l = nl ? (size_t)(nl - p) : strlen(p);
    const char *hit = NULL;
    for (const char *q = o; *q;) { /* the next line of out equal to this one */
      const char *qn = strchr(q, '\n');
      size_t ql = qn ? (size_t)(qn - q) : strlen(q);
      if (ql == l && !strncmp(q, p, l)) {
        hit = q;
        o = qn ? qn + 1 : q + ql;
        break;
      }
      q = qn ? qn + 1 : q + ql;
    }
    if (!hit) {
      fprintf(stderr, "line not found in order: '%.*s'\n", (int)l, p);
      return 0;
    }
    p = nl ? nl + 1 : p + l;
  }
  return 1;
}

/* Every comment of in (<!-- ... -->, byte for byte) appears in out, in order; the count. */
static int comments_kept(const char *in, const char *out) {
  int n = 0;
  const char *o = out;
  for (const char *p = in; (p = strstr(p, "<!--")) != NULL; n++) {
    const char *end = strstr(p, "-->");
    if (!end) return -1;
    size_t l = (size_t)(end + 3 - p);
    char *c = strndup(p, l);
    const char *hit = strstr(o, c);
    free(c);
    if (!hit) {
      fprintf(stderr, "comment lost: '%.*s'\n", (int)l, p);
      return -1;
    }
    o = hit + l;
    p = end + 3;
  }
  return n;
}

static int no_temp_files(const char *dir) {
  char pat[PATH_MAX];
  snprintf(pat, sizeof pat, "%s/*.tmp.*", dir);
  glob_t g;
  int rc = glob(pat, 0, NULL, &g);
  if (rc == 0) fprintf(stderr, "temporary file left: %s\n", g.gl_pathv[0]);
  globfree(&g);
  return rc == GLOB_NOMATCH;
}

static bd_model *load(const char *path) {
  bd_opts o = {0};
  o.registry = bk_registry;
  bd_err e = {0};
  bd_model *m = bd_model_load(path, &o, &e);
  if (!m) fprintf(stderr, "load %s: %s\n", path, e.msg);
  return m;
}

/* The edit's text, for before/after comparisons around failing calls. */
static char *text_of(pr_edit *ed) {
  bd_err e = {0};
  char *t = pr_edit_text(ed, NULL, &e);
  if (!t) fprintf(stderr, "text: %s\n", e.msg);
  return t;
}

/* ---- an unedited diagram is written back byte for byte --------------------------------------- */

static void test_round_trip(void) {
  char pat[PATH_MAX];
  snprintf(pat, sizeof pat, "%s/diagrams/*/*.xml", top);
  glob_t g;
  CHECK(glob(pat, 0, NULL, &g) == 0);
  CHECK(g.gl_pathc >= 15);
  for (size_t i = 0; i < g.gl_pathc; i++) {
    bd_err e = {0};
    pr_edit *ed = pr_edit_open(g.gl_pathv[i], &e);
    CHECK(ed != NULL);
    if (!ed) {
      fprintf(stderr, "%s\n", e.msg);
      continue;
    }
    size_t n = 0, len = 0;
    char *in = slurp(g.gl_pathv[i], &n);
    char *out = pr_edit_text(ed, &len, &e);
    CHECK(out && len == n && !memcmp(in, out, n));
    if (!(out && len == n && !memcmp(in, out, n))) fprintf(stderr, "differs: %s\n", g.gl_pathv[i]);
    free(in);
    free(out);
    pr_edit_free(ed);
  }
  globfree(&g);
}

/* ---- the Camry: additions only, then loaded and run ------------------------------------------ */

/* What the edits below append before </diagram> (the file's indentation: two spaces). */
static const char camry_tail[] =
    "\n"
    "  <!-- added by test_edit: a probe of the vehicle speed\n"
    "       (second line) -->\n"
    "  <param name=\"probe_k\" value=\"2\"/> <!-- assumption: a test gain -->\n"
    "  <block name=\"probe\" type=\"gain\">\n"
    "    <param name=\"k\" value=\"probe_k\"/>\n"
    "  </block>\n"
    "  <block name=\"c1\" type=\"constant\">\n"
    "    <param name=\"value\" value=\"1\"/>\n"
    "  </block>\n"
    "  <block name=\"c2\" type=\"constant\">\n"
    "    <param name=\"value\" value=\"7.2\" unit=\"km/h\"/>\n"
    "  </block>\n"
    "  <wire from=\"vehicle.v\" to=\"u_sum.u1\"/>\n"
    "  <block name=\"u_sum\" type=\"sum\">\n"
    "    <param name=\"signs\" value=\"+++\"/>\n"
    "  </block>\n"
    "  <wire from=\"c1\" to=\"u_sum.u2\"/>\n"
    "  <wire from=\"u_sum.y\" to=\"probe.u\"/>\n"
    "  <wire from=\"c2.y\" to=\"u_sum.u3\"/>\n"
    "  <log signal=\"probe.y\" as=\"probe\" unit=\"m/s\"/>\n"
    "</diagram>\n";

static pr_edit *edit_camry(const char *path) {
  bd_err e = {0};
  pr_edit *ed = pr_edit_open(path, &e);
  CHECK(ed != NULL);
  if (!ed) {
    fprintf(stderr, "%s\n", e.msg);
    return NULL;
  }
  static const char *const kn[] = {"k", NULL}, *const kv[] = {"probe_k", NULL};
  static const char *const vn[] = {"value", NULL}, *const v1[] = {"1", NULL};
  static const char *const v2[] = {"7.2", NULL}, *const u2[] = {"km/h", NULL};
  CHECK(pr_edit_comment(ed, "added by test_edit: a probe of the vehicle speed\n(second line)",
                        &e) == 0);
  CHECK(pr_edit_param(ed, "probe_k", "2", NULL, "assumption: a test gain", &e) == 0);
  CHECK(pr_edit_block(ed, "probe", "gain", kn, kv, NULL, &e) == 0);
  CHECK(pr_edit_block(ed, "c1", "constant", vn, v1, NULL, &e) == 0);
  CHECK(pr_edit_block(ed, "c2", "constant", vn, v2, u2, &e) == 0);
  CHECK(pr_edit_attach(ed, "vehicle.v", "probe.u", &e) == 0); /* a free input: a wire */
  CHECK(pr_edit_attach(ed, "c1", "probe.u", &e) == 0);        /* driven: a sum block */
  CHECK(pr_edit_attach(ed, "c2.y", "probe.u", &e) == 0);      /* the sum grows */
  CHECK(pr_edit_log(ed, "probe.y", "probe", "m/s", &e) == 0);
  if (e.set) fprintf(stderr, "%s\n", e.msg);
  return ed;
}

/* probe.y = probe_k (vehicle.v + 1 + 7.2 km/h) over the first 35 s of the run */
static void run_probe(const char *path) {
  bd_model *m = load(path);
  CHECK(m != NULL);
  if (!m) return;
  bd_err e = {0};
  CHECK(bd_model_set_times(m, -5, 30, &e) == 0);
  CHECK(bd_model_set_output(m, NULL, &e) == 0);
  ts_sim s = {0};
  s.m = m;
  int iv = ts_trace(&s, "vehicle.v", 0), iy = ts_trace(&s, "probe.y", 0);
  CHECK(iv >= 0 && iy >= 0);
  bd_model_set_observer(m, ts_observe, &s);
  CHECK(bd_model_run(m, &e) == 0);
  if (e.set) fprintf(stderr, "run: %s\n", e.msg);
  CHECK(s.n == 3501);
  double worst = 0, vmax = 0;
  for (long k = 0; k < s.n && iv >= 0 && iy >= 0; k++) {
    double want = 2 * (s.v[iv][k] + 1 + 2.0);
    worst = tl_worst(worst, fabs(s.v[iy][k] - want));
    vmax = tl_max(vmax, s.v[iv][k]);
  }
  CHECK(worst <= 1e-12);
  CHECK(vmax > 0.1); /* the car moves off after the 20 s idle, so the sum sees a varying input */
  free(s.t);
  for (int i = 0; i < s.nsig; i++) free(s.v[i]);
  bd_model_free(m);
}

static void test_camry(void) {
  /* a copy of the vehicle and its subsystem files; data/ reached through a symlink */
  char src[PATH_MAX + 64];
  mkdir(P("diagrams"), 0755);
  mkdir(P("diagrams/vehicles"), 0755);
  mkdir(P("diagrams/subsystems"), 0755);
  snprintf(src, sizeof src, "%s/data", top);
  CHECK(symlink(src, P("data")) == 0);
  snprintf(src, sizeof src, "%s/diagrams/vehicles/camry_2018.xml", top);
  const char *in_path = P("diagrams/vehicles/camry_2018.xml");
  copy(src, in_path);
  static const char *const subs[] = {"chassis", "driveline_fwd", "driver_cycle",
                                     "electrical_conventional", "engine_si", "transmission_at",
                                     "vehicle_conventional_at", NULL};
  for (int i = 0; subs[i]; i++) {
    char to[PATH_MAX];
    snprintf(src, sizeof src, "%s/diagrams/subsystems/%s.xml", top, subs[i]);
    snprintf(to, sizeof to, "%s/diagrams/subsystems/%s.xml", tmp, subs[i]);
    copy(src, to);
  }
  size_t nin = 0;
  char *in = slurp(in_path, &nin);
  /* the input's mtime set in the past: any write would show */
  struct timeval tv[2] = {{1000000000, 0}, {1000000000, 0}};
  CHECK(utimes(in_path, tv) == 0);

  pr_edit *ed = edit_camry(in_path);
  if (!ed) return;
  bd_err e = {0};

  /* the whole text: the input with the additions before </diagram> */
  size_t len = 0;
  char *text = pr_edit_text(ed, &len, &e);
  const char *close = "</diagram>\n";
  CHECK(nin > strlen(close) && !strcmp(in + nin - strlen(close), close));
  CHECK(text && len == nin - strlen(close) + strlen(camry_tail));
  CHECK(text && !strncmp(text, in, nin - strlen(close)));
  CHECK(text && !strcmp(text + nin - strlen(close), camry_tail));
  if (text && strcmp(text + nin - strlen(close), camry_tail))
    fprintf(stderr, "tail:\n%s", text + nin - strlen(close));
  CHECK(text && lines_in_order(in, text));
  CHECK(text && comments_kept(in, text) == 13);

  /* written beside the input: the same text, no path rewritten; it loads and runs */
  const char *out = P("diagrams/vehicles/camry_probe.xml");
  CHECK(pr_edit_write(ed, out, &e) == 0);
  if (e.set) fprintf(stderr, "%s\n", e.msg);
  size_t nout = 0;
  char *written = slurp(out, &nout);
  CHECK(written && text && nout == len && !memcmp(written, text, len));
  struct stat st;
  CHECK(stat(out, &st) == 0 && (st.st_mode & 0777) != 0600); /* the umask's, not mkstemp's */
  run_probe(out);

  /* never over the input: by its name, another name of the directory, a symlink, a hard link */
  const char *sym = P("link.xml"), *hard = P("diagrams/vehicles/hard.xml");
  CHECK(symlink(in_path, sym) == 0);
  CHECK(link(in_path, hard) == 0);
  const char *same[] = {in_path, P("diagrams/subsystems/../vehicles/camry_2018.xml"), sym, hard};
  for (int i = 0; i < 4; i++) {
    bd_err we = {0};
    CHECK(pr_edit_write(ed, same[i], &we) == -1);
    CHECK_HAS(we.msg, "refusing to overwrite the diagram being edited");
    CHECK_HAS(we.msg, same[i]);
  }
  bd_err de = {0};
  CHECK(pr_edit_write(ed, P("diagrams"), &de) == -1);
  CHECK_HAS(de.msg, "is a directory");
  bd_err ne = {0};
  CHECK(pr_edit_write(ed, P("no/such/dir/x.xml"), &ne) == -1);
  CHECK_HAS(ne.msg, "cannot write: No such file or directory");
  size_t nnow = 0;
  char *now = slurp(in_path, &nnow);
  CHECK(now && nnow == nin && !memcmp(now, in, nin));
  CHECK(stat(in_path, &st) == 0 && st.st_mtime == 1000000000);
  CHECK(lstat(sym, &st) == 0 && S_ISLNK(st.st_mode));
  CHECK(no_temp_files(P("diagrams/vehicles")) && no_temp_files(tmp));
  free(now);

  /* written elsewhere: relative paths rewritten to resolve from there */
  mkdir(P("out"), 0755);
  mkdir(P("out/deeper"), 0755);
  const char *moved = P("out/deeper/camry_moved.xml");
  CHECK(pr_edit_write(ed, moved, &e) == 0);
  if (e.set) fprintf(stderr, "%s\n", e.msg);
  char *mt = slurp(moved, NULL);
  /* the subsystem file (a copy in tmp): relative from the new place */
  CHECK_HAS(mt, "<subsystem name=\"vehicle\" "
                "src=\"../../diagrams/subsystems/vehicle_conventional_at.xml\"/>");
  /* the data files behind the symlink: their realpaths, absolute unless they share a
   * directory with tmp */
  char want[PATH_MAX * 2], real[PATH_MAX], mdir[PATH_MAX];
  snprintf(src, sizeof src, "%s/data/cycles/udds_mph.csv", top);
  CHECK(realpath(src, real) != NULL);
  CHECK(realpath(P("out/deeper"), mdir) != NULL);
  int shares = strchr(real + 1, '/') && strchr(mdir + 1, '/') &&
               !strncmp(real, mdir, (size_t)(strchr(real + 1, '/') - real + 1));
  if (!shares) {
    snprintf(want, sizeof want, "<param name=\"cycle\" value=\"%s\"/>", real);
    CHECK_HAS(mt, want);
  }
  CHECK_HAS(mt, "<param name=\"A\" value=\"A_target - spin0 * final_drive / radius\"/>");
  CHECK_HAS(mt, "<param name=\"vintage\" value=\"future\"/>");
  CHECK_HAS(mt, "<param name=\"ratios\" value=\"[5.519 3.184 2.050 1.492 1.235 1.000 0.801 "
                "0.673]\"/>");
  CHECK(mt && strstr(mt, camry_tail));
  CHECK(mt && comments_kept(in, mt) == 13);
  run_probe(moved);
  free(mt);

  /* one level up: the subsystem path shortens */
  const char *up = P("diagrams/camry_up.xml");
  CHECK(pr_edit_write(ed, up, &e) == 0);
  char *ut = slurp(up, NULL);
  CHECK_HAS(ut, "src=\"subsystems/vehicle_conventional_at.xml\"");
  free(ut);
  bd_model *m = load(up);
  CHECK(m != NULL);
  bd_model_free(m);
  /* the document in ed is unchanged by the rewriting */
  char *again = pr_edit_text(ed, NULL, &e);
  CHECK(again && text && !strcmp(again, text));
  free(again);

  free(written);
  free(text);
  free(in);
  pr_edit_free(ed);
}

/* ---- a small diagram: tabs, in-place changes, fan-out wires, sums, errors -------------------- */

static const char small_xml[] =
    "<?xml version='1.0'?>\n"
    "<!-- small.xml: test_edit's own diagram -->\n"
    "\n"
    "<diagram name=\"small\" format=\"1\">\n"
    "\t<!-- tab-indented, to check the indentation is followed -->\n"
    "\t<solver step=\"0.1\" start=\"0\" stop=\"1\"/>\n"
    "\t<param name=\"a\" value=\"1\"/>\n"
    "\t<param name=\"b\" ref=\"a\" unit=\"1\"/>   <!-- b follows a -->\n"
    "\t<block name=\"src\" type=\"constant\"><param name=\"value\" value=\"a\"/></block>\n"
    "\t<subsystem name=\"s\" src=\"lib/scale.xml\"/>\n"
    "\t<block name=\"g\" type=\"gain\"><param name=\"k\" value=\"1\"/></block>\n"
    "\t<wire from=\"src\" to=\"s.u  g\"/>\n"
    "\t<log signal=\"s.y\" as=\"y\"/>\n"
    "</diagram>";  /* no final newline */

static const char small_edited[] =
    "<?xml version='1.0'?>\n"
    "<!-- small.xml: test_edit's own diagram -->\n"
    "\n"
    "<diagram name=\"small\" format=\"1\">\n"
    "\t<!-- tab-indented, to check the indentation is followed -->\n"
    "\t<solver step=\"0.1\" start=\"0\" stop=\"1\"/>\n"
    "\t<param name=\"a\" value=\"1\"/>\n"
    "\t<param name=\"b\" value=\"a + 2\"/>   <!-- b follows a --> <!-- now a + 2 -->\n"
    "\t<block name=\"src\" type=\"constant\"><param name=\"value\" value=\"a\"/></block>\n"
    "\t<subsystem name=\"s\" src=\"lib/scale.xml\"/>\n"
    "\t<block name=\"g\" type=\"gain\"><param name=\"k\" value=\"1\"/></block>\n"
    "\t<wire from=\"src\" to=\"u_sum.u1  u_sum_2.u1\"/>\n"
    "\t<log signal=\"s.y\" as=\"y\"/>\n"
    "\t<block name=\"k3\" type=\"constant\">\n"
    "\t\t<param name=\"value\" value=\"b\"/>\n"
    "\t</block>\n"
    "\t<block name=\"u_sum\" type=\"sum\">\n"
    "\t\t<param name=\"signs\" value=\"+++\"/>\n"
    "\t</block>\n"
    "\t<wire from=\"k3\" to=\"u_sum.u2\"/>\n"
    "\t<wire from=\"u_sum.y\" to=\"s.u\"/>\n"
    "\t<block name=\"k4\" type=\"constant\">\n"
    "\t\t<param name=\"value\" value=\"4\"/>\n"
    "\t</block>\n"
    "\t<block name=\"u_sum_2\" type=\"sum\">\n"
    "\t\t<param name=\"signs\" value=\"++\"/>\n"
    "\t</block>\n"
    "\t<wire from=\"k4.y\" to=\"u_sum_2.u2\"/>\n"
    "\t<wire from=\"u_sum_2.y\" to=\"g.u\"/>\n"
    "\t<wire from=\"k4\" to=\"u_sum.u3\"/>\n"
    "\t<block name=\"quiet\" type=\"clock\"/>\n"
    "\t<param name=\"c\" value=\"5\" unit=\"km/h\"/>\n"
    "\t<log signal=\"g.y\" as=\"g\"/>\n"
    "\t<log signal=\"quiet\"/>\n"
    "\n"
    "\t<!-- the end -->\n"
    "</diagram>\n";

static void test_small(void) {
  mkdir(P("small"), 0755);
  mkdir(P("small/lib"), 0755);
  put(P("small/lib/scale.xml"),
      "<diagram name=\"scale\">\n"
      "  <inport name=\"u\"/> <outport name=\"y\"/>\n"
      "  <block name=\"twice\" type=\"gain\"><param name=\"k\" value=\"2\"/></block>\n"
      "  <wire from=\"u\" to=\"twice\"/> <wire from=\"twice\" to=\"y\"/>\n"
      "</diagram>\n");
  const char *path = P("small/small.xml");
  put(path, small_xml);
  bd_err e = {0};
  pr_edit *ed = pr_edit_open(path, &e);
  CHECK(ed != NULL);
  if (!ed) {
    fprintf(stderr, "%s\n", e.msg);
    return;
  }
  char *t0 = text_of(ed); /* unedited: the input plus the final newline */
  CHECK(t0 && !strncmp(t0, small_xml, strlen(small_xml)) && !strcmp(t0 + strlen(small_xml), "\n"));
  free(t0);

  static const char *const vn[] = {"value", NULL}, *const vb[] = {"b", NULL};
  static const char *const v4[] = {"4", NULL};
  /* b: ref -> value in place (its place among the attributes kept), unit removed, a second
   * trailing comment after the first */
  CHECK(pr_edit_param(ed, "b", "a + 2", NULL, "now a + 2", &e) == 0);
  CHECK(pr_edit_block(ed, "k3", "constant", vn, vb, NULL, &e) == 0);
  /* s.u is one of two destinations of src's wire: a sum, the other destination kept */
  CHECK(pr_edit_attach(ed, "k3", "s.u", &e) == 0);
  CHECK(pr_edit_block(ed, "k4", "constant", vn, v4, NULL, &e) == 0);
  /* g.u is driven through the bare destination "g": a second sum (the name u_sum is taken) */
  CHECK(pr_edit_attach(ed, "k4.y", "g.u", &e) == 0);
  /* s.u is now driven by u_sum: one more input */
  CHECK(pr_edit_attach(ed, "k4", "s.u", &e) == 0);
  CHECK(pr_edit_block(ed, "quiet", "clock", NULL, NULL, NULL, &e) == 0);
  CHECK(pr_edit_param(ed, "c", "5", "km/h", NULL, &e) == 0);
  CHECK(pr_edit_log(ed, "g.y", "g", NULL, &e) == 0);
  CHECK(pr_edit_log(ed, "quiet", NULL, NULL, &e) == 0);
  CHECK(pr_edit_comment(ed, "the end", &e) == 0);
  if (e.set) fprintf(stderr, "%s\n", e.msg);
  char *t = text_of(ed);
  CHECK(t && !strcmp(t, small_edited));
  if (t && strcmp(t, small_edited)) fprintf(stderr, "got:\n%s", t);

  /* unique names: over blocks, subsystems and params */
  char buf[32];
  CHECK(pr_edit_unique_name(ed, "fresh", buf, sizeof buf) == 0 && !strcmp(buf, "fresh"));
  CHECK(pr_edit_unique_name(ed, "src", buf, sizeof buf) == 0 && !strcmp(buf, "src_2"));
  CHECK(pr_edit_unique_name(ed, "u_sum", buf, sizeof buf) == 0 && !strcmp(buf, "u_sum_3"));
  CHECK(pr_edit_unique_name(ed, "a", buf, sizeof buf) == 0 && !strcmp(buf, "a_2"));
  CHECK(pr_edit_unique_name(ed, "src", buf, 5) == -1);
  CHECK(pr_edit_unique_name(ed, "no good", buf, sizeof buf) == -1);

  /* every failing call: one message, the document unchanged */
  static const char *const dup[] = {"value", "value", NULL}, *const dv[] = {"1", "2", NULL};
  static const char *const bad_pn[] = {"x y", NULL}, *const ctl[] = {"1\x01", NULL};
#define FAILS(call, text)                                  \
  do {                                                     \
    bd_err fe_ = {0};                                      \
    bd_err *fe = &fe_;                                     \
    CHECK((call) == -1);                                   \
    CHECK_HAS(fe_.msg, text);                              \
    CHECK(!strncmp(fe_.msg, path, strlen(path)));          \
    char *now_ = text_of(ed);                              \
    CHECK(now_ && !strcmp(now_, small_edited));            \
    free(now_);                                            \
  } while (0)
  FAILS(pr_edit_block(ed, "bad name", "constant", NULL, NULL, NULL, fe),
        "block name 'bad name' is not a valid name (letters, digits, '_' and '-' only)");
  FAILS(pr_edit_block(ed, "ok", "x/y", NULL, NULL, NULL, fe), "block type 'x/y' is not a valid");
  FAILS(pr_edit_block(ed, "", "constant", NULL, NULL, NULL, fe), "block name is empty");
  FAILS(pr_edit_block(ed, "src", "constant", NULL, NULL, NULL, fe),
        "block name 'src' is already used by a <block> on line 9");
  FAILS(pr_edit_block(ed, "s", "constant", NULL, NULL, NULL, fe),
        "already used by a <subsystem> on line 10");
  FAILS(pr_edit_block(ed, "k4", "constant", NULL, NULL, NULL, fe),
        "block name 'k4' is already used by a <block> (added by this edit)");
  FAILS(pr_edit_block(ed, "ok", "constant", dup, dv, NULL, fe), "parameter 'value' given twice");
  FAILS(pr_edit_block(ed, "ok", "constant", bad_pn, dv, NULL, fe),
        "parameter name 'x y' is not a valid name");
  FAILS(pr_edit_block(ed, "ok", "constant", vn, ctl, NULL, fe),
        "value of parameter 'value' contains a control character");
  FAILS(pr_edit_block(ed, "ok", "constant", vn, NULL, NULL, fe), "parameter 'value' has no value");
  FAILS(pr_edit_param(ed, "p q", "1", NULL, NULL, fe), "parameter name 'p q' is not a valid name");
  FAILS(pr_edit_param(ed, "p", "", NULL, NULL, fe), "parameter value is empty");
  FAILS(pr_edit_param(ed, "p", "\xff\xfe", NULL, NULL, fe), "parameter value is not UTF-8");
  FAILS(pr_edit_param(ed, "p", "1", "", NULL, fe), "unit is empty");
  FAILS(pr_edit_param(ed, "p", "1", NULL, "a -- b", fe), "a comment cannot contain \"--\"");
  FAILS(pr_edit_comment(ed, "ends with -", fe), "cannot contain \"--\" or end with '-'");
  FAILS(pr_edit_comment(ed, "bell\a", fe), "comment contains a control character");
  FAILS(pr_edit_comment(ed, NULL, fe), "comment is empty");
  FAILS(pr_edit_attach(ed, "k3", "s", fe), "attach: destination 's' is not 'block.port'");
  FAILS(pr_edit_attach(ed, "k3", "s.u.v", fe), "destination 's.u.v' is not 'block.port'");
  FAILS(pr_edit_attach(ed, "k3", ".u", fe), "destination '.u' is not 'block.port'");
  FAILS(pr_edit_attach(ed, "k3", "s.", fe), "destination 's.' is not 'block.port'");
  FAILS(pr_edit_attach(ed, "k3", "s.u x", fe), "destination 's.u x' is not 'block.port'");
  FAILS(pr_edit_attach(ed, "k 3", "s.u", fe), "attach: source 'k 3' is not 'block.port' or");
  FAILS(pr_edit_attach(ed, "k3.y.z", "s.u", fe), "source 'k3.y.z' is not");
  FAILS(pr_edit_attach(ed, NULL, "s.u", fe), "source '(null)'");
  FAILS(pr_edit_attach(ed, "k3", "nosuch.u", fe), "no block or subsystem 'nosuch' at the root");
  FAILS(pr_edit_attach(ed, "nosuch.y", "s.u", fe), "no block or subsystem 'nosuch' at the root");
  FAILS(pr_edit_attach(ed, "k3", "a.u", fe), "no block or subsystem 'a' at the root"); /* a param */
  FAILS(pr_edit_log(ed, "g.y", "my column", NULL, fe), "log column 'my column' is not a valid");
  FAILS(pr_edit_log(ed, "g.y", "y", NULL, fe), "a <log> already writes the column 'y' on line 13");
  FAILS(pr_edit_log(ed, "g.y", "g", NULL, fe), "column 'g' (added by this edit)");
  FAILS(pr_edit_log(ed, "g. y", NULL, NULL, fe), "log signal 'g. y' contains a space");
  FAILS(pr_edit_log(ed, "", NULL, NULL, fe), "log signal is empty");
  FAILS(pr_edit_write(ed, "", fe), "no output file named");
#undef FAILS

  /* the result runs: s.y = 2 (a + b + 4) = 2 (1 + 3 + 4), g.y = a + 4 */
  const char *out = P("small/small_edited.xml");
  CHECK(pr_edit_write(ed, out, &e) == 0);
  bd_model *m = load(out);
  CHECK(m != NULL);
  if (m) {
    ts_sim s = {0};
    s.m = m;
    int iy = ts_trace(&s, "s.y", 0), ig = ts_trace(&s, "g.y", 0);
    CHECK(iy >= 0 && ig >= 0);
    bd_model_set_observer(m, ts_observe, &s);
    CHECK(bd_model_set_output(m, NULL, &e) == 0);
    CHECK(bd_model_run(m, &e) == 0);
    CHECK(s.n == 11);
    if (s.n > 0 && iy >= 0 && ig >= 0) {
      CHECK_NEAR(ts_last(&s, iy), 16, 0);
      CHECK_NEAR(ts_last(&s, ig), 5, 0);
    }
    free(s.t);
    for (int i = 0; i < s.nsig; i++) free(s.v[i]);
    bd_model_free(m);
  }
  /* written into lib/: src="lib/scale.xml" becomes "scale.xml" */
  CHECK(pr_edit_write(ed, P("small/lib/moved.xml"), &e) == 0);
  char *mt = slurp(P("small/lib/moved.xml"), NULL);
  CHECK_HAS(mt, "\t<subsystem name=\"s\" src=\"scale.xml\"/>\n");
  CHECK_HAS(mt, "<param name=\"b\" value=\"a + 2\"/>"); /* an expression: not a file */
  free(mt);
  m = load(P("small/lib/moved.xml"));
  CHECK(m != NULL);
  bd_model_free(m);
  free(t);
  pr_edit_free(ed);
}

/* ---- settings of blocks already in the file -------------------------------------------------- */

static void test_block_param(void) {
  const char *path = P("bp.xml");
  put(path, "<diagram name=\"bp\">\n"
            "  <block name=\"a\" type=\"gain\"><param name=\"k\" value=\"1\"/></block>\n"
            "  <block name=\"b\" type=\"saturation\">\n"
            "    <param name=\"lower\" value=\"0\"/>\n"
            "    <param name=\"upper\" ref=\"x\"/> <!-- from x -->\n"
            "  </block>\n"
            "  <block name=\"c\" type=\"clock\"/>\n"
            "  <subsystem name=\"s\" src=\"lib.xml\"/>\n"
            "  <subsystem name=\"inl\"><inport name=\"u\"/></subsystem>\n"
            "</diagram>\n");
  static const char want[] =
      "<diagram name=\"bp\">\n"
      "  <block name=\"a\" type=\"gain\"><param name=\"k\" value=\"3\"/>"
      "<param name=\"extra\" value=\"1\"/></block>\n"
      "  <block name=\"b\" type=\"saturation\">\n"
      "    <param name=\"lower\" value=\"0\"/>\n"
      "    <param name=\"upper\" value=\"5\" unit=\"km/h\"/> <!-- from x -->\n"
      "    <param name=\"x2\" value=\"2\"/>\n"
      "  </block>\n"
      "  <block name=\"c\" type=\"clock\">\n"
      "    <param name=\"phase\" value=\"0\"/>\n"
      "  </block>\n"
      "  <subsystem name=\"s\" src=\"lib.xml\">\n"
      "    <param name=\"k\" value=\"2\"/>\n"
      "  </subsystem>\n"
      "  <subsystem name=\"inl\"><inport name=\"u\"/></subsystem>\n"
      "</diagram>\n";
  bd_err e = {0};
  pr_edit *ed = pr_edit_open(path, &e);
  CHECK(ed != NULL);
  if (!ed) return;
  CHECK(pr_edit_block_param(ed, "a", "k", "3", NULL, &e) == 0);
  CHECK(pr_edit_block_param(ed, "a", "extra", "1", NULL, &e) == 0);
  CHECK(pr_edit_block_param(ed, "b", "upper", "5", "km/h", &e) == 0);
  CHECK(pr_edit_block_param(ed, "b", "x2", "2", NULL, &e) == 0);
  CHECK(pr_edit_block_param(ed, "c", "phase", "0", NULL, &e) == 0);
  CHECK(pr_edit_block_param(ed, "s", "k", "2", NULL, &e) == 0);
  if (e.set) fprintf(stderr, "%s\n", e.msg);
  char *t = text_of(ed);
  CHECK(t && !strcmp(t, want));
  if (t && strcmp(t, want)) fprintf(stderr, "got:\n%s", t);
  bd_err e1 = {0}, e2 = {0}, e3 = {0};
  CHECK(pr_edit_block_param(ed, "inl", "k", "1", NULL, &e1) == -1);
  CHECK_HAS(e1.msg, "bp.xml:9: edit: subsystem 'inl' is defined inline");
  CHECK(pr_edit_block_param(ed, "nosuch", "k", "1", NULL, &e2) == -1);
  CHECK_HAS(e2.msg, "bp.xml: edit: no block or subsystem 'nosuch' at the root");
  CHECK(pr_edit_block_param(ed, "a", "k k", "1", NULL, &e3) == -1);
  CHECK_HAS(e3.msg, "parameter name 'k k' is not a valid name");
  char *t2 = text_of(ed);
  CHECK(t2 && t && !strcmp(t2, t));
  free(t2);
  free(t);
  pr_edit_free(ed);
}

/* ---- files that cannot be edited ------------------------------------------------------------ */

static void test_open_errors(void) {
  bd_err e = {0};
  CHECK(pr_edit_open(P("nothing.xml"), &e) == NULL);
  CHECK_HAS(e.msg, "nothing.xml: cannot open: No such file or directory");
  put(P("dtd.xml"), "<?xml version=\"1.0\"?>\n<!DOCTYPE diagram [<!ENTITY x \"1\">]>\n"
                    "<diagram name=\"d\"/>\n");
  bd_err e2 = {0};
  CHECK(pr_edit_open(P("dtd.xml"), &e2) == NULL);
  CHECK_HAS(e2.msg, "dtd.xml:2: DTDs (<!DOCTYPE>) are not allowed in diagram files");
  put(P("notdiagram.xml"), "<model name=\"m\"/>\n");
  bd_err e3 = {0};
  CHECK(pr_edit_open(P("notdiagram.xml"), &e3) == NULL);
  CHECK_HAS(e3.msg, "notdiagram.xml:1: the root element must be <diagram>, not <model>");
  put(P("broken.xml"), "<diagram name=\"b\">\n  <block name=\"x\"\n</diagram>\n");
  bd_err e4 = {0};
  CHECK(pr_edit_open(P("broken.xml"), &e4) == NULL);
  CHECK_HAS(e4.msg, "broken.xml:3: malformed XML");
  bd_err e5 = {0};
  CHECK(pr_edit_open(tmp, &e5) == NULL);
  CHECK_HAS(e5.msg, "not a regular file");
  pr_edit_free(NULL);
}

/* ---- a root without layout: one line, no indentation, a UTF-8 value -------------------------- */

static void test_one_line(void) {
  put(P("line.xml"), "<diagram name=\"l\"><param name=\"x\" value=\"1\"/></diagram>\n");
  bd_err e = {0};
  pr_edit *ed = pr_edit_open(P("line.xml"), &e);
  CHECK(ed != NULL);
  if (!ed) return;
  CHECK(pr_edit_param(ed, "y", "2", "degC", "20 \xc2\xb0" "C", &e) == 0);
  /* markup in a value is escaped by libxml2 and reads back as given */
  const char *note = "a < b & \"c\" > 'd'";
  CHECK(pr_edit_param(ed, "note", note, NULL, NULL, &e) == 0);
  char *t = text_of(ed);
  CHECK(t && !strcmp(t, "<diagram name=\"l\"><param name=\"x\" value=\"1\"/>\n"
                        "  <param name=\"y\" value=\"2\" unit=\"degC\"/> <!-- 20 \xc2\xb0" "C -->\n"
                        "  <param name=\"note\" value=\"a &lt; b &amp; &quot;c&quot; &gt; 'd'\"/>\n"
                        "</diagram>\n"));
  free(t);
  CHECK(pr_edit_write(ed, P("line_out.xml"), &e) == 0);
  bd_nl_set *ns = bd_nl_load(P("line_out.xml"), &e);
  CHECK(ns && ns->root->nparams == 3);
  if (ns && ns->root->nparams == 3) {
    CHECK(!strcmp(ns->root->params[1].value, "2") && !strcmp(ns->root->params[1].unit, "degC"));
    CHECK(!strcmp(ns->root->params[2].value, note));
  }
  bd_nl_free(ns);
  /* a device is written in place, not replaced by a regular file */
  bd_err de = {0};
  struct stat dn;
  CHECK(pr_edit_write(ed, "/dev/null", &de) == 0);
  CHECK(stat("/dev/null", &dn) == 0 && S_ISCHR(dn.st_mode));
  pr_edit_free(ed);
}

int main(void) {
  const char *t = getenv("top_srcdir");
  if (!realpath(t && *t ? t : ".", top)) {
    perror("top_srcdir");
    return 99;
  }
  snprintf(tmp, sizeof tmp, "/tmp/test_edit_XXXXXX");
  if (!mkdtemp(tmp)) {
    perror("mkdtemp");
    return 99;
  }
  test_round_trip();
  test_camry();
  test_small();
  test_block_param();
  test_open_errors();
  test_one_line();
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
  if (getenv("TEST_EDIT_KEEP")) /* for a look at the files */
    fprintf(stderr, "kept %s\n", tmp);
  else if (!tl_failures && system(cmd) != 0)
    fprintf(stderr, "could not remove %s\n", tmp);
  return tl_done("test_edit");
}
