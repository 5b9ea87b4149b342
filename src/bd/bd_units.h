/* bd_units.h: physical units: parsing unit expressions and converting to and from SI. */
#ifndef BD_UNITS_H
#define BD_UNITS_H

/* Base dimensions: length, mass, time, temperature, current. Angles are dimensionless. */
enum { BD_DIM_L, BD_DIM_M, BD_DIM_T, BD_DIM_K, BD_DIM_I, BD_NDIM };

/* A parsed unit: value_SI = value * scale + offset (offset nonzero only for degC / degF). */
typedef struct bd_unit {
  double scale;                 /* factor to SI */
  double offset;                /* affine offset to SI (temperatures) */
  signed char dim[BD_NDIM];     /* exponents of the base dimensions */
} bd_unit;

/* Deepest nesting of parentheses in a unit expression ("((m))" is 2): the parser recurses
 * once per level, so hostile text cannot exhaust the stack. */
#define BD_UNIT_MAX_DEPTH 32
#define BD_UNIT_TOO_DEEP (-2) /* bd_unit_parse: parentheses nested deeper than the limit */

/* Parse a unit expression such as "lbf/mph^2", "kg*m^2", "rpm/sqrt(N*m)", "g/kWh", "%".
 * "", "-" and "1" are dimensionless. Returns 0, -1 if the text is not a unit, or
 * BD_UNIT_TOO_DEEP when its parentheses nest deeper than BD_UNIT_MAX_DEPTH. */
int bd_unit_parse(const char *text, bd_unit *u);

/* Nonzero when a and b have the same dimensions. */
int bd_unit_same_dim(const bd_unit *a, const bd_unit *b);

/* Nonzero when u is dimensionless. */
int bd_unit_is_dimensionless(const bd_unit *u);

static inline double bd_unit_to_si(const bd_unit *u, double v) { return v * u->scale + u->offset; }
static inline double bd_unit_from_si(const bd_unit *u, double v) { return (v - u->offset) / u->scale; }

/* The SI form of u's dimensions, e.g. "kg*m^2/s^2"; writes at most n bytes. */
void bd_unit_si_name(const bd_unit *u, char *buf, int n);

/* Find a unit in a column header: "speed[mph]" or "speed_mph" / "fuel_g_per_s".
 * Writes the bare name (without the unit) to name (size n) and the unit. A header without a
 * recognisable unit gets a dimensionless unit and returns 0 with *has_unit = 0.
 * Returns -1 only when a bracketed unit "[...]" does not parse. */
int bd_unit_from_header(const char *header, char *name, int n, bd_unit *u, int *has_unit);

#endif
