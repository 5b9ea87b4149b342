/* test_dot.c: bd_dot marks effect blocks (category "effect"): orange border and fill, tooltip. */
#include <sys/stat.h>

#include "bd_dot.h"
#include "testlib.h"
#include "testsim.h"

extern const bd_type bk_constant, bk_gain, bk_sum;

static char dir[64];

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  size_t r = fread(b, 1, (size_t)n, f);
  b[r] = '\0';
  fclose(f);
  return b;
}

/* The DOT statement of node name (agwrite puts each on one line); malloc'd, NULL if none. */
static char *node_line(const char *dot, const char *name) {
  char key[64];
  snprintf(key, sizeof key, "\t%s\t[label=", name);
  const char *p = strstr(dot, key);
  if (!p) {
    snprintf(key, sizeof key, "\t\"%s\"\t[label=", name);
    p = strstr(dot, key);
  }
  if (!p) return NULL;
  /* the statement ends at "];" at the end of a line */
  const char *end = strstr(p, "];\n");
  return end ? strndup(p, (size_t)(end - p)) : NULL;
}

/* Load xml with registry reg and draw it as DOT text; malloc'd text or NULL. */
static char *draw(const char *xml, const bd_type *const *reg) {
  char path[128], out[128];
  snprintf(path, sizeof path, "%s/d.xml", dir);
  snprintf(out, sizeof out, "%s/d.dot", dir);
  FILE *f = fopen(path, "w");
  fputs(xml, f);
  fclose(f);
  bd_opts o = {0};
  o.registry = reg;
  bd_err e = {0};
  bd_model *m = bd_model_load(path, &o, &e);
  if (!m) {
    fprintf(stderr, "load: %s\n", e.msg);
    unlink(path);
    return NULL;
  }
  char *t = NULL;
  if (bd_dot_write(m, out, NULL, &e) == 0)
    t = slurp(out);
  else
    fprintf(stderr, "dot: %s\n", e.msg);
  bd_model_free(m);
  unlink(path);
  unlink(out);
  return t;
}

static const char xml[] =
    "<diagram name=\"fx\" format=\"1\">\n"
    "  <block name=\"base\" type=\"constant\"><param name=\"value\" value=\"1\"/></block>\n"
    "  <block name=\"extra\" type=\"fake_effect\"><param name=\"value\" value=\"0.1\"/></block>\n"
    "  <block name=\"add\" type=\"sum\"/>\n"
    "  <block name=\"g\" type=\"gain\"><param name=\"k\" value=\"2\"/></block>\n"
    "  <wire from=\"base\" to=\"add.u1\"/> <wire from=\"extra\" to=\"add.u2\"/>\n"
    "  <wire from=\"add\" to=\"g\"/>\n"
    "</diagram>\n";

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/test_dot_%d", (int)getpid());
  mkdir(dir, 0755);
  /* an effect type for the test: the constant block under another name and category */
  bd_type fake = bk_constant;
  fake.name = "fake_effect";
  fake.category = "effect";
  const bd_type *reg[] = {&bk_constant, &bk_gain, &bk_sum, &fake, NULL};

  char *dot = draw(xml, reg);
  CHECK(dot != NULL);
  char *fx = dot ? node_line(dot, "extra") : NULL, *base = dot ? node_line(dot, "base") : NULL;
  CHECK(fx && base);
  if (fx && base) {
    /* the effect: a 3-pixel orange border, the effect fill, its tooltip says so */
    CHECK_HAS(fx, "BORDER=\"3\"");
    CHECK_HAS(fx, "COLOR=\"#e65100\"");
    CHECK_HAS(fx, "BGCOLOR=\"#ffb74d\"");
    CHECK_HAS(fx, "tooltip=\"extra (fake_effect, effect)");
    CHECK_HAS(fx, ": effect block\"");
    /* the plain source block is drawn as before */
    CHECK_HAS(base, "BORDER=\"1\"");
    CHECK_HAS(base, "COLOR=\"#546e7a\"");
    CHECK_HAS(base, "BGCOLOR=\"#c8e6c9\"");
    CHECK(!strstr(base, "#e65100") && !strstr(base, "effect"));
  }
  CHECK(dot && strstr(dot, "1 effect block (orange border)"));
  free(fx);
  free(base);
  free(dot);

  /* two effects: the title counts them; without effects, no orange anywhere */
  static const char two[] =
      "<diagram name=\"fx2\" format=\"1\">\n"
      "  <block name=\"e1\" type=\"fake_effect\"><param name=\"value\" value=\"1\"/></block>\n"
      "  <block name=\"e2\" type=\"fake_effect\"><param name=\"value\" value=\"2\"/></block>\n"
      "  <block name=\"add\" type=\"sum\"/>\n"
      "  <wire from=\"e1\" to=\"add.u1\"/> <wire from=\"e2\" to=\"add.u2\"/>\n"
      "</diagram>\n";
  dot = draw(two, reg);
  CHECK(dot && strstr(dot, "2 effect blocks (orange border)"));
  free(dot);
  static const char none[] =
      "<diagram name=\"plain\" format=\"1\">\n"
      "  <block name=\"c\" type=\"constant\"><param name=\"value\" value=\"1\"/></block>\n"
      "  <block name=\"g\" type=\"gain\"/>\n"
      "  <wire from=\"c\" to=\"g\"/>\n"
      "</diagram>\n";
  dot = draw(none, reg);
  CHECK(dot && !strstr(dot, "#e65100") && !strstr(dot, "effect"));
  free(dot);
  rmdir(dir);
  return tl_done("test_dot");
}
