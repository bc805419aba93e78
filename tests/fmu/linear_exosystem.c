/* @file linear_exosystem.c
 * Test FMU: the flagship's plant (scenarios/grid_luenberger.yaml), thesis
 * (4.1) with n_x = n_d = 4, B = I_4, no control input:
 *   x' = A x + d,   d' = S d + gamma,   y_i = [x_i; x_{i+1 mod 4}] + D d   (i = 1..4)
 * A, S, D are parameters (start values: the flagship's), gamma an input
 * (the plant node's process noise), y_i_1, y_i_2 outputs. */
#define MODEL_GUID "{6b1f8b8e-resbed-linear-exosystem-1}"
#define NVARS 69
#define NX 8
#define FAIL_VR 68
#ifndef CS_SUBSTEPS
#define CS_SUBSTEPS 10
#endif

enum { X = 0, DER = 8, GAMMA = 16, Y = 20, A_ = 28, S_ = 44, D_ = 60 };

static const unsigned STATE_VR[NX] = {0, 1, 2, 3, 4, 5, 6, 7};
static const unsigned DER_VR[NX] = {8, 9, 10, 11, 12, 13, 14, 15};
static const double START[NVARS] = {
    5, 5, 5, 5, 0.3, 0.3, 0.3, 0.3,                        /* x, d */
    0, 0, 0, 0, 0, 0, 0, 0,                                /* derivatives */
    0, 0, 0, 0,                                            /* gamma */
    0, 0, 0, 0, 0, 0, 0, 0,                                /* y */
    -0.837, 0.5427, 0, 0, -0.5427, -0.837, 0, 0,           /* A, row major */
    0, 0, -0.9851, 0, 0, 0, 0, -0.9556,
    1.5, 0, -3, 0, 0, -1.5, 0, 3,                          /* S */
    3, 0, -1.5, 0, -3, 0, 1.5, 0,
    0.24, 0.42, 0.16, 0.18, 0.22, 0.4, 0.16, 0.16,         /* D (2 x 4) */
    -1};                                                   /* fail_at_time */

static void compute(double* v) {
  for (int i = 0; i < 4; ++i) {
    double ax = 0.0, sd = 0.0;
    for (int j = 0; j < 4; ++j) {
      ax += v[A_ + 4 * i + j] * v[X + j];
      sd += v[S_ + 4 * i + j] * v[X + 4 + j];
    }
    v[DER + i] = ax + v[X + 4 + i];
    v[DER + 4 + i] = sd + v[GAMMA + i];
  }
  for (int i = 0; i < 4; ++i)
    for (int r = 0; r < 2; ++r) {
      double dd = 0.0;
      for (int c = 0; c < 4; ++c) dd += v[D_ + 4 * r + c] * v[X + 4 + c];
      v[Y + 2 * i + r] = v[X + (i + r) % 4] + dd;
    }
}

#include "test_fmu_framework.h"
