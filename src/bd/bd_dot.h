/* bd_dot.h: draw a loaded model with Graphviz (subsystem clusters, ports, categories, loops). */
#ifndef BD_DOT_H
#define BD_DOT_H

#include "bd.h"

/* Output formats. */
typedef enum bd_dot_format {
  BD_DOT_AUTO = 0,  /* from the file name (bd_dot_format_of) */
  BD_DOT_DOT,       /* DOT text before layout (.dot, .gv): deterministic, for `dot -T...` */
  BD_DOT_SVG,       /* laid out with dot, rendered by Graphviz */
  BD_DOT_PNG,
  BD_DOT_PDF
} bd_dot_format;

/* How to draw. Zero-initialise and fill what you need. */
typedef struct bd_dot_opts {
  int flat;              /* no subsystem clusters; node labels carry the full block path */
  int depth;             /* > 0: subsystems nested deeper than this are one box each, drawn
                            inside their parent's cluster (1: the root's instances' children);
                            0: no limit */
  bd_dot_format format;  /* BD_DOT_AUTO: by the extension of the output path */
} bd_dot_opts;

/* The format named by a file's extension (.svg .png .pdf .dot .gv, any case); BD_DOT_AUTO when
 * it is none of these. */
bd_dot_format bd_dot_format_of(const char *file);

/* The extensions bd_dot_format_of knows, for messages: ".svg, .png, .pdf, .dot or .gv". */
const char *bd_dot_extensions(void);

/* Draw m (also a partial model from bd_opts.keep_on_error: algebraic-loop members and open
 * inputs are highlighted) into the file out, through bd_out.h: never over a file the model was
 * read from; a regular file atomically (a temporary beside it renamed at the end, nothing left
 * behind on error), a device or FIFO in place, "-" to standard output. */
int bd_dot_write(const bd_model *m, const char *out, const bd_dot_opts *o, bd_err *e);

#endif
