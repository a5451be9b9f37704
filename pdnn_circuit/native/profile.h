/* PDNN circuit core, profiling build only (pdnn_circuit.native.kernel, profile=True): the
 * timed wrappers of the stiff integrator's parts.  The profiling build compiles profile.c,
 * which includes a copy of stiff.c with this file included just before pdnn_stiff_step
 * (kernel.py inserts the line), so that the wrappers see stiff.c's static functions and the
 * macros at the end send pdnn_stiff_step's calls through them.  stiff.c itself is not
 * changed: the normal kernels and the FMUs are built from the same text as without
 * profiling, and the profiling build runs the same arithmetic in the same order. */
#ifndef PDNN_PROFILE_H
#define PDNN_PROFILE_H

static void prof_jacobian(PdnnModel *m, PdnnStiff *w, PdnnRhsFn rhs)
{
    PdnnProfTimer t;
    pdnn_prof_start(&t);
    pdnn_prof_in_jacobian++;
    jacobian(m, w, rhs);
    pdnn_prof_in_jacobian--;
    pdnn_prof_stop(PDNN_PROF_JACOBIAN, &t);
}

static int prof_rank_update(PdnnModel *m, PdnnStiff *w, PdnnRhsFn rhs, int r)
{
    PdnnProfTimer t;
    int ok;
    pdnn_prof_start(&t);
    pdnn_prof_in_jacobian++;
    ok = rank_update(m, w, rhs, r);
    pdnn_prof_in_jacobian--;
    pdnn_prof_stop(PDNN_PROF_UPDATE, &t);
    pdnn_prof_add(PDNN_PROF_UPDATE_RANK, r);
    return ok;
}

static void prof_factorise(PdnnStiff *w, double h)
{
    PdnnProfTimer t;
    pdnn_prof_start(&t);
    factorise(w, h);
    pdnn_prof_stop(PDNN_PROF_LU, &t);
}

static void prof_solve(const PdnnStiff *w, const double *restrict b, double *restrict x)
{
    PdnnProfTimer t;
    pdnn_prof_start(&t);
    solve(w, b, x);
    pdnn_prof_stop(PDNN_PROF_SOLVE, &t);
}

#define jacobian prof_jacobian
#define rank_update prof_rank_update
#define factorise prof_factorise
#define solve prof_solve
#define pdnn_stiff_step pdnn_prof_stiff_step_body /* profile.c wraps it */

#endif
