/* PDNN circuit core, profiling build only (pdnn_circuit.native.kernel, profile=True, which
 * compiles this file with -DPDNN_PROFILE in place of stiff.c): the stiff integrator of
 * stiff.c with counters of its parts, their thread CPU time and their monotonic time
 * (clock_gettime).  The counters' names and order are pdnn_profile.h's, generated from
 * pdnn_circuit.native.constants.PROFILE_COUNTERS; per counter three doubles (the count,
 * for update_rank the ranks added; CPU seconds; wall seconds).  They are per thread (a
 * ctypes call runs in its caller's thread), summed since the thread's last
 * pdnn_profile_reset.  Times are inclusive: a Jacobian's or a rank update's rhs evaluations
 * count in it and in rhs (rhs_jacobian: those of them).  Each timed event costs four clock
 * readings (six for an rhs in a Jacobian; tens to hundreds of ns each), which inflates the
 * cheap parts' times at small k; the counts are exact. */
#ifndef PDNN_PROFILE
#error "profile.c is the profiling build's (-DPDNN_PROFILE)"
#endif
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <time.h>

#define PDNN_STIFF_TABLES /* as stiff.c: pdnn_constants.h is included once, here */
#include "stiff.h"
#include "pdnn_profile.h"

typedef struct {
    struct timespec cpu, wall;
} PdnnProfTimer;

static __thread double pdnn_prof[PDNN_PROF_COUNT][PDNN_PROF_FIELDS];
static __thread int pdnn_prof_in_jacobian;  /* inside a Jacobian or a rank update */
static __thread PdnnRhsFn pdnn_prof_rhs_fn; /* the model's rhs, which prof_rhs calls */

static void pdnn_prof_start(PdnnProfTimer *t)
{
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t->cpu);
    clock_gettime(CLOCK_MONOTONIC, &t->wall);
}

static double pdnn_prof_seconds(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + (double)(b->tv_nsec - a->tv_nsec) * 1e-9;
}

static void pdnn_prof_stop(int c, const PdnnProfTimer *t)
{
    PdnnProfTimer e;
    pdnn_prof_start(&e);
    pdnn_prof[c][PDNN_PROF_FIELD_COUNT] += 1.0;
    pdnn_prof[c][PDNN_PROF_FIELD_CPU] += pdnn_prof_seconds(&t->cpu, &e.cpu);
    pdnn_prof[c][PDNN_PROF_FIELD_WALL] += pdnn_prof_seconds(&t->wall, &e.wall);
}

static void pdnn_prof_add(int c, double count) { pdnn_prof[c][PDNN_PROF_FIELD_COUNT] += count; }

/* the right-hand side the stiff integrator calls in the profiling build: the model's, timed */
static void prof_rhs(PdnnModel *m, const double *y, double *f)
{
    PdnnProfTimer t;
    const int in_jac = pdnn_prof_in_jacobian;
    pdnn_prof_start(&t);
    pdnn_prof_rhs_fn(m, y, f);
    pdnn_prof_stop(PDNN_PROF_RHS, &t);
    if (in_jac) pdnn_prof_stop(PDNN_PROF_RHS_JACOBIAN, &t);
}

/* stiff.c, copied by kernel.py with profile.h included before pdnn_stiff_step: its
 * pdnn_stiff_step is pdnn_prof_stiff_step_body here */
#include "stiff_profiled.c"
#undef pdnn_stiff_step

double pdnn_stiff_step(PdnnModel *m, PdnnStiff *w, PdnnRhsFn rhs, double h, double rtol, double atol,
                       double lag_sc)
{
    PdnnProfTimer t;
    double err;
    pdnn_prof_start(&t);
    pdnn_prof_rhs_fn = rhs;
    err = pdnn_prof_stiff_step_body(m, w, prof_rhs, h, rtol, atol, lag_sc);
    pdnn_prof_stop(PDNN_PROF_STIFF, &t);
    return err;
}

/* the counters of this thread, PDNN_PROF_COUNT x PDNN_PROF_FIELDS doubles in the order of
 * pdnn_profile.h (counter by counter), into out (at most n of them); returns how many there are */
int pdnn_profile_read(double *out, int n)
{
    int i;
    for (i = 0; i < n && i < PDNN_PROF_COUNT * PDNN_PROF_FIELDS; i++)
        out[i] = pdnn_prof[i / PDNN_PROF_FIELDS][i % PDNN_PROF_FIELDS];
    return PDNN_PROF_COUNT * PDNN_PROF_FIELDS;
}

/* zero the counters of this thread */
void pdnn_profile_reset(void)
{
    int i, j;
    for (i = 0; i < PDNN_PROF_COUNT; i++)
        for (j = 0; j < PDNN_PROF_FIELDS; j++) pdnn_prof[i][j] = 0.0;
}
