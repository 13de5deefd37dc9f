/* numpy default_rng: SeedSequence -> PCG64 -> random() (pcg64.h). */
#include "pcg64.h"

/* SeedSequence constants (numpy/random/bit_generator.pyx) */
#define INIT_A 0x43b0d7e5u
#define MULT_A 0x931e8875u
#define INIT_B 0x8b51f9ddu
#define MULT_B 0x58f38dedu
#define MIX_MULT_L 0xca01f9ddu
#define MIX_MULT_R 0x4973f715u
#define XSHIFT 16
#define POOL_SIZE 4
/* PCG_DEFAULT_MULTIPLIER_128 */
#define MULT_HI 2549297995355413924ULL
#define MULT_LO 4865540595714422341ULL

static uint32_t hashmix(uint32_t value, uint32_t *hash_const) {
    value ^= *hash_const;
    *hash_const *= MULT_A;
    value *= *hash_const;
    value ^= value >> XSHIFT;
    return value;
}

static uint32_t mix(uint32_t x, uint32_t y) {
    uint32_t result = MIX_MULT_L * x - MIX_MULT_R * y;
    result ^= result >> XSHIFT;
    return result;
}

/* SeedSequence(entropy).generate_state(n_words32) for entropy = the seed's 32-bit words */
static void seed_sequence_state(uint64_t seed, uint32_t *out, int n_words) {
    uint32_t entropy[2], pool[POOL_SIZE], hash_const = INIT_A;
    int n_entropy = 0, i, j;
    do {                                 /* _coerce_to_uint32_array: little-endian words */
        entropy[n_entropy++] = (uint32_t)(seed & 0xffffffffu);
        seed >>= 32;
    } while (seed);
    for (i = 0; i < POOL_SIZE; i++)      /* mix_entropy */
        pool[i] = hashmix(i < n_entropy ? entropy[i] : 0u, &hash_const);
    for (i = 0; i < POOL_SIZE; i++)
        for (j = 0; j < POOL_SIZE; j++)
            if (i != j) pool[j] = mix(pool[j], hashmix(pool[i], &hash_const));
    for (i = POOL_SIZE; i < n_entropy; i++)
        for (j = 0; j < POOL_SIZE; j++) pool[j] = mix(pool[j], hashmix(entropy[i], &hash_const));
    hash_const = INIT_B;                 /* generate_state */
    for (i = 0; i < n_words; i++) {
        uint32_t v = pool[i % POOL_SIZE];
        v ^= hash_const;
        hash_const *= MULT_B;
        v *= hash_const;
        v ^= v >> XSHIFT;
        out[i] = v;
    }
}

/* 64 x 64 -> 128 bit product (hi, lo) from 32-bit halves */
static void mul64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo) {
    uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    *lo = (mid << 32) | (p00 & 0xffffffffu);
    *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

static void step(CatPcg64 *g) {          /* state = state * MULT + inc (mod 2^128) */
    uint64_t hi, lo, s_hi = g->state_hi, s_lo = g->state_lo;
    mul64(s_lo, MULT_LO, &hi, &lo);
    hi += s_lo * MULT_HI + s_hi * MULT_LO;
    lo += g->inc_lo;
    hi += g->inc_hi + (lo < g->inc_lo);
    g->state_hi = hi;
    g->state_lo = lo;
}

void cat_pcg64_seed(CatPcg64 *g, uint64_t seed) {
    uint32_t w[8];
    uint64_t v[4], s_lo;
    int i;
    seed_sequence_state(seed, w, 8);
    for (i = 0; i < 4; i++) v[i] = (uint64_t)w[2 * i] | ((uint64_t)w[2 * i + 1] << 32);
    /* pcg64_set_seed: seed = (v0 high, v1 low), initseq = (v2 high, v3 low);
     * pcg_setseq_128_srandom_r: inc = initseq << 1 | 1, state = 0, step, state += seed, step */
    g->inc_hi = (v[2] << 1) | (v[3] >> 63);
    g->inc_lo = (v[3] << 1) | 1u;
    g->state_hi = g->state_lo = 0;
    step(g);
    s_lo = g->state_lo + v[1];
    g->state_hi += v[0] + (s_lo < v[1]);
    g->state_lo = s_lo;
    step(g);
}

uint64_t cat_pcg64_next64(CatPcg64 *g) {    /* step, then XSL-RR of the new state */
    uint64_t x;
    unsigned rot;
    step(g);
    x = g->state_hi ^ g->state_lo;
    rot = (unsigned)(g->state_hi >> 58);
    return (x >> rot) | (x << ((64u - rot) & 63u));
}

double cat_pcg64_random(CatPcg64 *g) {
    return (double)(cat_pcg64_next64(g) >> 11) * (1.0 / 9007199254740992.0);
}
