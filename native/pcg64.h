/* numpy's default_rng in C: SeedSequence (numpy/random/bit_generator.pyx) feeding PCG64
 * (numpy/random/src/pcg64: 128-bit LCG, XSL-RR output) and Generator.random()
 * ((next_uint64 >> 11) * 2^-53).  The 128-bit arithmetic is written with 64-bit halves so that
 * gcc and mingw-w64 give the same stream.  Same seed, same numbers as
 * numpy.random.default_rng(seed).random() (tests/test_native_sea.py, many seeds). */
#ifndef CATAMARAN_PCG64_H
#define CATAMARAN_PCG64_H

#include <stdint.h>

typedef struct { uint64_t state_hi, state_lo, inc_hi, inc_lo; } CatPcg64;

/* default_rng(seed) for a non-negative integer seed < 2^63 */
void cat_pcg64_seed(CatPcg64 *g, uint64_t seed);
uint64_t cat_pcg64_next64(CatPcg64 *g);
double cat_pcg64_random(CatPcg64 *g);          /* Generator.random(): [0, 1) */

#endif
