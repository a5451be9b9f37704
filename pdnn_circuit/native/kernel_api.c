/* ctypes API of the PDNN circuit core (pdnn_circuit.native.kernel): the model.c of the FMUs,
 * compiled once for every board: the structure (sizes, masks), the boards' unit draws xi,
 * the parameters and the inputs come from the caller.  No FMI state machine:
 * Python checks the call order; every computation is in model.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

typedef struct {
    PdnnBoard b;
    PdnnModel m;
    PdnnXi xi;
} Kernel;

void pdnn_k_state(const void *hv, double *y, double *out);

int pdnn_k_info(int *nxi_per_kk, int *nxi_per_k, int *npar)
{
    *nxi_per_kk = (PDNN_NXI(2) - 2 * PDNN_NXI(1)) / 2; /* PDNN_NXI(k) = a k^2 + b k */
    *nxi_per_k = PDNN_NXI(1) - *nxi_per_kk;
    *npar = P_NPAR;
    return (int)sizeof(PdnnModel);
}

/* A kernel of the structure given: k neurons, n primal variables, the multiplier masks
 * (k x k, row-major, 0/1), which neurons have Sigma1 / Sigma4 (k), the summer input counts
 * (PDNN_NROLES x k).  NULL when out of memory or a size is out of range (message in msg). */
void *pdnn_k_new(int k, int n, const unsigned char *maskA, const unsigned char *maskB, const unsigned char *hasMd,
                 const unsigned char *hasMTe, const double *n_inputs, char *msg, int len)
{
    Kernel *h = (Kernel *)calloc(1, sizeof(Kernel));
    size_t kk;
    if (!h) {
        snprintf(msg, (size_t)len, "out of memory");
        return NULL;
    }
    if (pdnn_board_alloc(&h->b, k, n, msg, len) != PDNN_OK) {
        free(h);
        return NULL;
    }
    kk = (size_t)k * (size_t)k;
    memcpy(h->b.maskA, maskA, kk);
    memcpy(h->b.maskB, maskB, kk);
    memcpy(h->b.hasMd, hasMd, (size_t)k);
    memcpy(h->b.hasMTe, hasMTe, (size_t)k);
    memcpy(h->b.n_inputs, n_inputs, sizeof(double) * PDNN_NROLES * (size_t)k);
    pdnn_board_finish(&h->b);
    if (pdnn_model_init(&h->m, &h->b, msg, len) != PDNN_OK) {
        pdnn_board_free(&h->b);
        free(h);
        return NULL;
    }
    return h;
}

void pdnn_k_free(void *hv)
{
    Kernel *h = (Kernel *)hv;
    if (!h) return;
    pdnn_model_free(&h->m);
    pdnn_board_free(&h->b);
    free(h);
}

/* parameters (P_NPAR, model.h order) and the step budget; checked */
int pdnn_k_set_parameters(void *hv, const double *par, int max_steps, char *msg, int len)
{
    Kernel *h = (Kernel *)hv;
    int i;
    for (i = 0; i < P_NPAR; i++)
        if (pdnn_set_parameter(&h->m, i, par[i], msg, len) != PDNN_OK) return PDNN_ERROR;
    h->m.max_steps = max_steps;
    return pdnn_check_parameters(&h->m, msg, len);
}

/* the board: PDNN_NXI(k) unit draws (PdnnXi order); the caller keeps the array alive */
void pdnn_k_set_board(void *hv, const double *xi)
{
    Kernel *h = (Kernel *)hv;
    pdnn_xi_from_flat(&h->xi, xi, h->m.k);
    h->m.inputs_changed = 1; /* reprogram the component values at the next step */
}

/* all inputs at once: M (k x k row-major), p, lo, hi (|x| >= 1e30: infinite) */
int pdnn_k_set_inputs(void *hv, const double *in, char *msg, int len)
{
    Kernel *h = (Kernel *)hv;
    unsigned i;
    for (i = 0; i < PDNN_NIN(h->m.k); i++)
        if (pdnn_set_input(&h->m, i, in[i], msg, len) != PDNN_OK) return PDNN_ERROR;
    return PDNN_OK;
}

/* discharge: the next step starts from d = 0 (as the first doStep of an FMU) */
void pdnn_k_discharge(void *hv)
{
    Kernel *h = (Kernel *)hv;
    h->m.started = 0;
    h->m.inputs_changed = 1;
}

int pdnn_k_step(void *hv, double H, char *msg, int len)
{
    Kernel *h = (Kernel *)hv;
    return pdnn_do_step_board(&h->m, &h->xi, H, msg, len);
}

/* Engine calls (pdnn_circuit.native.engine): start a transient on the board set by
 * pdnn_k_set_board from y0 (pdnn_k_info's layout, ns states; NULL: d = 0, lags at rest) ... */
int pdnn_k_start(void *hv, const double *y0, char *msg, int len)
{
    Kernel *h = (Kernel *)hv;
    return pdnn_start(&h->m, &h->xi, y0, msg, len);
}

/* ... advance it H seconds (flags: PDNN_ADVANCE_RUN_ON to run on through quiescence) with a
 * step budget of max_steps for this call; *t_state: the time of the state afterwards ... */
int pdnn_k_advance(void *hv, double H, int flags, int max_steps, double *t_state, char *msg, int len)
{
    Kernel *h = (Kernel *)hv;
    h->m.max_steps = max_steps;
    return pdnn_advance(&h->m, &h->xi, H, flags, t_state, msg, len);
}

/* ... or advance it through n communication points in one call, each exactly as one
 * pdnn_k_advance (so the steps are the same as n calls of it): without
 * PDNN_ADVANCE_ONE_STEP in flags point i is the requested time t_req[i] (s, increasing;
 * H = t_req[i] - t_req[i - 1], t_req[-1] = t_from); with it, point i is one accepted step
 * towards t_req[0] (H = t_req[0] - the time of the state).  Before each point the step
 * budget left is max_steps minus the attempts since creation.  After each point: t_out[i]
 * (the time of the state, s), y_out[i * ny ...] (the first ny states, V) and
 * o_out[i * PDNN_KSTATE_COUNT ...] (pdnn_k_state's out).  *n_done: the points done.
 * Returns PDNN_OK (all n done), PDNN_ERROR (point *n_done - 1 failed; message in msg; its
 * state recorded), PDNN_K_BUDGET (the budget was spent before point *n_done, not advanced),
 * PDNN_K_SETTLED (quiescent at point *n_done - 1, without PDNN_ADVANCE_RUN_ON) or
 * PDNN_K_REACHED (the time of point *n_done - 1 is >= t_stop). */

int pdnn_k_advance_points(void *hv, const double *t_req, double t_from, int n, int flags, int max_steps,
                          double t_stop, int ny, double *t_out, double *y_out, double *o_out, int *n_done, char *msg,
                          int len)
{
    Kernel *h = (Kernel *)hv;
    const int one = flags & PDNN_ADVANCE_ONE_STEP;
    double t_prev = t_from, ts = t_from;
    int i, r = PDNN_OK;
    *n_done = 0;
    for (i = 0; i < n; i++) {
        const long left = (long)max_steps - h->m.steps;
        double H;
        if (left <= 0) return PDNN_K_BUDGET;
        H = one ? t_req[0] - ts : t_req[i] - t_prev;
        h->m.max_steps = (int)left;
        r = pdnn_advance(&h->m, &h->xi, H, flags, &ts, msg, len);
        if (!one) t_prev = t_req[i];
        t_out[i] = ts;
        pdnn_k_state(h, NULL, o_out + (size_t)i * PDNN_KSTATE_COUNT);
        memcpy(y_out + (size_t)i * (size_t)ny, h->m.y, sizeof(double) * (size_t)ny);
        *n_done = i + 1;
        if (r != PDNN_OK) return PDNN_ERROR;
        if (!(flags & PDNN_ADVANCE_RUN_ON) && h->m.settled) return PDNN_K_SETTLED;
        if (ts >= t_stop) return PDNN_K_REACHED;
    }
    return PDNN_OK;
}

/* ... and read it: y (ns states, volts) and out[PDNN_KSTATE_*] (KERNEL_STATE_OUTPUTS) = ns,
 * quiescence ||lambda dd/dt||_2 at the state (V), accepted steps of the transient, step
 * attempts since creation, settled, settle time (s, since the start; NaN when not settled) */
void pdnn_k_state(const void *hv, double *y, double *out)
{
    const Kernel *h = (const Kernel *)hv;
    if (y) memcpy(y, h->m.y, sizeof(double) * (size_t)h->m.ns);
    out[PDNN_KSTATE_N_STATES] = (double)h->m.ns;
    out[PDNN_KSTATE_Q] = h->m.q_last;
    out[PDNN_KSTATE_ACCEPTED] = (double)(h->m.rate_count - 1);
    out[PDNN_KSTATE_ATTEMPTS] = (double)h->m.steps;
    out[PDNN_KSTATE_SETTLED] = h->m.settled ? 1.0 : 0.0;
    out[PDNN_KSTATE_SETTLE_TIME] = h->m.settled ? h->m.settle_time : NAN;
}

/* ... and the (t, quiescence) points of the transient at its accepted steps (s since the
 * start, V; every rate_stride-th once more than PDNN_RATE_BUF were taken): copies at most
 * n_max, returns their number */
int pdnn_k_rate_points(const void *hv, double *t, double *q, int n_max)
{
    const Kernel *h = (const Kernel *)hv;
    int n = h->m.rate_n < n_max ? h->m.rate_n : n_max;
    memcpy(t, h->m.rate_t, sizeof(double) * (size_t)n);
    memcpy(q, h->m.rate_q, sizeof(double) * (size_t)n);
    return n;
}

/* d (k, problem units) and out (PDNN_KOUT_COUNT): residual, settle_time, settled,
 * convergence_rate, steps, t (pdnn_constants.h, pdnn_circuit.native.constants.KERNEL_OUTPUTS) */
void pdnn_k_outputs(const void *hv, double *d, double *out)
{
    const Kernel *h = (const Kernel *)hv;
    int i;
    for (i = 0; i < h->m.k; i++) d[i] = pdnn_output_d(&h->m, i);
    out[PDNN_KOUT_RESIDUAL] = pdnn_residual(&h->m);
    out[PDNN_KOUT_SETTLE_TIME] = pdnn_settle_time(&h->m);
    out[PDNN_KOUT_SETTLED] = (h->m.started && h->m.settled) ? 1.0 : 0.0;
    out[PDNN_KOUT_CONVERGENCE_RATE] = pdnn_convergence_rate(&h->m);
    out[PDNN_KOUT_STEPS] = (double)h->m.steps;
    out[PDNN_KOUT_T] = h->m.t;
}

/* B boards (xi: B x PDNN_NXI(k)), each discharged, programmed with the same inputs and run for
 * H seconds (it stops integrating once quiescent), on the structure of kernel hv (whose
 * own state is not touched).  Per board: d (B x k), settle time (NaN: not settled), steps and
 * status (0 ok, 1 error: its message is in msg).  Boards first .. first + count - 1 only, so
 * that callers can split a batch between threads.  Returns the number of boards in error, -1
 * when out of memory, -2 when the parameters or the inputs are refused (message in msg). */
int pdnn_k_batch(const void *hv, const double *par, int max_steps, const double *in, const double *xi, int first,
                 int count, double H, double *d, double *settle, double *steps, int *status, char *msg, int len)
{
    const Kernel *base = (const Kernel *)hv;
    Kernel *h = (Kernel *)calloc(1, sizeof(Kernel));
    int b, i, bad = 0;
    const int k = base->m.k;
    if (!h) return -1;
    if (pdnn_model_init(&h->m, &base->b, msg, len) != PDNN_OK) {
        free(h);
        return -1;
    }
    for (b = first; b < first + count; b++) {
        pdnn_defaults(&h->m);
        status[b] = 0;
        if (pdnn_k_set_parameters(h, par, max_steps, msg, len) != PDNN_OK
            || pdnn_k_set_inputs(h, in, msg, len) != PDNN_OK) {
            pdnn_model_free(&h->m);
            free(h);
            return -2;
        }
        pdnn_xi_from_flat(&h->xi, xi + (size_t)b * PDNN_NXI((size_t)k), k);
        if (pdnn_do_step_board(&h->m, &h->xi, H, msg, len) != PDNN_OK) {
            status[b] = 1;
            bad++;
        }
        for (i = 0; i < k; i++) d[(size_t)b * k + i] = pdnn_output_d(&h->m, i);
        settle[b] = (h->m.started && h->m.settled) ? h->m.settle_time : NAN;
        steps[b] = (double)h->m.steps;
    }
    pdnn_model_free(&h->m);
    free(h);
    return bad;
}
