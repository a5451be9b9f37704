/* PDNN circuit core: the stiff integrator (RODAS4, a 4(3) L-stable Rosenbrock pair) that
 * pdnn_do_step_board uses where the explicit steps are stability-bound (model.c,
 * use_stiff).  One step of the transformed Rosenbrock scheme of pdnn_circuit.core.ode
 * (rosenbrock_step, tables PDNN_ROS_* of pdnn_constants.h) on the whole state, with a
 * finite-difference Jacobian of the model's right-hand side (exact between the limiters'
 * switchings of a hard-clip board, which is piecewise linear; when a few limiters switch,
 * updated by their rank from as many finite differences) and a dense blocked LU with partial
 * pivoting of I/(h gamma) - J, refactorised only when the step size or the Jacobian changes.
 * The work arrays live on the heap for one doStep (pdnn_stiff_new ... pdnn_stiff_free), so
 * nothing of them is in the model or in an FMU state. */
#ifndef PDNN_STIFF_H
#define PDNN_STIFF_H

#include "model.h"

typedef struct PdnnStiff PdnnStiff;
/* the model's right-hand side lambda dy/dt at y (model.c: rhs) */
typedef void (*PdnnRhsFn)(PdnnModel *m, const double *y, double *f);

/* whether the stiff integrator can take this board: no per-product multiplier lags and
 * at most PDNN_STIFF_MAX_STATES states (a dense n x n factorisation) */
int pdnn_stiff_fits(const PdnnModel *m);
/* work arrays for n states of a board of k neurons; NULL when out of memory */
PdnnStiff *pdnn_stiff_new(int n, int k);
void pdnn_stiff_free(PdnnStiff *w);
/* the state m->y moved (an accepted step, a new transient): the Jacobian is out of date */
void pdnn_stiff_moved(PdnnStiff *w);
/* One RODAS4 step of size h (units of lambda) from m->y, m->f = rhs(m->y): the new state
 * in m->ytmp; returns the RMS error norm in the integrator's weights (atol + rtol |y| on
 * the integrators, lag_sc on the lag states; <= 1: accept) */
double pdnn_stiff_step(PdnnModel *m, PdnnStiff *w, PdnnRhsFn rhs, double h, double rtol, double atol,
                       double lag_sc);
/* the next step after an accepted step of h whose controller proposes h_new: h itself
 * (its factorisation reused) while h <= h_new <= PDNN_STIFF_HOLD h, else h_new */
double pdnn_stiff_hold(const PdnnStiff *w, double h, double h_new);
/* factorisations, finite-difference Jacobians and rank-updated Jacobians so far (for the
 * step statistics) */
long pdnn_stiff_factorisations(const PdnnStiff *w);
long pdnn_stiff_jacobians(const PdnnStiff *w);
long pdnn_stiff_updates(const PdnnStiff *w);
/* the present Jacobian, n x n column-major (J[j n + i] = d f_i / d y_j) */
const double *pdnn_stiff_jacobian(const PdnnStiff *w);

#endif
