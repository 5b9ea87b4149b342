/* bd_dot.c: draw a model as a Graphviz graph (cgraph), laid out with dot and rendered (gvc). */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <gvc.h>

#include "bd_dot.h"
#include "bd_model.h"
#include "bd_out.h"

/* ---- look ---------------------------------------------------------------------------------- */

/* Fill colour per block category (pale, so black text and the red loop marks stand out). */
static const struct {
  const char *category;
  const char *fill;
} palette[] = {
    {"source", "#c8e6c9"},     /* green */
    {"sink", "#d7ccc8"},       /* brown grey */
    {"math", "#bbdefb"},       /* blue */
    {"nonlinear", "#ffe0b2"},  /* orange */
    {"logic", "#e1bee7"},      /* purple */
    {"continuous", "#fff59d"}, /* yellow */
    {"discrete", "#dcedc8"},   /* light green */
    {"controller", "#b2dfdb"}, /* teal */
    {"lookup", "#f8bbd0"},     /* pink */
    {"routing", "#e0e0e0"},    /* grey */
    {"powertrain", "#ffccbc"}, /* light orange */
    {"electrical", "#c5cae9"}, /* indigo */
    {"vehicle", "#b3e5fc"},    /* light blue */
    {"driver", "#f0f4c3"},     /* lime */
    {"effect", "#ffb74d"},     /* strong orange: effects added by alphasim diagnose */
};
#define FILL_DEFAULT "#ffffff"   /* categories not in the palette */
#define BORDER "#546e7a"         /* block outline */
#define TEXT_DIM "#37474f"       /* type names, port names */
#define EDGE "#455a64"
#define LOOP "#d50000"           /* algebraic-loop members, open inputs */
#define OPEN_FILL "#ffcdd2"      /* an unconnected input port */
#define EFFECT "#e65100"         /* border of an effect block (category "effect") */
#define FONT "Helvetica"

/* Cluster fills by nesting depth. */
static const char *const cluster_fill[] = {"#f5f7f8", "#eaeef0", "#dfe5e8"};

static const char *fill_of(const char *category) {
  for (int i = 0; i < BD_COUNT(palette); i++)
    if (category && !strcmp(palette[i].category, category)) return palette[i].fill;
  return FILL_DEFAULT;
}

/* ---- formats ------------------------------------------------------------------------------- */

static const struct {
  const char *ext;
  bd_dot_format format;
  const char *gv;  /* Graphviz output format */
} formats[] = {
    {".svg", BD_DOT_SVG, "svg"}, {".png", BD_DOT_PNG, "png"}, {".pdf", BD_DOT_PDF, "pdf"},
    {".dot", BD_DOT_DOT, NULL},  {".gv", BD_DOT_DOT, NULL},
};

bd_dot_format bd_dot_format_of(const char *file) {
  const char *slash = strrchr(file, '/'), *dot = strrchr(file, '.');
  if (!dot || (slash && dot < slash)) return BD_DOT_AUTO;
  for (int i = 0; i < BD_COUNT(formats); i++)
    if (!strcasecmp(dot, formats[i].ext)) return formats[i].format;
  return BD_DOT_AUTO;
}

const char *bd_dot_extensions(void) { return ".svg, .png, .pdf, .dot or .gv"; }

static const char *gv_format(bd_dot_format f) {
  for (int i = 0; i < BD_COUNT(formats); i++)
    if (formats[i].format == f) return formats[i].gv;
  return NULL;
}

/* ---- text ---------------------------------------------------------------------------------- */

/* A growable string; oom set when an allocation failed (the text is then incomplete). */
typedef struct sbuf {
  char *s;
  size_t n, cap;
  int oom;
} sbuf;

static void sb_add(sbuf *b, const char *s, size_t l) {
  if (b->oom) return;
  if (b->n + l + 1 > b->cap) {
    size_t nc = b->cap ? b->cap : 256;
    while (nc < b->n + l + 1) nc *= 2;
    char *ns = realloc(b->s, nc);
    if (!ns) {
      b->oom = 1;
      return;
    }
    b->s = ns;
    b->cap = nc;
  }
  memcpy(b->s + b->n, s, l);
  b->n += l;
  b->s[b->n] = '\0';
}

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  int l = vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (l < 0) return;
  if ((size_t)l < sizeof buf) {
    sb_add(b, buf, (size_t)l);
    return;
  }
  char *big = malloc((size_t)l + 1);
  if (!big) {
    b->oom = 1;
    return;
  }
  va_start(ap, fmt);
  vsnprintf(big, (size_t)l + 1, fmt, ap);
  va_end(ap);
  sb_add(b, big, (size_t)l);
  free(big);
}

/* Text for an HTML-like label. */
static void sb_html(sbuf *b, const char *s) {
  for (; s && *s; s++) {
    switch (*s) {
      case '&': sb_add(b, "&amp;", 5); break;
      case '<': sb_add(b, "&lt;", 4); break;
      case '>': sb_add(b, "&gt;", 4); break;
      case '"': sb_add(b, "&quot;", 6); break;
      default: sb_add(b, s, 1);
    }
  }
}

static void sb_reset(sbuf *b) {
  b->n = 0;
  if (b->s) b->s[0] = '\0';
}

/* ---- graph --------------------------------------------------------------------------------- */

typedef struct drawing {
  const bd_model *m;
  const bd_dot_opts *o;
  Agraph_t *g;
  Agraph_t **cluster;   /* per subsystem instance (NULL with --flat) */
  Agnode_t **node;      /* per block (a collapsed subsystem's box for its blocks) */
  int *sdepth;          /* per subsystem instance: its depth (1: in the root diagram) */
  Agnode_t **box;       /* --depth: per subsystem instance drawn as one box, else NULL */
  sbuf sb;              /* scratch text */
  int nloop;            /* blocks in algebraic loops */
  int nopen;            /* unconnected required inputs */
  int neffect;          /* effect blocks (category "effect") */
} drawing;

/* cgraph takes char * for text it does not modify. */
static int set(void *obj, const char *name, const char *value) {
  return agsafeset(obj, (char *)name, (char *)value, "");
}

/* Set an HTML-like label (the text between the outer < >). */
static int set_html(drawing *d, void *obj, const char *name, const char *html) {
  Agsym_t *sym = agattr(d->g, AGTYPE(obj), (char *)name, NULL);
  if (!sym) sym = agattr(d->g, AGTYPE(obj), (char *)name, "");
  char *h = agstrdup_html(d->g, (char *)html);
  if (!sym || !h) return -1;
  int rc = agxset(obj, sym, h);
  agstrfree(d->g, h);
  return rc;
}

/* An effect block: one that alphasim diagnose inserts (blocks/effects/, category "effect"). */
static int is_effect(const bd_block *b) {
  return b->type->category && !strcmp(b->type->category, "effect");
}

static int is_open(const bd_block *b, int i) {
  return b->conn[i].blk < 0 && !(b->in[i].flags & BD_OPTIONAL);
}

static void port_cells(drawing *d, const bd_block *b, int out) {
  sbuf *s = &d->sb;
  int n = out ? b->n_out : b->n_in;
  const bd_port *p = out ? b->out : b->in;
  sb_printf(s, "<TD><TABLE BORDER=\"0\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"1\">");
  for (int i = 0; i < n; i++) {
    int open = !out && is_open(b, i);
    sb_printf(s, "<TR><TD PORT=\"%c%d\" ALIGN=\"%s\"%s><FONT POINT-SIZE=\"8\" COLOR=\"%s\">",
              out ? 'o' : 'i', i, out ? "RIGHT" : "LEFT",
              open ? " BGCOLOR=\"" OPEN_FILL "\"" : "", open ? LOOP : TEXT_DIM);
    sb_html(s, p[i].name);
    sb_printf(s, "</FONT></TD></TR>");
  }
  sb_printf(s, "</TABLE></TD>");
}

/* The implicit source of an unconnected inport with a default: a small "name = default" tag
 * inside the instance's cluster. */
static int add_default_node(drawing *d, const bd_block *b, Agnode_t *n) {
  sbuf *s = &d->sb;
  sb_reset(s);
  sb_printf(s,
            "<TABLE BORDER=\"1\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"1\" "
            "STYLE=\"ROUNDED\" COLOR=\"%s\" BGCOLOR=\"%s\"><TR><TD PORT=\"o0\">"
            "<FONT POINT-SIZE=\"8\" COLOR=\"%s\">",
            TEXT_DIM, fill_of(b->type->category), TEXT_DIM);
  sb_html(s, d->o->flat ? b->path : b->name);
  sb_printf(s, " = ");
  sb_html(s, b->prm[0].s);
  sb_printf(s, "</FONT></TD></TR></TABLE>");
  if (s->oom || set_html(d, n, "label", s->s)) return -1;
  sb_reset(s);
  sb_printf(s, "%s: inport left unconnected, reads its default %s (%s:%d)", b->path,
            b->prm[0].s, b->file, b->line);
  return s->oom || set(n, "tooltip", s->s) ? -1 : 0;
}

static int box_of(const drawing *d, int bi);

static int add_node(drawing *d, int bi) {
  const bd_model *m = d->m;
  const bd_block *b = &m->blocks[bi];
  const int bx = box_of(d, bi);
  if (bx >= 0) { /* drawn as its subsystem's box */
    d->node[bi] = d->box[bx];
    return 0;
  }
  int loop = bd_model_in_loop(m, bi);
  int effect = is_effect(b);
  Agraph_t *parent = d->cluster && m->sub_of[bi] >= 0 ? d->cluster[m->sub_of[bi]] : d->g;
  Agnode_t *n = agnode(parent, (char *)b->path, 1);
  if (!n) return -1;
  d->node[bi] = n;
  if (b->type == &bd_type_inport_default) return add_default_node(d, b, n);
  sbuf *s = &d->sb;
  sb_reset(s);
  sb_printf(s,
            "<TABLE BORDER=\"%d\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"2\" "
            "STYLE=\"ROUNDED\" COLOR=\"%s\" BGCOLOR=\"%s\"><TR>",
            loop || effect ? 3 : 1, loop ? LOOP : effect ? EFFECT : BORDER,
            fill_of(b->type->category));
  if (b->n_in) port_cells(d, b, 0);
  sb_printf(s, "<TD CELLPADDING=\"3\"><B>%s", loop ? "<FONT COLOR=\"" LOOP "\">" : "");
  sb_html(s, d->o->flat ? b->path : b->name);
  sb_printf(s, "%s</B><BR/><FONT POINT-SIZE=\"8\" COLOR=\"%s\">", loop ? "</FONT>" : "",
            TEXT_DIM);
  sb_html(s, b->type->name);
  sb_printf(s, "</FONT></TD>");
  if (b->n_out) port_cells(d, b, 1);
  sb_printf(s, "</TR></TABLE>");
  if (s->oom || set_html(d, n, "label", s->s)) return -1;
  sb_reset(s);
  sb_printf(s, "%s (%s, %s) %s:%d%s%s", b->path, b->type->name,
            b->type->category ? b->type->category : "-", b->file, b->line,
            effect ? ": effect block" : "", loop ? ": in an algebraic loop" : "");
  if (s->oom || set(n, "tooltip", s->s)) return -1;
  if (loop) d->nloop++;
  if (effect) d->neffect++;
  for (int i = 0; i < b->n_in; i++)
    if (is_open(b, i)) d->nopen++;
  return 0;
}

static int add_edges(drawing *d, int bi) {
  const bd_model *m = d->m;
  const bd_block *b = &m->blocks[bi];
  for (int i = 0; i < b->n_in; i++) {
    const bd_conn *c = &b->conn[i];
    if (c->blk < 0) continue;
    const bd_block *src = &m->blocks[c->blk];
    const int bs = box_of(d, c->blk), bh = box_of(d, bi);
    if (bs >= 0 && bs == bh) continue; /* inside one box */
    /* an end in a box: one edge per pair of ends (named, so cgraph finds it again) */
    char key[64];
    snprintf(key, sizeof key, "%s%d_%s%d", bs >= 0 ? "b" : "o", bs >= 0 ? bs : c->port,
             bh >= 0 ? "b" : "i", bh >= 0 ? bh : i);
    Agedge_t *ed = agedge(d->g, d->node[c->blk], d->node[bi], bs >= 0 || bh >= 0 ? key : NULL, 1);
    if (!ed) return -1;
    char pid[32]; /* the PORT cells of the labels, on their outer side */
    snprintf(pid, sizeof pid, "o%d:e", c->port);
    if (bs < 0 && set(ed, "tailport", pid)) return -1;
    snprintf(pid, sizeof pid, "i%d:w", i);
    if (bh < 0 && set(ed, "headport", pid)) return -1;
    if (bs >= 0 || bh >= 0) continue; /* the box's edge: no per-signal tooltip or width */
    sbuf *s = &d->sb;
    sb_reset(s);
    sb_printf(s, "%s.%s -> %s.%s", src->path, src->out[c->port].name, b->path, b->in[i].name);
    if (s->oom || set(ed, "tooltip", s->s)) return -1;
    int w = src->out[c->port].width;
    if (w > 1) { /* vectors: the width on a thicker line */
      char lab[16];
      snprintf(lab, sizeof lab, "%d", w);
      if (set(ed, "label", lab) || set(ed, "penwidth", "2.2")) return -1;
    }
    /* a direct-feedthrough input between loop members closes the loop (approximately: two
     * separate loops joined by such an edge would mark it too) */
    if ((b->in[i].flags & BD_FT) && bd_model_in_loop(m, bi) && bd_model_in_loop(m, c->blk))
      if (set(ed, "color", LOOP) || set(ed, "penwidth", "2.5")) return -1;
  }
  return 0;
}

/* The subsystem instance drawn as one box that holds block bi (--depth), or -1. */
static int box_of(const drawing *d, int bi) {
  if (!d->box) return -1;
  int s = d->m->sub_of[bi];
  while (s >= 0 && d->sdepth[s] > d->o->depth + 1) s = d->m->subs[s].parent;
  return s >= 0 && d->sdepth[s] == d->o->depth + 1 ? s : -1;
}

/* Subsystem instance j as one box (--depth): its name, definition file and block count. */
static int add_box(drawing *d, int j, Agraph_t *parent) {
  const bd_model *m = d->m;
  const bd_subinst *si = &m->subs[j];
  sbuf *s = &d->sb;
  sb_reset(s);
  sb_printf(s, "box_%s", si->path);
  if (s->oom) return -1;
  Agnode_t *n = agnode(parent, s->s, 1);
  if (!n) return -1;
  d->box[j] = n;
  int nb = 0;
  for (int bi = 0; bi < m->nblocks; bi++) nb += box_of(d, bi) == j;
  const char *name = strrchr(si->path, '/') ? strrchr(si->path, '/') + 1 : si->path;
  sb_reset(s);
  sb_printf(s, "<TABLE BORDER=\"2\" CELLBORDER=\"0\" CELLSPACING=\"0\" CELLPADDING=\"4\" "
               "STYLE=\"ROUNDED\" COLOR=\"#90a4ae\" BGCOLOR=\"%s\"><TR><TD><B>",
            cluster_fill[d->sdepth[j] % BD_COUNT(cluster_fill)]);
  sb_html(s, d->o->flat ? si->path : name);
  sb_printf(s, "</B><BR/><FONT POINT-SIZE=\"8\" COLOR=\"%s\">", TEXT_DIM);
  sb_html(s, si->file);
  sb_printf(s, ", %d block%s</FONT></TD></TR></TABLE>", nb, nb == 1 ? "" : "s");
  if (s->oom || set_html(d, n, "label", s->s)) return -1;
  return set(n, "tooltip", si->path);
}

static int add_clusters(drawing *d) {
  const bd_model *m = d->m;
  for (int j = 0; j < m->nsubs; j++) {
    const bd_subinst *si = &m->subs[j];
    Agraph_t *parent = si->parent >= 0 ? d->cluster[si->parent] : d->g;
    if (d->box && d->sdepth[j] > d->o->depth) { /* one box, or inside one */
      if (d->sdepth[j] == d->o->depth + 1 && add_box(d, j, parent)) return -1;
      continue;
    }
    sbuf *s = &d->sb;
    sb_reset(s);
    sb_printf(s, "cluster_%s", si->path);
    if (s->oom) return -1;
    Agraph_t *c = agsubg(parent, s->s, 1);
    if (!c) return -1;
    d->cluster[j] = c;
    int depth = 0;
    for (int k = si->parent; k >= 0; k = m->subs[k].parent) depth++;
    /* an inline subsystem is defined in its parent's file */
    const char *pfile = si->parent >= 0 ? m->subs[si->parent].file : m->nl->root->file;
    sb_reset(s);
    sb_printf(s, "<B>");
    sb_html(s, si->path);
    sb_printf(s, "</B> <FONT POINT-SIZE=\"8\" COLOR=\"%s\">%s", TEXT_DIM,
              si->file && pfile && !strcmp(si->file, pfile) ? "inline in " : "");
    sb_html(s, si->file);
    sb_printf(s, "</FONT>");
    if (s->oom || set_html(d, c, "label", s->s)) return -1;
    if (set(c, "style", "rounded,filled") ||
        set(c, "fillcolor", cluster_fill[depth % BD_COUNT(cluster_fill)]) ||
        set(c, "color", "#90a4ae") || set(c, "tooltip", si->path))
      return -1;
  }
  return 0;
}

/* Graph-wide look: left to right like a block diagram, compact but not crowded. */
static int graph_attrs(drawing *d) {
  static const char *const ga[][2] = {
      {"rankdir", "LR"},       {"nodesep", "0.18"},   {"ranksep", "0.45"},
      {"fontname", FONT},      {"fontsize", "11"},    {"concentrate", "false"},
      {"newrank", "true"},     {"labelloc", "t"},     {"labeljust", "l"},
      {"outputorder", "edgesfirst"}, {"pad", "0.2"},
  };
  static const char *const na[][2] = {
      {"shape", "none"}, {"margin", "0"}, {"fontname", FONT}, {"fontsize", "10"},
  };
  static const char *const ea[][2] = {
      {"color", EDGE},     {"arrowsize", "0.6"}, {"penwidth", "1"},
      {"fontname", FONT},  {"fontsize", "8"},    {"fontcolor", TEXT_DIM},
  };
  for (int i = 0; i < BD_COUNT(ga); i++)
    if (!agattr(d->g, AGRAPH, (char *)ga[i][0], (char *)ga[i][1])) return -1;
  for (int i = 0; i < BD_COUNT(na); i++)
    if (!agattr(d->g, AGNODE, (char *)na[i][0], (char *)na[i][1])) return -1;
  for (int i = 0; i < BD_COUNT(ea); i++)
    if (!agattr(d->g, AGEDGE, (char *)ea[i][0], (char *)ea[i][1])) return -1;
  return 0;
}

/* The title: diagram name, file, and what the red (and orange) marks mean. */
static int title(drawing *d) {
  const bd_model *m = d->m;
  sbuf *s = &d->sb;
  sb_reset(s);
  sb_printf(s, "<B>");
  sb_html(s, bd_model_name(m));
  sb_printf(s, "</B> <FONT POINT-SIZE=\"9\" COLOR=\"%s\">", TEXT_DIM);
  sb_html(s, m->nl->root->file);
  sb_printf(s, ", %d block%s</FONT>", m->nblocks, m->nblocks == 1 ? "" : "s");
  if (d->nloop)
    sb_printf(s, "<BR ALIGN=\"LEFT\"/><FONT COLOR=\"" LOOP "\">algebraic loop: %d block%s "
              "(red)</FONT>", d->nloop, d->nloop == 1 ? "" : "s");
  if (d->nopen)
    sb_printf(s, "<BR ALIGN=\"LEFT\"/><FONT COLOR=\"" LOOP "\">%d unconnected input%s "
              "(red ports)</FONT>", d->nopen, d->nopen == 1 ? "" : "s");
  if (d->neffect)
    sb_printf(s, "<BR ALIGN=\"LEFT\"/><FONT COLOR=\"" EFFECT "\">%d effect block%s (orange "
              "border)</FONT>", d->neffect, d->neffect == 1 ? "" : "s");
  if (d->nloop || d->nopen || d->neffect)
    sb_printf(s, "<BR ALIGN=\"LEFT\"/>"); /* left-aligns the last line */
  return s->oom ? -1 : set_html(d, d->g, "label", s->s);
}

static Agraph_t *draw(const bd_model *m, const bd_dot_opts *o, bd_err *e) {
  drawing d = {0};
  d.m = m;
  d.o = o;
  int rc = -1;
  d.g = agopen((char *)bd_model_name(m), Agdirected, NULL);
  d.node = calloc((size_t)m->nblocks + 1, sizeof *d.node);
  if (!o->flat) d.cluster = calloc((size_t)m->nsubs + 1, sizeof *d.cluster);
  d.sdepth = calloc((size_t)m->nsubs + 1, sizeof *d.sdepth);
  if (o->depth > 0 && !o->flat) d.box = calloc((size_t)m->nsubs + 1, sizeof *d.box);
  if (!d.g || !d.node || (!o->flat && !d.cluster) || !d.sdepth ||
      (o->depth > 0 && !o->flat && !d.box))
    goto done;
  for (int j = 0; j < m->nsubs; j++) /* parents come before their children */
    d.sdepth[j] = m->subs[j].parent >= 0 ? d.sdepth[m->subs[j].parent] + 1 : 1;
  if (graph_attrs(&d)) goto done;
  if (!o->flat && add_clusters(&d)) goto done;
  for (int bi = 0; bi < m->nblocks; bi++)
    if (add_node(&d, bi)) goto done;
  for (int bi = 0; bi < m->nblocks; bi++)
    if (add_edges(&d, bi)) goto done;
  if (title(&d)) goto done;
  rc = 0;
done:
  if (rc) {
    bd_err_set(e, m->nl->root->file, 0, "cannot build the Graphviz graph (out of memory)");
    if (d.g) agclose(d.g);
    d.g = NULL;
  }
  free(d.node);
  free(d.cluster);
  free(d.sdepth);
  free(d.box);
  free(d.sb.s);
  return d.g;
}

/* ---- output -------------------------------------------------------------------------------- */

/* Lay out g and write it to f in format fmt (NULL: DOT text before layout). Rendered formats
 * are made in memory first: Graphviz's own file writer calls exit(1) when a write fails. */
static int render(Agraph_t *g, const char *fmt, FILE *f, const char *out, bd_err *e) {
  if (!fmt) {
    if (agwrite(g, f) != 0) return bd_err_set(e, out, 0, "cannot write: %s", strerror(errno));
    return 0;
  }
  GVC_t *gvc = gvContext();
  if (!gvc) return bd_err_set(e, out, 0, "cannot start Graphviz (out of memory)");
  int rc = 0;
  if (gvLayout(gvc, g, "dot") != 0) {
    rc = bd_err_set(e, out, 0, "Graphviz could not lay out the diagram");
  } else {
    char *data = NULL;
    unsigned int len = 0;
    if (gvRenderData(gvc, g, fmt, &data, &len) != 0 || !data)
      rc = bd_err_set(e, out, 0, "Graphviz could not render %s (is its %s plugin installed?)",
                      fmt, fmt);
    else if (len && fwrite(data, 1, len, f) != len)
      rc = bd_err_set(e, out, 0, "cannot write: %s", strerror(errno));
    if (data) gvFreeRenderData(data);
    gvFreeLayout(gvc, g);
  }
  gvFreeContext(gvc);
  return rc;
}

int bd_dot_write(const bd_model *m, const char *out, const bd_dot_opts *o, bd_err *e) {
  bd_dot_opts defaults = {0};
  if (!o) o = &defaults;
  bd_dot_format fmt = o->format ? o->format : bd_dot_format_of(out);
  if (!fmt)
    return bd_err_set(e, out, 0, "unknown picture format (the name must end in %s)",
                      bd_dot_extensions());
  if (!m || m->nblocks == 0 || !m->nl) return bd_err_set(e, out, 0, "nothing to draw");
  for (int bi = 0; bi < m->nblocks; bi++)
    if (!m->blocks[bi].conn) /* a model whose netlist was not completely built */
      return bd_err_set(e, out, 0, "the model is incomplete; nothing to draw");
  int nin = 0;
  const char **in = bd_model_inputs(m, &nin);
  if (!in) return bd_err_set(e, out, 0, "out of memory");
  const int refused = bd_out_check(out, in, nin, e);
  free(in);
  if (refused) return -1;
  Agraph_t *g = draw(m, o, e);
  if (!g) return -1;
  int rc = -1;
  bd_out *w = bd_out_open(out, NULL, 0, e);
  if (w && !render(g, gv_format(fmt), bd_out_file(w), out, e)) {
    rc = bd_out_commit(w, e);
    w = NULL;
  }
  bd_out_abort(w);
  agclose(g);
  return rc;
}
