/* bd_units.c: unit table (factors from NIST SP 811, 2008) and a small unit-expression parser. */
#include "bd_units.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Named units. Dimension exponents are L M T K I. */
typedef struct unit_def {
  const char *name;
  double scale;
  double offset;
  signed char dim[BD_NDIM];
} unit_def;

#define PI_ 3.14159265358979323846
#define LB_KG 0.45359237          /* international avoirdupois pound, exact */
#define G0 9.80665                /* standard gravity, m/s^2, exact */
#define LBF_N (LB_KG * G0)        /* pound-force */
#define MI_M 1609.344             /* international mile, exact */
#define FT_M 0.3048
#define GAL_M3 3.785411784e-3     /* US liquid gallon, exact */
#define BTU_J 1055.05585262       /* International Table BTU */

static const unit_def units[] = {
    /* dimensionless */
    {"1", 1, 0, {0}}, {"-", 1, 0, {0}}, {"%", 0.01, 0, {0}}, {"pct", 0.01, 0, {0}},
    {"ppm", 1e-6, 0, {0}}, {"rad", 1, 0, {0}}, {"deg", PI_ / 180, 0, {0}},
    {"rev", 2 * PI_, 0, {0}}, {"bool", 1, 0, {0}}, {"count", 1, 0, {0}},
    /* length */
    {"m", 1, 0, {1}}, {"km", 1e3, 0, {1}}, {"cm", 1e-2, 0, {1}}, {"mm", 1e-3, 0, {1}},
    {"mi", MI_M, 0, {1}}, {"ft", FT_M, 0, {1}}, {"in", 0.0254, 0, {1}}, {"yd", 0.9144, 0, {1}},
    /* mass */
    {"kg", 1, 0, {0, 1}}, {"g", 1e-3, 0, {0, 1}}, {"mg", 1e-6, 0, {0, 1}},
    {"lb", LB_KG, 0, {0, 1}}, {"lbm", LB_KG, 0, {0, 1}}, {"t", 1e3, 0, {0, 1}},
    {"tonne", 1e3, 0, {0, 1}},
    /* time */
    {"s", 1, 0, {0, 0, 1}}, {"ms", 1e-3, 0, {0, 0, 1}}, {"min", 60, 0, {0, 0, 1}},
    {"h", 3600, 0, {0, 0, 1}}, {"hr", 3600, 0, {0, 0, 1}}, {"day", 86400, 0, {0, 0, 1}},
    /* temperature (affine ones may only stand alone) */
    {"K", 1, 0, {0, 0, 0, 1}}, {"degC", 1, 273.15, {0, 0, 0, 1}},
    {"degF", 5.0 / 9.0, 273.15 - 32 * 5.0 / 9.0, {0, 0, 0, 1}}, {"degR", 5.0 / 9.0, 0, {0, 0, 0, 1}},
    /* current, charge */
    {"A", 1, 0, {0, 0, 0, 0, 1}}, {"mA", 1e-3, 0, {0, 0, 0, 0, 1}},
    {"C", 1, 0, {0, 0, 1, 0, 1}}, {"Ah", 3600, 0, {0, 0, 1, 0, 1}},
    {"mAh", 3.6, 0, {0, 0, 1, 0, 1}},
    /* frequency and angular speed */
    /* Hz counts cycles per second as rpm counts revolutions per minute: 1 Hz = 60 rpm = 2 pi
     * rad/s (a rate in plain 1/s is written "1/s") */
    {"Hz", 2 * PI_, 0, {0, 0, -1}}, {"rpm", 2 * PI_ / 60, 0, {0, 0, -1}},
    /* speed */
    {"mph", MI_M / 3600, 0, {1, 0, -1}}, {"kph", 1 / 3.6, 0, {1, 0, -1}},
    {"kmh", 1 / 3.6, 0, {1, 0, -1}}, {"mps", 1, 0, {1, 0, -1}},
    /* acceleration */
    {"gn", G0, 0, {1, 0, -2}},
    /* force */
    {"N", 1, 0, {1, 1, -2}}, {"kN", 1e3, 0, {1, 1, -2}}, {"lbf", LBF_N, 0, {1, 1, -2}},
    {"kgf", G0, 0, {1, 1, -2}},
    /* torque (a force times a length) */
    {"Nm", 1, 0, {2, 1, -2}}, {"lbft", LBF_N * FT_M, 0, {2, 1, -2}},
    /* energy */
    {"J", 1, 0, {2, 1, -2}}, {"kJ", 1e3, 0, {2, 1, -2}}, {"MJ", 1e6, 0, {2, 1, -2}},
    {"Wh", 3600, 0, {2, 1, -2}}, {"kWh", 3.6e6, 0, {2, 1, -2}}, {"BTU", BTU_J, 0, {2, 1, -2}},
    {"cal", 4.184, 0, {2, 1, -2}}, {"kcal", 4184, 0, {2, 1, -2}},
    /* power */
    {"W", 1, 0, {2, 1, -3}}, {"kW", 1e3, 0, {2, 1, -3}}, {"MW", 1e6, 0, {2, 1, -3}},
    {"hp", 745.69987158227022, 0, {2, 1, -3}}, /* mechanical horsepower, 550 ft*lbf/s */
    {"PS", 735.49875, 0, {2, 1, -3}},
    /* pressure */
    {"Pa", 1, 0, {-1, 1, -2}}, {"kPa", 1e3, 0, {-1, 1, -2}}, {"MPa", 1e6, 0, {-1, 1, -2}},
    {"bar", 1e5, 0, {-1, 1, -2}}, {"mbar", 1e2, 0, {-1, 1, -2}},
    {"psi", LBF_N / (0.0254 * 0.0254), 0, {-1, 1, -2}}, {"atm", 101325, 0, {-1, 1, -2}},
    /* volume */
    {"L", 1e-3, 0, {3}}, {"l", 1e-3, 0, {3}}, {"mL", 1e-6, 0, {3}}, {"cc", 1e-6, 0, {3}},
    {"gal", GAL_M3, 0, {3}}, {"ccps", 1e-6, 0, {3, 0, -1}},
    /* electrical */
    {"V", 1, 0, {2, 1, -3, 0, -1}}, {"mV", 1e-3, 0, {2, 1, -3, 0, -1}},
    {"kV", 1e3, 0, {2, 1, -3, 0, -1}}, {"ohm", 1, 0, {2, 1, -3, 0, -2}},
    {"mohm", 1e-3, 0, {2, 1, -3, 0, -2}}, {"F", 1, 0, {-2, -1, 4, 0, 2}},
};

enum { NUNITS = sizeof units / sizeof units[0] };

/* ---- parser: unit := term (('*' | '/') term)* ; term := factor ('^' number)? ;
 *      factor := NAME | NAME digits (exponent, "m2") | '(' unit ')' | 'sqrt' '(' unit ')' */
typedef struct uparse {
  const char *p;
  int affine; /* an affine unit was seen */
  int nterms; /* number of factors */
  int depth;  /* open parentheses ('(' and 'sqrt(') around the current factor */
  int deep;   /* set when depth passed BD_UNIT_MAX_DEPTH */
} uparse;

static void skip_ws(uparse *s) {
  while (*s->p == ' ' || *s->p == '\t') s->p++;
}

static void u_one(bd_unit *u) {
  u->scale = 1;
  u->offset = 0;
  memset(u->dim, 0, sizeof u->dim);
}

static void u_pow(bd_unit *u, double e) {
  u->scale = pow(u->scale, e);
  for (int i = 0; i < BD_NDIM; i++) {
    double d = u->dim[i] * e;
    if (fabs(d - lround(d)) > 1e-9) { /* fractional dimensions are not representable */
      u->dim[i] = 127;
      continue;
    }
    u->dim[i] = (signed char)lround(d);
  }
}

static void u_mul(bd_unit *a, const bd_unit *b, int sign) {
  a->scale = sign > 0 ? a->scale * b->scale : a->scale / b->scale;
  for (int i = 0; i < BD_NDIM; i++) a->dim[i] = (signed char)(a->dim[i] + sign * b->dim[i]);
}

static const unit_def *find_unit(const char *name, size_t len) {
  for (int i = 0; i < NUNITS; i++)
    if (strlen(units[i].name) == len && strncmp(units[i].name, name, len) == 0) return &units[i];
  return NULL;
}

static int parse_unit(uparse *s, bd_unit *u);

/* '(' unit ')' after the opening parenthesis; the depth bounds the recursion */
static int parse_group(uparse *s, bd_unit *u) {
  if (++s->depth > BD_UNIT_MAX_DEPTH) {
    s->deep = 1;
    return -1;
  }
  int rc = parse_unit(s, u);
  s->depth--;
  if (rc) return -1;
  skip_ws(s);
  if (*s->p != ')') return -1;
  s->p++;
  return 0;
}

static int parse_factor(uparse *s, bd_unit *u) {
  skip_ws(s);
  if (*s->p == '(') {
    s->p++;
    return parse_group(s, u);
  }
  if (strncmp(s->p, "sqrt(", 5) == 0) {
    s->p += 5;
    if (parse_group(s, u)) return -1;
    u_pow(u, 0.5);
    return 0;
  }
  const char *start = s->p;
  if (*s->p == '%' || *s->p == '-') {
    s->p++;
  } else if (*s->p == '1' && !isalnum((unsigned char)s->p[1])) {
    s->p++;
  } else {
    while (isalpha((unsigned char)*s->p) || *s->p == '_') s->p++;
  }
  size_t len = (size_t)(s->p - start);
  if (len == 0) return -1;
  const unit_def *d = find_unit(start, len);
  if (!d) return -1;
  u->scale = d->scale;
  u->offset = d->offset;
  memcpy(u->dim, d->dim, sizeof u->dim);
  if (d->offset != 0) s->affine = 1;
  s->nterms++;
  /* trailing digits as exponent: m2, s2, m3 */
  if (isdigit((unsigned char)*s->p)) {
    char *end;
    long e = strtol(s->p, &end, 10);
    s->p = end;
    u_pow(u, (double)e);
  }
  return 0;
}

static int parse_term(uparse *s, bd_unit *u) {
  if (parse_factor(s, u)) return -1;
  skip_ws(s);
  if (*s->p == '^') {
    s->p++;
    skip_ws(s);
    char *end;
    double e = strtod(s->p, &end);
    if (end == s->p) {
      /* allow ^(1/2) style? keep simple: "^(" number ")" */
      if (*s->p == '(') {
        const char *q = s->p + 1;
        double e2 = strtod(q, &end);
        if (end == q || *end != ')') return -1;
        s->p = end + 1;
        u_pow(u, e2);
        return 0;
      }
      return -1;
    }
    s->p = end;
    u_pow(u, e);
  }
  return 0;
}

static int parse_unit(uparse *s, bd_unit *u) {
  if (parse_term(s, u)) return -1;
  for (;;) {
    skip_ws(s);
    int sign;
    if (*s->p == '*' || *s->p == '.')
      sign = 1;
    else if (*s->p == '/')
      sign = -1;
    else
      return 0;
    s->p++;
    bd_unit v;
    if (parse_term(s, &v)) return -1;
    u_mul(u, &v, sign);
  }
}

int bd_unit_parse(const char *text, bd_unit *u) {
  u_one(u);
  if (!text) return 0;
  uparse s = {text, 0, 0, 0, 0};
  skip_ws(&s);
  if (*s.p == '\0') return 0;
  bd_unit r;
  if (parse_unit(&s, &r)) return s.deep ? BD_UNIT_TOO_DEEP : -1;
  skip_ws(&s);
  if (*s.p != '\0') return -1;
  if (s.affine && s.nterms != 1) return -1; /* "degC/s" has no meaning as an affine unit */
  for (int i = 0; i < BD_NDIM; i++)
    if (r.dim[i] == 127) return -1;
  if (!(r.scale > 0) || !isfinite(r.scale)) return -1;
  *u = r;
  return 0;
}

int bd_unit_same_dim(const bd_unit *a, const bd_unit *b) {
  return memcmp(a->dim, b->dim, sizeof a->dim) == 0;
}

int bd_unit_is_dimensionless(const bd_unit *u) {
  for (int i = 0; i < BD_NDIM; i++)
    if (u->dim[i]) return 0;
  return 1;
}

void bd_unit_si_name(const bd_unit *u, char *buf, int n) {
  static const char *base[BD_NDIM] = {"m", "kg", "s", "K", "A"};
  static const int order[BD_NDIM] = {1, 0, 3, 4, 2}; /* kg m K A / s */
  int len = 0, any = 0;
  buf[0] = '\0';
  for (int pass = 0; pass < 2; pass++) {
    for (int k = 0; k < BD_NDIM; k++) {
      int i = order[k];
      int e = u->dim[i];
      if ((pass == 0 && e <= 0) || (pass == 1 && e >= 0)) continue;
      int a = e < 0 ? -e : e;
      const char *sep = !any ? (pass == 1 ? "1/" : "") : (pass == 1 && !strchr(buf, '/') ? "/" : "*");
      if (a == 1)
        len += snprintf(buf + len, (size_t)(n > len ? n - len : 0), "%s%s", sep, base[i]);
      else
        len += snprintf(buf + len, (size_t)(n > len ? n - len : 0), "%s%s^%d", sep, base[i], a);
      any = 1;
    }
  }
  if (!any) snprintf(buf, (size_t)n, "1");
}

int bd_unit_from_header(const char *header, char *name, int n, bd_unit *u, int *has_unit) {
  u_one(u);
  *has_unit = 0;
  size_t hl = strlen(header);
  const char *br = strchr(header, '[');
  if (br && hl > 0 && header[hl - 1] == ']') {
    size_t nl = (size_t)(br - header);
    char ubuf[128];
    size_t ul = hl - nl - 2;
    if (ul >= sizeof ubuf) return -1;
    memcpy(ubuf, br + 1, ul);
    ubuf[ul] = '\0';
    if (bd_unit_parse(ubuf, u)) return -1;
    snprintf(name, (size_t)n, "%.*s", (int)nl, header);
    *has_unit = 1;
    return 0;
  }
  snprintf(name, (size_t)n, "%s", header);
  /* name_unit: try the longest underscore-separated suffix that parses, "_per_" meaning "/". */
  for (const char *p = header; (p = strchr(p, '_')) != NULL; p++) {
    const char *suf = p + 1;
    if (!*suf) break;
    char ubuf[128];
    size_t k = 0;
    for (const char *q = suf; *q && k + 1 < sizeof ubuf; q++) {
      if (strncmp(q, "_per_", 5) == 0) {
        ubuf[k++] = '/';
        q += 4;
      } else if (*q == '_') {
        ubuf[k++] = '*';
      } else {
        ubuf[k++] = *q;
      }
    }
    ubuf[k] = '\0';
    bd_unit t;
    if (bd_unit_parse(ubuf, &t) == 0) {
      *u = t;
      *has_unit = 1;
      snprintf(name, (size_t)n, "%.*s", (int)(p - header), header);
      return 0;
    }
  }
  return 0;
}
