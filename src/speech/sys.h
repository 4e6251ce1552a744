/* What bindgen reads for the speech layer: Debian's PocketSphinx 0.8+5prealpha
 * and the parts of SphinxBase its API hands out. */
#include <pocketsphinx.h>
#include <ps_lattice.h>
#include <cmd_ln.h>
#include <err.h>
#include <logmath.h>
