/* test_netlist.c: subsystems (files, inline, nesting), parameter scopes and overrides, units,
 * relative paths, fan-out wires, log naming, CLI overrides; and their error messages. */
#include <sys/stat.h>

#include "bd_netlist.h"
#include "testlib.h"
#include "testsim.h"

static char dir[128];

static void put(const char *rel, const char *text) {
  char p[256];
  snprintf(p, sizeof p, "%s/%s", dir, rel);
  FILE *f = fopen(p, "w");
  fputs(text, f);
  fclose(f);
}

static double run_final(const char *xml, const char *sig, const char *const *set) {
  ts_sim *s = ts_load_in(dir, xml, set);
  if (!s) {
    fprintf(stderr, "load: %s\n", ts_last_error);
    return NAN;
  }
  int i = ts_trace(s, sig, 0);
  if (i < 0 || ts_run(s)) {
    fprintf(stderr, "trace/run %s: %s\n", sig, s->err.msg);
    ts_free(s);
    return NAN;
  }
  double v = ts_last(s, i);
  ts_free(s);
  return v;
}

static const char *load_error(const char *xml) {
  ts_sim *s = ts_load_in(dir, xml, NULL);
  if (s) {
    ts_free(s);
    return "";
  }
  const char *c = strstr(ts_last_error, ".xml:");
  return c ? c + 4 : ts_last_error;
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/test_netlist_%d", (int)getpid());
  mkdir(dir, 0755);
  char sub[160];
  snprintf(sub, sizeof sub, "%s/lib", dir);
  mkdir(sub, 0755);

  /* a scaler subsystem: y = k * u + offset, k defaulting from another parameter */
  put("lib/scale.xml",
      "<diagram name='scale' format='1'>\n"
      "  <param name='base' value='2'/>\n"
      "  <param name='k' value='base * 1.5'/>\n"
      "  <param name='offset' value='0'/>\n"
      "  <inport name='u'/>\n"
      "  <outport name='y'/>\n"
      "  <block name='g' type='gain'><param name='k' value='k'/></block>\n"
      "  <block name='o' type='constant'><param name='value' value='offset'/></block>\n"
      "  <block name='s' type='sum'/>\n"
      "  <wire from='u' to='g'/>\n"
      "  <wire from='g' to='s.u1'/>\n"
      "  <wire from='o' to='s.u2'/>\n"
      "  <wire from='s' to='y'/>\n"
      "  <log signal='g.y' as='scaled'/>\n"
      "</diagram>\n");
  /* nesting: a subsystem in lib/ that uses lib/scale.xml by a path relative to itself */
  put("lib/twice.xml",
      "<diagram name='twice' format='1'>\n"
      "  <param name='kk' value='1'/>\n"
      "  <inport name='u'/><outport name='y'/>\n"
      "  <subsystem name='a' src='scale.xml'><param name='k' value='kk'/></subsystem>\n"
      "  <subsystem name='b' src='scale.xml'><param name='k' ref='kk'/></subsystem>\n"
      "  <wire from='u' to='a.u'/><wire from='a.y' to='b.u'/><wire from='b.y' to='y'/>\n"
      "</diagram>\n");

  const char *top =
      "<diagram name='top' format='1'>\n"
      "  <solver step='0.1' stop='1'/>\n"
      "  <param name='gain' value='3'/>\n"
      "  <block name='one' type='constant'><param name='value' value='1'/></block>\n"
      "  <subsystem name='d' src='lib/scale.xml'/>\n"
      "  <subsystem name='e' src='lib/scale.xml'>\n"
      "    <param name='k' value='gain + 1'/><param name='offset' value='0.5'/>\n"
      "  </subsystem>\n"
      "  <subsystem name='n' src='lib/twice.xml'><param name='kk' value='gain'/></subsystem>\n"
      "  <wire from='one' to='d.u e.u n.u'/>\n"
      "</diagram>\n";
  CHECK_NEAR(run_final(top, "d/g", NULL), 3.0, 0);       /* default k = base*1.5 */
  CHECK_NEAR(run_final(top, "d/s", NULL), 3.0, 0);
  CHECK_NEAR(run_final(top, "e/s", NULL), 4.5, 0);       /* override evaluated in the parent */
  CHECK_NEAR(run_final(top, "n/b/s", NULL), 9.0, 0);     /* nested two deep, value and ref */
  const char *set[] = {"gain=10", NULL};
  CHECK_NEAR(run_final(top, "e/s", set), 11.5, 0);       /* --set on a root parameter */
  CHECK_NEAR(run_final(top, "n/b/s", set), 100.0, 0);

  /* logs inside subsystems get the instance path as prefix */
  ts_sim *s = ts_load_in(dir, top, NULL);
  CHECK(s != NULL);
  if (s) {
    int w = 0;
    CHECK(bd_model_signal(s->m, "d/scaled", &w) != NULL && w == 1);
    CHECK(bd_model_signal(s->m, "n/a/scaled", &w) != NULL);
    /* a subsystem outport names the block output that drives it */
    CHECK(bd_model_signal(s->m, "e.y", &w) == bd_model_signal(s->m, "e/s", NULL) && w == 1);
    CHECK(bd_model_signal(s->m, "n/b.y", NULL) == bd_model_signal(s->m, "n/b/s", NULL));
    CHECK(bd_model_signal(s->m, "n.y", NULL) == bd_model_signal(s->m, "n/b/s", NULL));
    CHECK(bd_model_signal(s->m, "e.nope", NULL) == NULL);
    CHECK(bd_model_nlog(s->m) == 4);
    CHECK(bd_model_nblocks(s->m) == 1 + 3 * 4);
    ts_free(s);
  }

  /* inline subsystem, units, vector parameters */
  const char *inl =
      "<diagram name='inl' format='1'>\n"
      "  <param name='v' value='60' unit='mph'/>\n"
      "  <block name='c' type='constant'><param name='value' value='[v 2*v]'/></block>\n"
      "  <subsystem name='half'>\n"
      "    <param name='f' value='0.5'/>\n"
      "    <inport name='u'/><outport name='y'/>\n"
      "    <block name='g' type='gain'><param name='k' value='[f 1]'/></block>\n"
      "    <wire from='u' to='g'/><wire from='g' to='y'/>\n"
      "  </subsystem>\n"
      "  <block name='m' type='constant'><param name='value' value='3625' unit='lb'/></block>\n"
      "  <block name='r' type='constant'><param name='value' value='100[km/h] + 1[m/s]'/></block>\n"
      "  <wire from='c' to='half.u'/>\n"
      "</diagram>\n";
  s = ts_load_in(dir, inl, NULL);
  CHECK(s != NULL);
  if (s) {
    int a = ts_trace(s, "half/g", 0), b = ts_trace(s, "half/g", 1), m = ts_trace(s, "m", 0),
        r = ts_trace(s, "r", 0);
    CHECK(ts_run(s) == 0);
    CHECK_NEAR(ts_last(s, a), 13.4112, 1e-12);    /* 0.5 * 60 mph in m/s */
    CHECK_NEAR(ts_last(s, b), 53.6448, 1e-12);    /* 120 mph */
    CHECK_NEAR(ts_last(s, m), 1644.27234125, 1e-8);
    CHECK_NEAR(ts_last(s, r), 100 / 3.6 + 1, 1e-12);
    ts_free(s);
  }

  /* inport defaults: an unconnected inport with default="..." reads the expression (in the
   * instance's scope, broadcast to the declared width); a connected one reads its wire */
  put("lib/dflt.xml",
      "<diagram name='dflt' format='1'>\n"
      "  <param name='p' value='1.5'/>\n"
      "  <inport name='u' default='2 * p' width='2'/>\n"
      "  <inport name='w' default='-1'/>\n"
      "  <outport name='y'/><outport name='z'/>\n"
      "  <block name='gu' type='gain'><param name='k' value='10'/></block>\n"
      "  <block name='gw' type='gain'><param name='k' value='10'/></block>\n"
      "  <wire from='u' to='gu'/><wire from='w' to='gw'/>\n"
      "  <wire from='gu' to='y'/><wire from='gw' to='z'/>\n"
      "</diagram>\n");
  const char *dtop =
      "<diagram name='dtop' format='1'>\n"
      "  <solver step='0.1' stop='0.3'/>\n"
      "  <param name='q' value='4'/>\n"
      "  <block name='c' type='constant'><param name='value' value='7'/></block>\n"
      "  <subsystem name='a' src='lib/dflt.xml'/>\n"
      "  <subsystem name='b' src='lib/dflt.xml'><param name='p' value='q'/></subsystem>\n"
      "  <wire from='c' to='a.w b.u'/>\n"
      "</diagram>\n";
  s = ts_load_in(dir, dtop, NULL);
  CHECK(s != NULL);
  if (s) {
    int au0 = ts_trace(s, "a/gu", 0), au1 = ts_trace(s, "a/gu", 1), aw = ts_trace(s, "a/gw", 0),
        bu = ts_trace(s, "b/gu", 0), bw = ts_trace(s, "b/gw", 0);
    CHECK(ts_run(s) == 0);
    CHECK_NEAR(ts_last(s, au0), 30.0, 0);   /* unconnected: 10 x (2 x 1.5), both elements */
    CHECK_NEAR(ts_last(s, au1), 30.0, 0);
    CHECK_NEAR(ts_last(s, aw), 70.0, 0);    /* connected: the wire (7), not the default */
    CHECK_NEAR(ts_last(s, bu), 70.0, 0);
    CHECK_NEAR(ts_last(s, bw), -10.0, 0);   /* unconnected, default -1 */
    /* the implicit sources: one per unconnected defaulted inport, at the <inport>'s line */
    CHECK(bd_model_nblocks(s->m) == 1 + 2 * 2 + 2);
    int found = 0;
    for (int i = 0; i < bd_model_nblocks(s->m); i++) {
      const bd_block *b = bd_model_block(s->m, i);
      if (strcmp(b->type->name, "inport_default")) continue;
      found++;
      CHECK(!strcmp(b->path, "a/u") || !strcmp(b->path, "b/w"));
      CHECK(strstr(b->file, "lib/dflt.xml") != NULL);
      CHECK(b->line == (!strcmp(b->path, "a/u") ? 3 : 4));
      CHECK(b->n_in == 0 && b->n_out == 1 && b->out[0].width == (!strcmp(b->path, "a/u") ? 2 : 1));
    }
    CHECK(found == 2);
    int w = 0;
    CHECK(bd_model_signal(s->m, "b/u", &w) == NULL);  /* connected: no implicit block */
    CHECK(bd_model_signal(s->m, "a/u", &w) != NULL && w == 2);
    ts_free(s);
  }
  /* the default is evaluated in the instance's scope (override p = q = 4) */
  CHECK_NEAR(run_final("<diagram format='1'><solver stop='0'/><param name='q' value='4'/>\n"
                       "<subsystem name='b' src='lib/dflt.xml'><param name='p' value='q'/>"
                       "</subsystem></diagram>", "b/gu", NULL), 80.0, 0);
  /* a connected inport without a default is unchanged; a default that does not evaluate is
   * an error at the <inport> even when the instance connects the inport */
  put("lib/dbad.xml",
      "<diagram name='dbad' format='1'>\n"
      "  <inport name='u' default='nosuch + 1'/>\n"
      "  <outport name='y'/>\n"
      "  <block name='g' type='gain'/><wire from='u' to='g'/><wire from='g' to='y'/>\n"
      "</diagram>\n");
  CHECK_HAS(load_error("<diagram format='1'><block name='c' type='clock'/>\n"
                       "<subsystem name='d' src='lib/dbad.xml'/><wire from='c' to='d.u'/></diagram>"),
            ":2: subsystem 'd': inport 'u': default: unparsable expression: unknown "
            "parameter 'nosuch'");
  CHECK_HAS(ts_last_error, "lib/dbad.xml:2: ");

  /* errors with their file:line */
  CHECK_HAS(load_error("<diagram format='1'><subsystem name='d' src='lib/scale.xml'>\n"
                       "<param name='kx' value='1'/></subsystem></diagram>"),
            ":2: subsystem 'd' (");
  CHECK_HAS(load_error("<diagram format='1'><subsystem name='d' src='lib/scale.xml'>\n"
                       "<param name='kx' value='1'/></subsystem></diagram>"),
            "has no parameter 'kx'");
  CHECK_HAS(load_error("<diagram format='1'>\n<subsystem name='d' src='lib/scale.xml'/></diagram>"),
            ":2: subsystem 'd': input 'u' is not connected");
  CHECK_HAS(load_error("<diagram format='1'>\n<subsystem name='d' src='lib/nothere.xml'/></diagram>"),
            ":2: cannot open subsystem file");
  CHECK_HAS(load_error("<diagram format='1'><block name='c' type='clock'/>\n"
                       "<subsystem name='d' src='lib/scale.xml'/><wire from='c' to='d.v'/></diagram>"),
            "subsystem 'd' has no input port 'v' (inputs: u)");
  CHECK_HAS(load_error("<diagram format='1'><block name='c' type='clock'/>\n"
                       "<block name='c' type='clock'/></diagram>"),
            ":2: name 'c' already used on line 1");
  CHECK_HAS(load_error("<diagram format='3'/>"), "format 3 is newer than this alphasim reads (1)");
  CHECK_HAS(load_error("<diagram format='1'><block name='c' type='constant'>\n"
                       "<param name='value' value='x'/></block></diagram>"),
            ":2: block 'c': parameter 'value': unparsable expression: unknown parameter 'x'");
  CHECK_HAS(load_error("<diagram format='1'><inport name='u'/></diagram>"),
            "a diagram with inports must be used as a <subsystem>");
  CHECK_HAS(load_error("<diagram format='1'><block name='c' type='clock'/>\n"
                       "<log signal='c.nope'/></diagram>"),
            ":2: block 'c' (clock) has no output port 'nope' (outputs: t)");
  const char *badset[] = {"nosuch=1", NULL};
  ts_sim *bs = ts_load_in(dir, top, badset);
  CHECK(bs == NULL);
  CHECK_HAS(ts_last_error, "command line: --set nosuch=1: the diagram has no parameter 'nosuch'");
  ts_free(bs);

  /* the root diagram's text from memory (bd_opts.text): the path names it and resolves its
   * relative paths; the file on disk is not read */
  {
    put("mem.xml", "<diagram format='1'><block name='c' type='constant'/></diagram>\n");
    char path[256];
    snprintf(path, sizeof path, "%s/mem.xml", dir);
    const char *text =
        "<diagram format='1'>\n"
        "  <param name='kk' value='4'/>\n"
        "  <block name='c' type='constant'><param name='value' value='3'/></block>\n"
        "  <subsystem name='d' src='lib/scale.xml'><param name='k' ref='kk'/></subsystem>\n"
        "  <wire from='c' to='d.u'/>\n"
        "</diagram>\n";
    bd_opts o = {0};
    o.registry = bk_registry;
    o.text = text;
    o.text_len = strlen(text);
    bd_err e = {0};
    bd_model *m = bd_model_load(path, &o, &e);
    CHECK(m != NULL);
    if (m) {
      CHECK(bd_model_run(m, &e) == 0);
      int w = 0;
      const double *y = bd_model_signal(m, "d.y", &w);
      CHECK(y && w == 1);
      if (y) CHECK_NEAR(y[0], 12.0, 1e-12); /* 4 x 3 + 0 */
      bd_model_free(m);
    }
    const char *bad = "<diagram format='1'>\n<block name='c' type='nosuch'/></diagram>\n";
    o.text = bad;
    o.text_len = strlen(bad);
    bd_err e2 = {0};
    CHECK(bd_model_load(path, &o, &e2) == NULL);
    CHECK_HAS(e2.msg, "mem.xml:2:");
    CHECK_HAS(e2.msg, "nosuch");
    /* text in memory has the file size limit (calloc'd pages are not touched) */
    size_t big_n = (size_t)BD_XML_MAX_BYTES + 1;
    char *big = calloc(big_n, 1);
    if (big) {
      o.text = big;
      o.text_len = big_n;
      bd_err e3 = {0};
      CHECK(bd_model_load(path, &o, &e3) == NULL);
      CHECK_HAS(e3.msg, "too large");
      free(big);
    }
    /* and refuses a DOCTYPE however it is hidden, here behind a processing instruction */
    const char *dtd = "<?pi <!-- ?><!DOCTYPE d [<!ENTITY v '3'>]>\n<diagram format='1'>"
                      "<block name='c' type='constant'><param name='value' value='&v;'/>"
                      "</block></diagram><!-- -->\n";
    o.text = dtd;
    o.text_len = strlen(dtd);
    bd_err e4 = {0};
    CHECK(bd_model_load(path, &o, &e4) == NULL);
    CHECK_HAS(e4.msg, "mem.xml:1: DTDs (<!DOCTYPE>) are not allowed");
  }

  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  CHECK(system(cmd) == 0);
  return tl_done("test_netlist");
}
