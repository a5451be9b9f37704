/* PDNN circuit core: see model.h.  Mirrors pdnn_circuit/circuit/emulator.py (CircuitModel) and
 * pdnn_circuit/core/ode.py (integrate) line by line; keep the two in step.  Every number it
 * shares with them comes from the generated pdnn_constants.h (pdnn_circuit.native.constants).
 * Boards without lags run Dormand-Prince 5(4); with lags (summer, multiplier or integrator
 * op-amp poles, limiter recovery), the IMEX pair ARK5(4)8L[2]SA (lags implicit, each
 * implicit stage solved exactly along the feed-forward chain of lags, chain()). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PDNN_MODEL_TABLES /* pdnn_constants.h: the tableaus too */
#include "model.h"
#include "stiff.h"

/* the number of neurons in the functions below: the model's m->k, read once per function
 * (K_LOCAL); or, in a build specialised for one size (-DPDNN_FIXED_K=k: the ctypes kernel,
 * the FMU binaries), that constant, which lets the compiler unroll and vectorise the short
 * loops of a small board (pdnn_model_init refuses a board of another k) */
#ifdef PDNN_FIXED_K
#define K PDNN_FIXED_K
#else
#define K k_
#endif
#define K_LOCAL const int k_ = m->k; (void)k_
#define KK (K * K)
#define NET(role) ((role) * K)        /* offset of a role's k nets (w_nets, tau, n_inputs) */
#define POLE(role) ((1 + (role)) * K) /* offset of a role's k pole states (after the integrators) */

static double inf_if_big(double x) { return fabs(x) >= PDNN_BIG ? (x > 0 ? INFINITY : -INFINITY) : x; }
static double sat(double x, double rail) { return x > rail ? rail : (x < -rail ? -rail : x); }
static double softplus(double z) { return (z > 0 ? z : 0.0) + log1p(exp(-fabs(z))); }

/* ---------------------------------------------------------------- the board */
int pdnn_board_alloc(PdnnBoard *b, int k, int n, char *msg, int len)
{
    size_t kk, nd, ni, nc, i;
    double *d;
    int *ip;
    unsigned char *c;
    memset(b, 0, sizeof(*b));
    if (k < 1 || k > PDNN_K_MAX || n < 0 || n > k) {
        snprintf(msg, (size_t)len, "board size k = %d, n = %d out of range (1 <= k <= %d, 0 <= n <= k)", k, n,
                 PDNN_K_MAX);
        return PDNN_ERROR;
    }
    kk = (size_t)k * (size_t)k;
    nd = (size_t)PDNN_NROLES * k + PDNN_NXI((size_t)k) + kk + 3 * (size_t)k; /* n_inputs, xi, M0, p0, lo0, hi0 */
    ni = 2 * ((size_t)k + 1 + kk);
    nc = 2 * kk + 2 * (size_t)k;
    b->block = calloc(1, nd * sizeof(double) + ni * sizeof(int) + nc);
    if (!b->block) {
        snprintf(msg, (size_t)len, "out of memory (the board of k = %d)", k);
        return PDNN_ERROR;
    }
    d = (double *)b->block;
    b->n_inputs = d; d += (size_t)PDNN_NROLES * k;
    b->xi = d; d += PDNN_NXI((size_t)k);
    b->M0 = d; d += kk;
    b->p0 = d; d += k;
    b->lo0 = d; d += k;
    b->hi0 = d; d += k;
    ip = (int *)d;
    b->maskA_ptr = ip; ip += k + 1;
    b->maskA_col = ip; ip += kk;
    b->maskB_ptr = ip; ip += k + 1;
    b->maskB_col = ip; ip += kk;
    c = (unsigned char *)ip;
    b->maskA = c; c += kk;
    b->maskB = c; c += kk;
    b->hasMd = c; c += k;
    b->hasMTe = c;
    for (i = 0; i < (size_t)k; i++) {
        b->lo0[i] = -PDNN_BIG;
        b->hi0[i] = PDNN_BIG;
    }
    b->k = k;
    b->n = n;
    b->seed = -1;
    pdnn_board_finish(b);
    return PDNN_OK;
}

void pdnn_board_finish(PdnnBoard *b)
{
    int i, j, which, k = b->k;
    for (which = 0; which < 2; which++) {
        const unsigned char *mask = which ? b->maskB : b->maskA;
        int *ptr = which ? b->maskB_ptr : b->maskA_ptr, *col = which ? b->maskB_col : b->maskA_col;
        ptr[0] = 0;
        for (i = 0; i < k; i++) {
            ptr[i + 1] = ptr[i];
            for (j = 0; j < k; j++)
                if (mask[i * k + j]) col[ptr[i + 1]++] = j;
        }
        if (which) b->nnzB = ptr[k];
        else b->nnzA = ptr[k];
    }
}

void pdnn_board_free(PdnnBoard *b)
{
    free(b->block);
    memset(b, 0, sizeof(*b));
}

/* ---------------------------------------------------------------- the model's arrays */
/* Point the arrays into d (doubles) and ip (ints) where given, and count them: the saved
 * doubles (M ... f) and ints (nzA_ptr ... nzB_col) first, then the scratch. */
static void layout(PdnnModel *m, double *d, int *ip)
{
    const size_t k = (size_t)m->k, kk = k * k, ns = (size_t)m->ns_max, nl = ns - k;
    size_t od = 0, oi = 0;
    int st;
#define TAKE_D(field, count) { if (d) m->field = d + od; od += (count); }
#define TAKE_I(field, count) { if (ip) m->field = ip + oi; oi += (count); }
    TAKE_D(M, kk) TAKE_D(p, k) TAKE_D(lo, k) TAKE_D(hi, k)
    TAKE_D(MA, kk) TAKE_D(GA, kk) TAKE_D(gsA, kk) TAKE_D(omA, kk) TAKE_D(cA, k) TAKE_D(maxMA, k)
    TAKE_D(MB, kk) TAKE_D(GB, kk) TAKE_D(gsB, kk) TAKE_D(omB, kk) TAKE_D(cB, k) TAKE_D(maxMB, k)
    TAKE_D(nzA_G, kk) TAKE_D(nzB_G, kk)
    TAKE_D(o1, k) TAKE_D(g2, PDNN_XI_COLS_G2 * k) TAKE_D(o2, k) TAKE_D(g3, PDNN_XI_COLS_G3 * k) TAKE_D(o3, k)
    TAKE_D(o4, k) TAKE_D(g5, PDNN_XI_COLS_G5 * k) TAKE_D(o5, k)
    TAKE_D(p_v, k) TAKE_D(lo_v, k) TAKE_D(hi_v, k) TAKE_D(lam_ratio, k) TAKE_D(oI, k)
    TAKE_D(tau, nl) TAKE_D(y, ns) TAKE_D(f, ns)
    m->n_saved_doubles = od;
    TAKE_I(nzA_ptr, k + 1) TAKE_I(nzA_col, kk) TAKE_I(nzB_ptr, k + 1) TAKE_I(nzB_col, kk)
    m->n_saved_ints = oi;
    for (st = 0; st < PDNN_ARK_STAGES; st++) TAKE_D(stage[st], ns)
    TAKE_D(ytmp, ns) TAKE_D(w_Y, ns) TAKE_D(w_ev, ns) TAKE_D(w_lag, nl) TAKE_D(w_nets, (size_t)PDNN_NROLES * k)
    TAKE_D(w_tg, k) TAKE_D(w_xin, k) TAKE_D(w_pow, 3 * k) TAKE_D(w_Mval, kk)
    TAKE_I(w_Mptr, k + 1) TAKE_I(w_Mcol, kk)
    m->n_doubles = od;
    m->n_ints = oi;
#undef TAKE_D
#undef TAKE_I
}

/* the largest state of a board: the integrators, every lag, per-product multiplier lags */
static int ns_max_of(const PdnnBoard *b)
{
    int k = b->k;
    return (1 + PDNN_NROLES + 2) * k + (b->nnzA > k ? b->nnzA : k) + (b->nnzB > k ? b->nnzB : k);
}

int pdnn_model_init(PdnnModel *m, const PdnnBoard *b, char *msg, int len)
{
    memset(m, 0, sizeof(*m));
#ifdef PDNN_FIXED_K
    if (b->k != PDNN_FIXED_K) {
        snprintf(msg, (size_t)len, "the board has k = %d neurons; this binary is built for k = %d", b->k,
                 PDNN_FIXED_K);
        return PDNN_ERROR;
    }
#endif
    m->bd = b;
    m->k = b->k;
    m->n = b->n;
    m->ns_max = ns_max_of(b);
    layout(m, NULL, NULL);
    m->block = calloc(1, m->n_doubles * sizeof(double) + m->n_ints * sizeof(int));
    if (!m->block) {
        snprintf(msg, (size_t)len, "out of memory (%lu bytes for the model of k = %d)",
                 (unsigned long)(m->n_doubles * sizeof(double) + m->n_ints * sizeof(int)), m->k);
        return PDNN_ERROR;
    }
    layout(m, (double *)m->block, (int *)((double *)m->block + m->n_doubles));
    pdnn_defaults(m);
    return PDNN_OK;
}

void pdnn_model_free(PdnnModel *m)
{
    free(m->block);
    m->block = NULL;
}

#define SCALARS_AT offsetof(PdnnModel, k)
#define SCALARS_SIZE (sizeof(PdnnModel) - SCALARS_AT)

void pdnn_defaults(PdnnModel *m)
{
    K_LOCAL;
    const PdnnBoard *b = m->bd;
    int i, k = m->k, n = m->n, ns_max = m->ns_max;
    /* the scalars and the saved arrays (the scratch arrays are written before they are
     * read, and they are most of the model's bytes) */
    memset((char *)m + SCALARS_AT, 0, SCALARS_SIZE);
    m->k = k;
    m->n = n;
    m->ns_max = ns_max;
    memset(m->M, 0, m->n_saved_doubles * sizeof(double));
    memset(m->nzA_ptr, 0, m->n_saved_ints * sizeof(int));
    for (i = 0; i < P_NPAR; i++) m->par[i] = b->par0[i];
    m->max_steps = PDNN_MAX_STEPS0;
    /* the board's start values (the kernel's board: the empty problem, d = 0 on R^k) */
    memcpy(m->M, b->M0, sizeof(double) * (size_t)KK);
    memcpy(m->p, b->p0, sizeof(double) * (size_t)K);
    memcpy(m->lo, b->lo0, sizeof(double) * (size_t)K);
    memcpy(m->hi, b->hi0, sizeof(double) * (size_t)K);
    m->rate_stride = 1;
    m->inputs_changed = 1;
}

int pdnn_check_parameters(const PdnnModel *m, char *msg, int len)
{
    K_LOCAL;
    static const char *names[P_NPAR] = PDNN_PARAMETER_NAMES;
    char whybuf[96];
    int i;
    for (i = 0; i < P_NPAR; i++) {
        double v = m->par[i];
        const char *why = NULL;
        if (isnan(v)) why = "is NaN";
        else switch (i) {
        case P_LAMBDA: case P_KAPPA: case P_TOL:
            if (!(v > 0 && v < PDNN_BIG)) why = "must be finite and > 0";
            break;
        case P_INT_DC_GAIN: case P_SLEW_RATE: case P_GBW: case P_RAIL: case P_INT_GBW: case P_MUL_RANGE:
        case P_MUL_INPUT_RANGE: case P_MUL_BANDWIDTH: case P_MUL_SLEW_RATE:
            if (!(v > 0)) why = "must be > 0 (>= 1e30 means ideal, infinite)";
            break;
        case P_MUL_BITS:
            if (!(v > 0)) why = "must be > 0 (>= 1e30 means exact weights)";
            else if (v < PDNN_BIG && !(v == floor(v) && v >= 2 && v <= PDNN_MUL_MAX_BITS)) {
                snprintf(whybuf, sizeof(whybuf), "must be a whole number of bits in [2, %d] or >= 1e30 "
                         "(exact weights)", PDNN_MUL_MAX_BITS);
                why = whybuf;
            } else if (v < PDNN_BIG && !(m->par[P_MUL_RANGE] < PDNN_BIG))
                why = "quantised weights need a finite mul_range (the full scale the bits divide)";
            break;
        case P_INTEGRATOR:
            if (!(v == PDNN_INTEGRATOR_AUTO || v == PDNN_INTEGRATOR_EXPLICIT || v == PDNN_INTEGRATOR_STIFF))
                why = "must be 0 (auto), 1 (explicit) or 2 (stiff)";
            break;
        case P_LAM_TOL: case P_SUM_GAIN_TOL: case P_MUL_GAIN_TOL:
            if (!(v >= 0 && v < 1)) why = "a relative tolerance must be in [0, 1)";
            break;
        default:
            if (!(v >= 0 && v < PDNN_BIG)) why = "must be finite and >= 0";
        }
        if (why) {
            snprintf(msg, (size_t)len, "parameter %s = %g: %s", names[i], v, why);
            return PDNN_ERROR;
        }
    }
    if (m->par[P_MUL_SLEW_RATE] < PDNN_BIG && !(m->par[P_MUL_BANDWIDTH] < PDNN_BIG)) {
        snprintf(msg, (size_t)len, "parameter mul_slew_rate = %g: a slew-rate limit acts on the multiplier's "
                 "output pole; give a finite mul_bandwidth too", m->par[P_MUL_SLEW_RATE]);
        return PDNN_ERROR;
    }
    if (m->max_steps < 1) {
        snprintf(msg, (size_t)len, "parameter max_steps = %d: must be >= 1", m->max_steps);
        return PDNN_ERROR;
    }
    for (i = 0; i < KK; i++) /* inputs set before the range was */
        if (pdnn_check_input_range(m, (unsigned)i, m->M[i], msg, len) != PDNN_OK) return PDNN_ERROR;
    return PDNN_OK;
}

/* "M[i,j]", "p[i]", "lo[i]" or "hi[i]" of a flat input index (1-based, as in the FMUs) */
static void input_name(int k, unsigned idx, char *buf, size_t len)
{
    if (idx < VR_P(k)) snprintf(buf, len, "M[%u,%u]", idx / (unsigned)k + 1, idx % (unsigned)k + 1);
    else if (idx < VR_LO(k)) snprintf(buf, len, "p[%u]", idx - VR_P(k) + 1);
    else if (idx < VR_HI(k)) snprintf(buf, len, "lo[%u]", idx - VR_LO(k) + 1);
    else snprintf(buf, len, "hi[%u]", idx - VR_HI(k) + 1);
}

int pdnn_check_input(int k, unsigned idx, double v, char *msg, int len)
{
    char name[48];
    const char *why = NULL;
    if (idx >= PDNN_NIN(k)) {
        snprintf(msg, (size_t)len, "input index %u out of range", idx);
        return PDNN_ERROR;
    }
    if (isnan(v)) why = "is NaN";
    else if (idx < VR_LO(k)) { /* M, p: finite */
        if (!(fabs(v) < PDNN_BIG)) why = "must be finite (|x| < 1e30)";
    } else if (idx < VR_HI(k)) { /* lo: finite or -inf (<= -1e30) */
        if (isinf(v) || v >= PDNN_BIG) why = "must be finite or <= -1e30 (= -inf)";
    } else { /* hi: finite or +inf (>= 1e30) */
        if (isinf(v) || v <= -PDNN_BIG) why = "must be finite or >= 1e30 (= +inf)";
    }
    if (why) { /* the name only when needed: this check runs for every input of every sample */
        input_name(k, idx, name, sizeof(name));
        snprintf(msg, (size_t)len, "input %s = %g: %s", name, v, why);
        return PDNN_ERROR;
    }
    return PDNN_OK;
}

int pdnn_check_input_range(const PdnnModel *m, unsigned idx, double v, char *msg, int len)
{
    K_LOCAL;
    char name[48];
    if (pdnn_check_input(K, idx, v, msg, len) != PDNN_OK) return PDNN_ERROR;
    if (idx < VR_P(K) && fabs(v) > m->par[P_MUL_RANGE]) {
        input_name(K, idx, name, sizeof(name));
        snprintf(msg, (size_t)len, "input %s = %g: beyond the multiplier range mul_range = %g (|M[i,j]| <= "
                 "mul_range; program the circuit with scaled weights)", name, v, m->par[P_MUL_RANGE]);
        return PDNN_ERROR;
    }
    return PDNN_OK;
}

static double *input_slot(PdnnModel *m, unsigned idx)
{
    K_LOCAL;
    return idx < VR_P(K) ? &m->M[idx] : idx < VR_LO(K) ? &m->p[idx - VR_P(K)]
         : idx < VR_HI(K) ? &m->lo[idx - VR_LO(K)] : &m->hi[idx - VR_HI(K)];
}

int pdnn_set_input(PdnnModel *m, unsigned idx, double v, char *msg, int len)
{
    double *slot;
    if (pdnn_check_input_range(m, idx, v, msg, len) != PDNN_OK) return PDNN_ERROR;
    slot = input_slot(m, idx);
    if (*slot != v) {
        *slot = v;
        m->inputs_changed = 1;
    }
    return PDNN_OK;
}

double pdnn_get_input(const PdnnModel *m, unsigned idx)
{
    K_LOCAL;
    return input_slot((PdnnModel *)m, idx < PDNN_NIN(K) ? idx : 0u)[0];
}

int pdnn_set_parameter(PdnnModel *m, int i, double v, char *msg, int len)
{
    if (i < 0 || i >= P_NPAR) {
        snprintf(msg, (size_t)len, "parameter index %d out of range", i);
        return PDNN_ERROR;
    }
    if (isnan(v)) {
        snprintf(msg, (size_t)len, "parameter value is NaN");
        return PDNN_ERROR;
    }
    m->par[i] = v;
    return PDNN_OK;
}

int pdnn_check_step(const PdnnModel *m, double tc, double H, char *msg, int len)
{
    double tolt;
    if (!isfinite(tc) || !isfinite(H)) {
        snprintf(msg, (size_t)len, "currentCommunicationPoint or communicationStepSize is not finite");
        return PDNN_ERROR;
    }
    if (H < 0) {
        snprintf(msg, (size_t)len, "negative communicationStepSize %g", H);
        return PDNN_ERROR;
    }
    tolt = 1e-9 * fmax(fabs(m->t), fabs(tc)) + 1e-300;
    if (fabs(tc - m->t) > tolt) {
        snprintf(msg, (size_t)len, "currentCommunicationPoint %.17g does not match the FMU time %.17g "
                 "(steps must be contiguous; use the FMU state functions to go back)", tc, m->t);
        return PDNN_ERROR;
    }
    return PDNN_OK;
}

void pdnn_xi_from_flat(PdnnXi *xi, const double *f, int k)
{
#define PDNN_XI_TAKE(name, count) xi->name = f; f += (count);
    PDNN_XI_FIELDS(PDNN_XI_TAKE, (size_t)k)
#undef PDNN_XI_TAKE
}

/* the state layout of a board with these lags (model.h): the offsets of the ri, q, mA and mB
 * blocks (where they would start when absent) and the number of states */
static void state_layout(const PdnnModel *m, int bw, int ibw, int rec, int mbw, int mpp, int *ri, int *q, int *ma,
                         int *mb, int *ns)
{
    K_LOCAL;
    int at = K + (bw ? PDNN_NROLES * K : 0);
    const int sa = mpp ? m->bd->nnzA : K, sb = mpp ? m->bd->nnzB : K; /* per product: those present */
    *ri = at;
    at += ibw ? K : 0;
    *q = at;
    at += rec ? K : 0;
    *ma = at;
    *mb = at + sa;
    *ns = at + (mbw ? sa + sb : 0);
}

/* Component values from the unit draws and the tolerance parameters (realization.realize)
 * and the programmed inputs (emulator.CircuitModel.__post_init__). */
static int program(PdnnModel *m, const PdnnXi *xi, char *msg, int len)
{
    K_LOCAL;
    const double *P = m->par;
    double kap = P[P_KAPPA], rail = inf_if_big(P[P_RAIL]), gbw = inf_if_big(P[P_GBW]);
    double igbw = inf_if_big(P[P_INT_GBW]), mbw = inf_if_big(P[P_MUL_BANDWIDTH]);
    /* quantised weights W = q rint(M / q) (board.Board), q = range / 2^(bits - 1); exact
     * (q = 0: none) with infinite bits */
    double q = P[P_MUL_BITS] < PDNN_BIG ? pdnn_weight_step(P[P_MUL_RANGE], P[P_MUL_BITS]) : 0.0;
    int i, j;
    for (i = 0; i < K; i++) {
        double lo = inf_if_big(m->lo[i]), hi = inf_if_big(m->hi[i]);
        if (lo > hi) {
            snprintf(msg, (size_t)len, "inputs lo[%d] = %g > hi[%d] = %g: the box is empty", i + 1, m->lo[i],
                     i + 1, m->hi[i]);
            return PDNN_ERROR;
        }
    }
    {   /* stiffness sigma (1 + sigma), sigma ~ ||M||_2 by PDNN_STIFFNESS_ITERATIONS power
         * iterations on M^T M from the all-ones vector, times PDNN_STIFFNESS_MARGIN
         * (ideal.stiffness, the same arithmetic) */
        double *x = m->w_pow, *w = m->w_pow + K, *y = m->w_pow + 2 * K, sig2 = 0.0, nrm;
        double *val = m->w_Mval;
        int *ptr = m->w_Mptr, *col = m->w_Mcol, it, q_;
        /* M's nonzero entries by rows: a zero entry adds exactly 0.0 to a sum of finite
         * products, so the sparse sums are the dense ones, in the same order */
        ptr[0] = 0;
        for (i = 0; i < K; i++) {
            ptr[i + 1] = ptr[i];
            for (j = 0; j < K; j++)
                if (m->M[i * K + j] != 0.0) {
                    col[ptr[i + 1]] = j;
                    val[ptr[i + 1]++] = m->M[i * K + j];
                }
        }
        for (i = 0; i < K; i++) x[i] = 1.0 / sqrt((double)K);
        for (it = 0; it < PDNN_STIFFNESS_ITERATIONS; it++) {
            for (i = 0; i < K; i++) {
                double a = 0.0;
                for (q_ = ptr[i]; q_ < ptr[i + 1]; q_++) a += val[q_] * x[col[q_]];
                w[i] = a;
            }
            /* y = M^T w: each y[j] sums over i in ascending order, as the dense column loop */
            for (j = 0; j < K; j++) y[j] = 0.0;
            for (i = 0; i < K; i++)
                for (q_ = ptr[i]; q_ < ptr[i + 1]; q_++) y[col[q_]] += val[q_] * w[i];
            nrm = 0.0;
            for (i = 0; i < K; i++) nrm += y[i] * y[i];
            sig2 = sqrt(nrm);
            if (sig2 == 0.0) break;
            for (i = 0; i < K; i++) x[i] = y[i] / sig2;
        }
        m->stiff = pdnn_stiffness(sig2);
    }
    m->rail = rail;
    m->A0 = inf_if_big(P[P_INT_DC_GAIN]);
    m->sr = inf_if_big(P[P_SLEW_RATE]) * P[P_LAMBDA];
    m->knee = P[P_LIM_KNEE];
    m->xr = inf_if_big(P[P_MUL_INPUT_RANGE]);
    m->srm = inf_if_big(P[P_MUL_SLEW_RATE]) * P[P_LAMBDA];
    m->bw = isfinite(gbw);
    m->ibw = isfinite(igbw);
    m->rec = P[P_LIM_RECOVERY] > 0;
    m->mbw = isfinite(mbw);
    m->mpp = m->mbw && isfinite(m->srm);
    m->lags = m->bw || m->ibw || m->rec || m->mbw;
    state_layout(m, m->bw, m->ibw, m->rec, m->mbw, m->mpp, &m->off_ri, &m->off_q, &m->off_ma, &m->off_mb, &m->ns);
    for (i = 0; i < m->ns - K; i++) m->tau[i] = 0.0;
    if (m->ibw)
        for (i = 0; i < K; i++) m->tau[m->off_ri - K + i] = pdnn_lag_pole(igbw, P[P_LAMBDA]);
    if (m->rec)
        for (i = 0; i < K; i++) m->tau[m->off_q - K + i] = P[P_LIM_RECOVERY] / P[P_LAMBDA];
    if (m->mbw)
        for (i = 0; i < m->ns - m->off_ma; i++) m->tau[m->off_ma - K + i] = pdnn_lag_pole(mbw, P[P_LAMBDA]);
    m->maxomA = m->maxomB = 0.0;
    m->nzA_ptr[0] = m->nzB_ptr[0] = 0;
    for (i = 0; i < K; i++) {
        double cA = 0.0, cB = 0.0, mxA = 0.0, mxB = 0.0, lo, hi;
        for (j = 0; j < K; j++) {
            int ij = i * K + j, ji = j * K + i;
            double gmA = 1.0 + P[P_MUL_GAIN_TOL] * xi->gmA[ij];
            double gmB = 1.0 + P[P_MUL_GAIN_TOL] * xi->gmB[ij];
            m->omA[ij] = P[P_MUL_OFFSET] * xi->omA[ij] * m->bd->maskA[ij];
            m->omB[ij] = P[P_MUL_OFFSET] * xi->omB[ij] * m->bd->maskB[ij];
            m->gsA[ij] = 1.0 + P[P_SUM_GAIN_TOL] * xi->gsA[ij];
            m->gsB[ij] = 1.0 + P[P_SUM_GAIN_TOL] * xi->gsB[ij];
            double wij = q > 0 ? q * rint(m->M[ij] / q) : m->M[ij], wji = q > 0 ? q * rint(m->M[ji] / q) : m->M[ji];
            m->MA[ij] = gmA * (m->bd->maskA[ij] ? wij : 0.0);
            m->MB[ij] = gmB * (m->bd->maskB[ij] ? wji : 0.0);
            m->GA[ij] = m->gsA[ij] * m->MA[ij];
            m->GB[ij] = m->gsB[ij] * m->MB[ij];
            cA += m->gsA[ij] * m->omA[ij];
            cB += m->gsB[ij] * m->omB[ij];
            if (fabs(m->MA[ij]) > mxA) mxA = fabs(m->MA[ij]);
            if (fabs(m->MB[ij]) > mxB) mxB = fabs(m->MB[ij]);
            if (fabs(m->omA[ij]) > m->maxomA) m->maxomA = fabs(m->omA[ij]);
            if (fabs(m->omB[ij]) > m->maxomB) m->maxomB = fabs(m->omB[ij]);
        }
        m->o1[i] = P[P_SUM_OFFSET] * xi->o1[i] * pdnn_noise_gain(m->bd->n_inputs[NET(PDNN_ROLE_MD) + i]) * m->bd->hasMd[i];
        m->o2[i] = P[P_SUM_OFFSET] * xi->o2[i] * pdnn_noise_gain(m->bd->n_inputs[NET(PDNN_ROLE_S) + i]);
        m->o3[i] = P[P_SUM_OFFSET] * xi->o3[i] * pdnn_noise_gain(m->bd->n_inputs[NET(PDNN_ROLE_E) + i]);
        m->o4[i] = P[P_SUM_OFFSET] * xi->o4[i] * pdnn_noise_gain(m->bd->n_inputs[NET(PDNN_ROLE_MTE) + i])
                   * m->bd->hasMTe[i];
        m->o5[i] = P[P_SUM_OFFSET] * xi->o5[i] * pdnn_noise_gain(m->bd->n_inputs[NET(PDNN_ROLE_R) + i]);
        m->cA[i] = cA + m->o1[i];
        m->cB[i] = cB + m->o4[i];
        m->maxMA[i] = mxA;
        m->maxMB[i] = mxB;
        m->nzA_ptr[i + 1] = m->nzA_ptr[i];
        m->nzB_ptr[i + 1] = m->nzB_ptr[i];
        for (j = 0; j < K; j++) {
            int ij = i * K + j;
            if (m->MA[ij] != 0.0) {
                m->nzA_col[m->nzA_ptr[i + 1]] = j;
                m->nzA_G[m->nzA_ptr[i + 1]++] = m->GA[ij];
            }
            if (m->MB[ij] != 0.0) {
                m->nzB_col[m->nzB_ptr[i + 1]] = j;
                m->nzB_G[m->nzB_ptr[i + 1]++] = m->GB[ij];
            }
        }
        for (j = 0; j < PDNN_XI_COLS_G2; j++)
            m->g2[PDNN_XI_COLS_G2 * i + j] = 1.0 + P[P_SUM_GAIN_TOL] * xi->g2[PDNN_XI_COLS_G2 * i + j];
        for (j = 0; j < PDNN_XI_COLS_G3; j++)
            m->g3[PDNN_XI_COLS_G3 * i + j] = 1.0 + P[P_SUM_GAIN_TOL] * xi->g3[PDNN_XI_COLS_G3 * i + j];
        for (j = 0; j < PDNN_XI_COLS_G5; j++)
            m->g5[PDNN_XI_COLS_G5 * i + j] = 1.0 + P[P_SUM_GAIN_TOL] * xi->g5[PDNN_XI_COLS_G5 * i + j];
        m->lam_ratio[i] = 1.0 + P[P_LAM_TOL] * xi->lam_ratio[i];
        m->oI[i] = P[P_INT_OFFSET] * xi->oI[i];
        for (j = 0; m->bw && j < PDNN_NROLES; j++) { /* the summer block: the first 5k lags */
            double ng = pdnn_noise_gain(m->bd->n_inputs[NET(j) + i]);
            m->tau[NET(j) + i] = m->bd->n_inputs[NET(j) + i] > 0 ? pdnn_summer_pole(ng, gbw, P[P_LAMBDA]) : 0.0;
        }
        /* sources: kappa * value; infinite thresholds -> the rails when they are finite */
        m->p_v[i] = kap * m->p[i];
        lo = kap * inf_if_big(m->lo[i]);
        hi = kap * inf_if_big(m->hi[i]);
        if (isfinite(rail)) {
            if (!isfinite(lo)) lo = -rail;
            if (!isfinite(hi)) hi = rail;
        }
        m->lo_v[i] = lo + P[P_LIM_THRESHOLD_TOL] * xi->dlo[i];
        m->hi_v[i] = hi + P[P_LIM_THRESHOLD_TOL] * xi->dhi[i];
    }
    return PDNN_OK;
}

/* ---------------------------------------------------------------- the nets */
static double max_abs(const double *v, int n)
{
    double mx = 0.0;
    int i;
    for (i = 0; i < n; i++)
        if (fabs(v[i]) > mx) mx = fabs(v[i]);
    return mx;
}

/* Sigma1 (A multipliers) or Sigma4 (B multipliers): out = sat(sum_j gs_ij sat(Mg_ij x_j + om_ij) + o) */
static void mult(const PdnnModel *m, int which_b, const double *restrict x, double *restrict out)
{
    K_LOCAL;
    const double *Mg = which_b ? m->MB : m->MA, *G = which_b ? m->nzB_G : m->nzA_G;
    const int *ptr = which_b ? m->nzB_ptr : m->nzA_ptr, *col = which_b ? m->nzB_col : m->nzA_col;
    const double *gs = which_b ? m->gsB : m->gsA, *om = which_b ? m->omB : m->omA;
    const double *c = which_b ? m->cB : m->cA, *o = which_b ? m->o4 : m->o1;
    const double *mx = which_b ? m->maxMB : m->maxMA;
    const unsigned char *has = which_b ? m->bd->hasMTe : m->bd->hasMd;
    const int *mptr = which_b ? m->bd->maskB_ptr : m->bd->maskA_ptr, *mcol = which_b ? m->bd->maskB_col : m->bd->maskA_col;
    const int k = K;
    double rail = m->rail, xmax = max_abs(x, k), ommax = which_b ? m->maxomB : m->maxomA;
    int i, j, slow = 0;
    if (isfinite(rail))
        for (i = 0; i < k; i++)
            if (mx[i] * xmax + ommax >= rail) slow = 1;
    for (i = 0; i < k; i++) {
        double s = 0.0;
        if (slow) { /* the multipliers present (an absent one adds sat(0 x_j + 0) = 0 exactly);
                     * a full row contiguously (the same sum, vectorised) */
            if (mptr[i + 1] - mptr[i] == k)
                for (j = 0; j < k; j++) s += gs[i * k + j] * sat(Mg[i * k + j] * x[j] + om[i * k + j], rail);
            else
                for (j = mptr[i]; j < mptr[i + 1]; j++) {
                    const int ij = i * k + mcol[j];
                    s += gs[ij] * sat(Mg[ij] * x[mcol[j]] + om[ij], rail);
                }
            s += o[i];
        } else { /* no multiplier can saturate: the nonzero weights in column order (the zero
                  * ones add exactly 0.0, and their offsets are in c), so this is the dense sum */
            for (j = ptr[i]; j < ptr[i + 1]; j++) s += G[j] * x[col[j]];
            s += c[i];
        }
        if (isfinite(rail)) s = sat(s, rail);
        out[i] = has[i] ? s : 0.0;
    }
}

static double net_s(const PdnnModel *m, int i, double v, double Md)
{
    const double *g2 = m->g2 + PDNN_XI_COLS_G2 * i;
    return sat(g2[0] * v - g2[1] * Md - g2[2] * m->p_v[i] + m->o2[i], m->rail);
}

/* base + sign * knee * softplus(z), the same double as that expression, without the
 * transcendental calls where they cannot change it:
 *  - z > 37.5: softplus(z) = z + log1p(e), e = exp(-z) < 2^-54 < ulp(z)/2, so it is z;
 *  - z < -37.5: softplus(z) = log1p(exp(z)) = exp(z), since log1p(x) returns x for
 *    |x| < 2^-54 (glibc, fdlibm); and when knee * exp(z) is below a quarter ulp of base
 *    (bounded above by a power of two of z) the sum rounds back to base. */
static double add_knee(double base, double sign, double z, double knee)
{
    double sp;
    if (z > 37.5) sp = z;
    else if (z < -37.5) {
        if (z < -746.0) return base + sign * (knee * 0.0); /* exp(z) underflows to 0 */
        if (base != 0.0 && knee * ldexp(1.0, (int)(z * 1.4426950408889634) + 1) < fabs(base) * 0x1p-55)
            return base;
        sp = exp(z);
    } else sp = softplus(z);
    return base + sign * (knee * sp);
}

static double net_g(const PdnnModel *m, int i, double s)
{
    double lo = m->lo_v[i], hi = m->hi_v[i], knee = m->knee, out = s;
    if (knee <= 0) return fmin(fmax(s, lo), hi);
    if (isfinite(lo)) out = add_knee(lo, 1.0, (s - lo) / knee, knee);
    if (isfinite(hi)) out = add_knee(out, -1.0, (s - hi) / knee, knee);
    return out;
}

static double net_e(const PdnnModel *m, int i, double g, double v)
{
    const double *g3 = m->g3 + PDNN_XI_COLS_G3 * i;
    return sat(g3[0] * g - g3[1] * v + m->o3[i], m->rail);
}

static double net_r(const PdnnModel *m, int i, double e, double MTe)
{
    const double *g5 = m->g5 + PDNN_XI_COLS_G5 * i;
    return sat(g5[0] * e + g5[1] * MTe + m->o5[i], m->rail);
}

static double integrator(const PdnnModel *m, int i, double v, double r)
{
    double dv = r + m->oI[i], rail = m->rail;
    if (isfinite(m->A0)) dv -= v / m->A0;
    dv /= m->lam_ratio[i];
    if (isfinite(m->sr)) dv = sat(dv, m->sr);
    if (isfinite(rail) && ((v >= rail && dv > 0) || (v <= -rail && dv < 0))) dv = 0.0;
    return dv;
}

/* a bank's signal inputs after the multipliers' input clip, clip(x, -input_range, +input_range)
 * (x itself without an input range) */
static const double *clip_inputs(const PdnnModel *m, const double *restrict x, double *restrict buf)
{
    K_LOCAL;
    const double xr = m->xr;
    int j;
    if (!isfinite(xr)) return x;
    for (j = 0; j < K; j++) buf[j] = x[j] > xr ? xr : (x[j] < -xr ? -xr : x[j]);
    return buf;
}

/* the limiter's overdrive: its input beyond the hard-clip thresholds, s - clip(s, lo, hi) (V) */
static double overdrive(const PdnnModel *m, int i, double s) { return s - fmin(fmax(s, m->lo_v[i]), m->hi_v[i]); }

/* all nets of a board without lags at integrator outputs v: Md, s, e, MTe, r (k each) */
static void nets_algebraic(PdnnModel *m, const double *restrict v, double *restrict nets)
{
    K_LOCAL;
    double *Md = nets + NET(PDNN_ROLE_MD), *s = nets + NET(PDNN_ROLE_S), *e = nets + NET(PDNN_ROLE_E);
    double *MTe = nets + NET(PDNN_ROLE_MTE), *r = nets + NET(PDNN_ROLE_R);
    int i;
    mult(m, 0, clip_inputs(m, v, m->w_xin), Md);
    for (i = 0; i < K; i++) {
        s[i] = net_s(m, i, v[i], Md[i]);
        e[i] = net_e(m, i, net_g(m, i, s[i]), v[i]);
    }
    mult(m, 1, clip_inputs(m, e, m->w_xin), MTe);
    for (i = 0; i < K; i++) r[i] = net_r(m, i, e[i], MTe[i]);
}

/* How chain() treats the lags:
 *  MODE_RHS: a lag's value is its state Z[idx]; F[idx] gets its rate clip((target - x)/tau, +-SR)
 *            (0 where tau = 0);
 *  MODE_STAGE: the implicit ARK stage Y = Z + ha f_I(Y): with its target known, a lag is
 *            x = target + (z - target) w, w = 1/(1 + ha/tau) (the step's weights, < 0 where
 *            tau = 0: x = z); with a slew limit SR, if |(target - x)/tau| > SR then
 *            x = z +- ha SR; Y[idx] = x and F[idx] = f_I = (x - z)/ha
 *            (emulator.CircuitModel.solve_stage);
 *  MODE_INIT: a lag sits at its target (Y[idx]), the initial state. */
enum { MODE_RHS, MODE_STAGE, MODE_INIT };
typedef struct {
    const double *Z; /* the state (RHS, INIT: also Y) or the stage's explicit part (STAGE) */
    double *Y, *F;   /* the solved stage or initial state; the rates */
    const double *w; /* STAGE: the step's lag weights (ark_weights) */
    double ha, inv_ha;
} Chain;

/* one lag (state idx >= K) toward tgt with slew limit sr (per lambda, inf: none); its value.
 * (inline with a constant mode: each mode gets its own copy of the chain, without branches) */
static inline double lag(const PdnnModel *m, const Chain *c, const int mode, int idx, double tgt, double sr)
{
    K_LOCAL;
    const double z = c->Z[idx], tau = m->tau[idx - K];
    double x;
    if (mode == MODE_RHS) {
        double f;
        if (!(tau > 0)) { /* no pole: the net is its target */
            c->F[idx] = 0.0;
            return tgt;
        }
        f = (tgt - z) / tau;
        c->F[idx] = f > sr ? sr : (f < -sr ? -sr : f);
        return z;
    }
    if (mode == MODE_INIT) {
        c->Y[idx] = tgt;
        return tgt;
    }
    if (c->w[idx - K] >= 0) {
        x = tgt + (z - tgt) * c->w[idx - K];
        if (isfinite(sr) && fabs(x - z) > c->ha * sr) /* the slew limit binds: x moves at +-sr */
            x = tgt > z ? z + c->ha * sr : (tgt < z ? z - c->ha * sr : z);
    } else {
        x = tgt;
    }
    c->F[idx] = (x - z) * c->inv_ha;
    c->Y[idx] = x;
    return x;
}

/* Sigma1 or Sigma4 over the multiplier poles (emulator.CircuitModel._chain): the products
 * P_ij = sat(Mg_ij x_j + om_ij) (x: the bank's clipped inputs) are the targets of the lags
 * m_ij (per product, the k x k block at off_ma / off_mb), and out_i = sat(sum_j gs_ij m_ij
 * + o_i) has_i; or, without a slew limit, sum_j gs_ij P_ij is the target of the row-sum
 * lag y_i (the k states there) and out_i = sat(y_i + o_i) has_i */
static inline void mult_lagged(const PdnnModel *m, const Chain *c, const int mode, int which_b,
                               const double *restrict x, double *restrict out)
{
    K_LOCAL;
    const double *Mg = which_b ? m->MB : m->MA, *gs = which_b ? m->gsB : m->gsA, *om = which_b ? m->omB : m->omA;
    const double *o = which_b ? m->o4 : m->o1, rail = m->rail, sr = m->srm;
    const unsigned char *has = which_b ? m->bd->hasMTe : m->bd->hasMd;
    const int *mptr = which_b ? m->bd->maskB_ptr : m->bd->maskA_ptr, *mcol = which_b ? m->bd->maskB_col : m->bd->maskA_col;
    const int off = which_b ? m->off_mb : m->off_ma, mpp = m->mpp, k = K;
    int i, j;
    for (i = 0; i < k; i++) {
        double s = 0.0;
        const int full = mptr[i + 1] - mptr[i] == k; /* a full row: contiguously (the same sums) */
        if (mpp) /* one lag per multiplier present, in the order of the mask's row lists */
            for (j = mptr[i]; j < mptr[i + 1]; j++) {
                const int jj = full ? j - mptr[i] : mcol[j], ij = i * k + jj;
                s += gs[ij] * lag(m, c, mode, off + j, sat(Mg[ij] * x[jj] + om[ij], rail), sr);
            }
        else { /* an absent multiplier adds sat(0 x_j + 0) = 0 exactly */
            if (full)
                for (j = 0; j < k; j++) s += gs[i * k + j] * sat(Mg[i * k + j] * x[j] + om[i * k + j], rail);
            else
                for (j = mptr[i]; j < mptr[i + 1]; j++) {
                    const int ij = i * k + mcol[j];
                    s += gs[ij] * sat(Mg[ij] * x[mcol[j]] + om[ij], rail);
                }
            s = lag(m, c, mode, off + i, s, INFINITY);
        }
        s += o[i];
        if (isfinite(rail)) s = sat(s, rail);
        out[i] = has[i] ? s : 0.0;
    }
}

/* Sigma1's (bank 0, out = Md) or Sigma4's (bank 1, out = MTe) output: the bank's products of x
 * (through their poles when the multipliers have bandwidth), then the summer's lag if any. */
static inline void bank_net(PdnnModel *m, const Chain *c, const int mode, int which_b, const double *x,
                            int role, double *out)
{
    K_LOCAL;
    double *tg = m->w_tg;
    int i;
    if (m->mbw) mult_lagged(m, c, mode, which_b, clip_inputs(m, x, m->w_xin), tg);
    else mult(m, which_b, clip_inputs(m, x, m->w_xin), tg);
    for (i = 0; i < K; i++) out[i] = m->bw ? lag(m, c, mode, POLE(role) + i, tg[i], INFINITY) : tg[i];
}

/* The board at integrator outputs v = Z[0, K), with lags: every net in signal order along
 * the feed-forward chain mA -> Md -> s -> q -> (g) -> e -> mB -> MTe -> r -> ri -> integrator,
 * each lag as mode says (lag), the other nets algebraic; F[0, K) gets the integrators'
 * rates (f_E) and, but in MODE_RHS, Y[0, K) = v. */
static inline void chain(PdnnModel *m, const Chain *c, const int mode)
{
    K_LOCAL;
    const double *v = c->Z;
    double *Md = m->w_nets + NET(PDNN_ROLE_MD), *s = m->w_nets + NET(PDNN_ROLE_S), *e = m->w_nets + NET(PDNN_ROLE_E);
    double *MTe = m->w_nets + NET(PDNN_ROLE_MTE), *r = m->w_nets + NET(PDNN_ROLE_R);
    const int bw = m->bw;
    int i;
    if (mode != MODE_RHS && c->Y != c->Z) memcpy(c->Y, c->Z, sizeof(double) * K);
    bank_net(m, c, mode, 0, v, PDNN_ROLE_MD, Md);
    for (i = 0; i < K; i++) {
        const double si = net_s(m, i, v[i], Md[i]);
        s[i] = bw ? lag(m, c, mode, POLE(PDNN_ROLE_S) + i, si, INFINITY) : si;
    }
    for (i = 0; i < K; i++) {
        const double g = m->rec ? net_g(m, i, s[i] + lag(m, c, mode, m->off_q + i, overdrive(m, i, s[i]), INFINITY))
                                : net_g(m, i, s[i]);
        const double ei = net_e(m, i, g, v[i]);
        e[i] = bw ? lag(m, c, mode, POLE(PDNN_ROLE_E) + i, ei, INFINITY) : ei;
    }
    bank_net(m, c, mode, 1, e, PDNN_ROLE_MTE, MTe);
    for (i = 0; i < K; i++) {
        const double ri = net_r(m, i, e[i], MTe[i]);
        r[i] = bw ? lag(m, c, mode, POLE(PDNN_ROLE_R) + i, ri, INFINITY) : ri;
    }
    for (i = 0; i < K; i++)
        c->F[i] = integrator(m, i, v[i], m->ibw ? lag(m, c, mode, m->off_ri + i, r[i], INFINITY) : r[i]);
}

/* lambda * dy/dt at state y (emulator.CircuitModel.rhs) */
static void rhs(PdnnModel *m, const double *y, double *f)
{
    K_LOCAL;
    Chain c = {y, NULL, f, NULL, 0.0, 0.0};
    int i;
    if (!m->lags) {
        nets_algebraic(m, y, m->w_nets);
        for (i = 0; i < K; i++) f[i] = integrator(m, i, y[i], m->w_nets[NET(PDNN_ROLE_R) + i]);
        return;
    }
    chain(m, &c, MODE_RHS);
}

/* quiescence (emulator.run_model): ||lambda dd/dt||_2 over the integrators and the lags
 * tau*dx/dt = target - x (volts, slew-clipped), so that a fresh input change still held
 * back by a lag is not mistaken for rest */
static double quiet(const PdnnModel *m, const double *f)
{
    K_LOCAL;
    double s = 0.0;
    int i;
    const int nl = m->mpp ? m->off_ma - K : m->ns - K; /* the lags counted one by one */
    int which, j;
    for (i = 0; i < K; i++) s += f[i] * f[i];
    for (i = 0; i < nl; i++) {
        double lg = m->tau[i] * f[K + i];
        s += lg * lg;
    }
    /* per-product multiplier lags count by the motion their summer sees: the row sums
     * sum_j gs_ij tau m'_ij */
    for (which = 0; m->mpp && which < 2; which++) {
        const double *gs = which ? m->gsB : m->gsA;
        const int off = which ? m->off_mb : m->off_ma;
        const int *mptr = which ? m->bd->maskB_ptr : m->bd->maskA_ptr, *mcol = which ? m->bd->maskB_col : m->bd->maskA_col;
        for (i = 0; i < K; i++) {
            double lg = 0.0;
            for (j = mptr[i]; j < mptr[i + 1]; j++) lg += gs[i * K + mcol[j]] * (m->tau[off - K + j] * f[off + j]);
            s += lg * lg;
        }
    }
    return sqrt(s);
}

/* keep integrator outputs within the rails; returns 1 if anything moved */
static int clamp(const PdnnModel *m, double *y)
{
    K_LOCAL;
    int i, moved = 0;
    if (!isfinite(m->rail)) return 0;
    for (i = 0; i < K; i++) {
        double c = sat(y[i], m->rail);
        if (c != y[i]) { y[i] = c; moved = 1; }
    }
    return moved;
}

/* d = 0 and every lag at its target (the inputs applied with the integrators held in reset) */
static void initial_state(PdnnModel *m)
{
    Chain c = {m->y, m->y, m->f, NULL, 0.0, 0.0};
    memset(m->y, 0, sizeof(double) * (size_t)m->ns);
    if (m->lags) chain(m, &c, MODE_INIT);
}

/* The Dormand-Prince and ARK5(4)8L[2]SA tableaus (PDNN_DP_A, PDNN_DP_E, PDNN_ARK_AE,
 * PDNN_ARK_AI, PDNN_ARK_B, PDNN_ARK_E, PDNN_ARK_GAMMA) are pdnn_circuit.core.ode's, rendered
 * into pdnn_constants.h. */

/* the implicit stage Y = Z + ha f_I(Y), solved exactly along the chain at fixed integrator
 * outputs v = Z_v; Kst = f_E(Y) on the integrators, f_I(Y) on the lags; w: the step's lag
 * weights (ark_weights) */
static void ark_stage(PdnnModel *m, const double *Z, const double *w, double ha, double *Y, double *Kst)
{
    Chain c = {Z, Y, Kst, w, ha, 1.0 / ha};
    chain(m, &c, MODE_STAGE);
}

/* the lag weights of one step: w = 1/(1 + ha/tau), -1 where tau = 0 */
static void ark_weights(const PdnnModel *m, double ha, double *w)
{
    K_LOCAL;
    int i;
    for (i = 0; i < m->ns - K; i++) w[i] = m->tau[i] > 0 ? 1.0 / (1.0 + ha / m->tau[i]) : -1.0;
}

/* where q crosses tol between qa > tol and qb <= tol, as a fraction of the step, log q
 * linear in between (ode._log_fraction) */
static double log_fraction(double qa, double qb, double tol)
{
    double fr;
    if (!(qa > tol && qb > 0 && qb < qa)) return 1.0;
    fr = log(qa / tol) / log(qa / qb);
    return fr < 0 ? 0.0 : (fr > 1 ? 1.0 : fr);
}

/* record one (t, quiescence) point of the transient for the rate fit; when the buffer is
 * full keep every other point and record every second one from then on */
static void rate_record(PdnnModel *m, double t_rel, double q)
{
    int i;
    if (q > m->rate_qmax) m->rate_qmax = q;
    if (m->rate_count++ % m->rate_stride != 0) return;
    if (m->rate_n == PDNN_RATE_BUF) {
        for (i = 0; i < PDNN_RATE_BUF / 2; i++) {
            m->rate_t[i] = m->rate_t[2 * i];
            m->rate_q[i] = m->rate_q[2 * i];
        }
        m->rate_n = PDNN_RATE_BUF / 2;
        m->rate_stride *= 2;
        if ((m->rate_count - 1) % m->rate_stride != 0) return;
    }
    m->rate_t[m->rate_n] = t_rel;
    m->rate_q[m->rate_n++] = q;
}

/* emulator.ModelRun.convergence_rate: least squares of log q against circuit time over
 * the points with 0 < t, floor < q < PDNN_RATE_FIT_TOP of the peak, floor = tol (problem units) */
double pdnn_convergence_rate(const PdnnModel *m)
{
    const double top = PDNN_RATE_FIT_TOP * m->rate_qmax, floor = m->par[P_TOL] * m->par[P_KAPPA];
    double st = 0.0, sl = 0.0, stt = 0.0, stl = 0.0, mt, ml;
    int i, n = 0;
    if (!m->started) return NAN;
    for (i = 0; i < m->rate_n; i++) {
        double q = m->rate_q[i], t = m->rate_t[i];
        if (q < top && q > floor && t > 0) {
            st += t;
            sl += log(q);
            n++;
        }
    }
    if (n < PDNN_RATE_FIT_MIN_POINTS) return NAN;
    mt = st / n;
    ml = sl / n;
    for (i = 0; i < m->rate_n; i++) {
        double q = m->rate_q[i], t = m->rate_t[i];
        if (q < top && q > floor && t > 0) {
            stt += (t - mt) * (t - mt);
            stl += (t - mt) * (log(q) - ml);
        }
    }
    return stt > 0 ? -stl / stt : NAN;
}

int pdnn_do_step(PdnnModel *m, double H, char *msg, int len)
{
    K_LOCAL;
    PdnnXi xi;
    pdnn_xi_from_flat(&xi, m->bd->xi, K);
    return pdnn_do_step_board(m, &xi, H, msg, len);
}

/* whether this transient takes the stiff integrator (parameter integrator; auto: where the
 * stiffness bound holds explicit steps to stability and the board fits, stiff.h) */
static int use_stiff(const PdnnModel *m)
{
    const int how = (int)m->par[P_INTEGRATOR];
    if (how == PDNN_INTEGRATOR_EXPLICIT) return 0;
    if (how == PDNN_INTEGRATOR_STIFF) return 1;
    return m->stiff > PDNN_STIFF_AUTO_STIFFNESS && pdnn_stiff_fits(m);
}

static int do_step(PdnnModel *m, const PdnnXi *xi, double H, int flags, double *t_state, char *msg, int len,
                   PdnnStiff **swp);

int pdnn_do_step_board(PdnnModel *m, const PdnnXi *xi, double H, char *msg, int len)
{
    return pdnn_advance(m, xi, H, 0, NULL, msg, len);
}

int pdnn_advance(PdnnModel *m, const PdnnXi *xi, double H, int flags, double *t_state, char *msg, int len)
{
    PdnnStiff *sw = NULL;
    int r = do_step(m, xi, H, flags, t_state, msg, len, &sw);
    pdnn_stiff_free(sw);
    return r;
}

/* a fresh transient at the present state: settle bookkeeping, step proposal, rate record */
static void restart(PdnnModel *m)
{
    const double settle_v = m->par[P_TOL] * m->par[P_KAPPA];
    double q0;
    m->settled = 0;
    m->settle_time = 0.0;
    m->t_change = m->t;
    m->h = 0.0;
    rhs(m, m->y, m->f);
    q0 = quiet(m, m->f);
    m->rate_n = 0;
    m->rate_count = 0;
    m->rate_stride = 1;
    m->rate_qmax = 0.0;
    rate_record(m, 0.0, q0);
    m->q_last = q0;
    if (q0 <= settle_v) m->settled = 1; /* quiescent at the start */
}

int pdnn_start(PdnnModel *m, const PdnnXi *xi, const double *y0, char *msg, int len)
{
    if (program(m, xi, msg, len) != PDNN_OK) return PDNN_ERROR;
    initial_state(m);
    if (y0) {
        int i;
        memcpy(m->y, y0, sizeof(double) * (size_t)m->ns);
        for (i = 0; i < m->ns; i++)
            if (!isfinite(m->y[i])) {
                snprintf(msg, (size_t)len, "y0[%d]: not finite", i);
                return PDNN_ERROR;
            }
    }
    m->started = 1;
    m->inputs_changed = 0;
    restart(m);
    return PDNN_OK;
}

/* pdnn_advance; *swp: the stiff integrator's work arrays, allocated here when it runs */
static int do_step(PdnnModel *m, const PdnnXi *xi, double H, int flags, double *t_state, char *msg, int len,
                   PdnnStiff **swp)
{
    K_LOCAL;
    PdnnStiff *sw = NULL;
    const double lam = m->par[P_LAMBDA], tol = m->par[P_TOL];
    const double settle_v = tol * m->par[P_KAPPA];
    double T, s = 0.0, rtol, atol;
    int n, i, st, rejected = 0;
    long nstep = 0;

    const int run_on = flags & PDNN_ADVANCE_RUN_ON, even = flags & PDNN_ADVANCE_EVEN, one = flags & PDNN_ADVANCE_ONE_STEP;
    if (t_state) *t_state = m->t;
    if (!m->started || m->inputs_changed) {
        if (program(m, xi, msg, len) != PDNN_OK) return PDNN_ERROR;
        if (!m->started) initial_state(m);
        m->started = 1;
        m->inputs_changed = 0;
        restart(m);
    }
    if ((m->settled && !run_on) || H <= 0) { /* fast-forward: the circuit is at rest */
        m->t += H;
        return PDNN_OK;
    }
    /* local error tolerance PDNN_ERR_FACTOR tol over the stiffness bound (ideal.local_error_tol) */
    n = m->ns;
    if (use_stiff(m)) {
        if (!pdnn_stiff_fits(m)) {
            snprintf(msg, (size_t)len, "parameter integrator = 2 (stiff): the stiff integrator takes at most %d "
                     "states without per-product multiplier lags (this board: %d states%s); use 0 (auto) or 1",
                     PDNN_STIFF_MAX_STATES, n, m->mpp ? ", per-product lags" : "");
            return PDNN_ERROR;
        }
        sw = *swp = pdnn_stiff_new(n, K);
        if (!sw) {
            snprintf(msg, (size_t)len, "out of memory for the stiff integrator (%d states)", n);
            return PDNN_ERROR;
        }
        rtol = pdnn_stiff_error_tol(tol);
    } else {
        rtol = pdnn_local_error_tol(tol, m->stiff);
    }
    atol = rtol * m->par[P_KAPPA];
    T = H / lam;
    if (m->h <= 0) { /* first step of a transient (ode.integrate) */
        double d0 = 0.0, d1 = 0.0;
        for (i = 0; i < n; i++) { /* with lags (ARK) their states' tolerance is absolute */
            double sc = (m->lags && i >= K) ? PDNN_POLE_ATOL_FRACTION * settle_v : atol + rtol * fabs(m->y[i]);
            d0 += (m->y[i] / sc) * (m->y[i] / sc);
            d1 += (m->f[i] / sc) * (m->f[i] / sc);
        }
        d0 = sqrt(d0 / n);
        d1 = sqrt(d1 / n);
        m->h = pdnn_first_step(d0, d1);
    }
    while (s < T * (1 - PDNN_T_END_RTOL)) {
        double hh = fmin(m->h, T - s), err = 0.0;
        int truncated = hh < m->h;
        if (even && m->h < T - s && 2.0 * m->h > T - s) { /* two equal steps, not a sliver at the end */
            hh = 0.5 * (T - s);
            truncated = 1;
        }
        if (++nstep > m->max_steps) {
            if (t_state) *t_state = m->t + s * lam;
            snprintf(msg, (size_t)len, "not settled: step budget max_steps = %d of one doStep spent at t = %.6g s "
                     "(use smaller communication steps or a larger max_steps)", m->max_steps, m->t + s * lam);
            return PDNN_ERROR;
        }
        memcpy(m->stage[0], m->f, sizeof(double) * (size_t)n);
        if (sw) { /* RODAS4 (stiff.c); lag states held as in the ARK steps below */
            err = pdnn_stiff_step(m, sw, rhs, hh, rtol, atol, pdnn_pole_atol(settle_v, m->q_last));
        } else if (!m->lags) { /* Dormand-Prince 5(4) */
            double *restrict yt = m->ytmp;
            const double *restrict y0 = m->y;
            const double *kst[PDNN_ARK_STAGES]; /* the stage arrays, held in registers */
            for (st = 0; st < PDNN_DP_STAGES; st++) kst[st] = m->stage[st];
            double *restrict acc = m->w_ev;
            /* the stage sums column by column (q outer: contiguous, vectorisable); per state the
             * same additions in the same order as a sum from 0.0 over q */
            for (st = 1; st < PDNN_DP_STAGES; st++) {
                int q;
                for (i = 0; i < n; i++) acc[i] = 0.0;
                for (q = 0; q < st; q++) {
                    const double a = PDNN_DP_A[st][q], *restrict kq = kst[q];
                    for (i = 0; i < n; i++) acc[i] += a * kq[i];
                }
                for (i = 0; i < n; i++) yt[i] = y0[i] + hh * acc[i];
                rhs(m, yt, m->stage[st]);
            }
            for (i = 0; i < n; i++) acc[i] = 0.0;
            for (st = 0; st < PDNN_DP_STAGES; st++) {
                const double e = PDNN_DP_E[st], *restrict ks = kst[st];
                for (i = 0; i < n; i++) acc[i] += e * ks[i];
            }
            for (i = 0; i < n; i++) {
                double ev = acc[i] * hh, sc = atol + rtol * fmax(fabs(y0[i]), fabs(yt[i]));
                err += (ev / sc) * (ev / sc);
            }
            err = sqrt(err / n);
        } else { /* ARK5(4)8L[2]SA: explicit table on the integrators, ESDIRK on the lags;
                  * lag states held to PDNN_POLE_ATOL_FRACTION of the quiescence threshold
                  * plus PDNN_POLE_ATOL_MOTION of the present quiescence (emulator.run_model) */
            double *restrict Z = m->ytmp, *restrict Y = m->w_Y, *restrict w = m->w_lag, ha = hh * PDNN_ARK_GAMMA;
            const double *restrict y0 = m->y;
            ark_weights(m, ha, w);
            double *restrict ev = m->w_ev, psc = pdnn_pole_atol(settle_v, m->q_last);
            /* stage sums column by column (q outer: contiguous, vectorisable); the same
             * additions in the same order as a per-state loop from 0.0 */
            for (st = 1; st < PDNN_ARK_STAGES; st++) {
                int q;
                for (i = 0; i < K; i++) Z[i] = PDNN_ARK_AE[st][0] * m->stage[0][i];
                for (i = K; i < n; i++) Z[i] = PDNN_ARK_AI[st][0] * m->stage[0][i];
                for (q = 1; q < st; q++) {
                    const double aE = PDNN_ARK_AE[st][q], aI = PDNN_ARK_AI[st][q], *restrict kq = m->stage[q];
                    if (aE != 0.0)
                        for (i = 0; i < K; i++) Z[i] += aE * kq[i];
                    if (aI != 0.0)
                        for (i = K; i < n; i++) Z[i] += aI * kq[i];
                }
                for (i = 0; i < n; i++) Z[i] = y0[i] + hh * Z[i];
                ark_stage(m, Z, w, ha, Y, m->stage[st]);
            }
            for (i = 0; i < n; i++) {
                Z[i] = PDNN_ARK_B[0] * m->stage[0][i]; /* now the new state */
                ev[i] = PDNN_ARK_E[0] * m->stage[0][i];
            }
            for (st = 1; st < PDNN_ARK_STAGES; st++) {
                const double b = PDNN_ARK_B[st], e = PDNN_ARK_E[st], *restrict ks = m->stage[st];
                if (b == 0.0 && e == 0.0) continue;
                for (i = 0; i < n; i++) {
                    Z[i] += b * ks[i];
                    ev[i] += e * ks[i];
                }
            }
            for (i = 0; i < n; i++) Z[i] = y0[i] + hh * Z[i];
            if (!m->mpp) {
                for (i = 0; i < n; i++) {
                    double sc = i < K ? atol + rtol * fmax(fabs(y0[i]), fabs(Z[i])) : psc, r_ = hh * ev[i] / sc;
                    err += r_ * r_;
                }
                err = sqrt(err / n);
            } else { /* the k^2 products of a bank weigh 1/k each: the k row sums they stand
                      * for, so that their quiet states do not dilute the others' error
                      * (emulator.CircuitModel.error_weights) */
                double emul = 0.0;
                for (i = 0; i < m->off_ma; i++) {
                    double sc = i < K ? atol + rtol * fmax(fabs(y0[i]), fabs(Z[i])) : psc, r_ = hh * ev[i] / sc;
                    err += r_ * r_;
                }
                for (i = m->off_ma; i < n; i++) {
                    double r_ = hh * ev[i] / psc;
                    emul += r_ * r_;
                }
                err = sqrt((err + emul / K) / (m->off_ma + 2.0 * K));
            }
        }
        if (!isfinite(err)) err = PDNN_ERR_NONFINITE;
        m->steps++;
        if (err <= 1.0) {
            double hnew, q;
            s += hh;
            if (clamp(m, m->ytmp) || m->lags || sw) rhs(m, m->ytmp, m->f);
            else memcpy(m->f, m->stage[PDNN_DP_STAGES - 1], sizeof(double) * (size_t)n); /* FSAL */
            memcpy(m->y, m->ytmp, sizeof(double) * (size_t)n);
            if (sw) pdnn_stiff_moved(sw);
            for (i = 0; i < n; i++)
                if (!isfinite(m->y[i]) || fabs(m->y[i]) > PDNN_DIVERGE_AT) {
                    if (t_state) *t_state = m->t + s * lam;
                    snprintf(msg, (size_t)len, "the circuit state diverged at t = %.6g s", m->t + s * lam);
                    return PDNN_ERROR;
                }
            q = quiet(m, m->f);
            rate_record(m, m->t + s * lam - m->t_change, q);
            if (q <= settle_v && !m->settled) {
                m->settled = 1;
                m->settle_time = m->t + (s - hh * (1.0 - log_fraction(m->q_last, q, settle_v))) * lam - m->t_change;
                if (!run_on) {
                    m->q_last = q;
                    if (t_state) *t_state = m->t + s * lam;
                    break;
                }
            }
            m->q_last = q;
            /* the stiff step does not grow right after a rejection (next to a limiter's
             * switching the controller would grow it 5x and be rejected again) */
            hnew = sw ? pdnn_stiff_hold(sw, hh, hh * (rejected ? fmin(1.0, pdnn_stiff_grow(err))
                                                               : pdnn_stiff_grow(err)))
                      : hh * pdnn_step_grow(err);
            rejected = 0;
            m->h = truncated ? fmax(m->h, hnew) : hnew;
            if (one) break;
        } else {
            m->h = hh * (sw ? pdnn_stiff_shrink(err) : pdnn_step_shrink(err));
            rejected = 1;
            if (m->h < PDNN_H_UNDERFLOW * fmax(1.0, (m->t - m->t_change) / lam + s)) {
                if (t_state) *t_state = m->t + s * lam;
                snprintf(msg, (size_t)len, "step size underflow at t = %.6g s", m->t + s * lam);
                return PDNN_ERROR;
            }
        }
    }
    if (one) { /* the time the step reached, not H */
        if (t_state && !(m->settled && !run_on)) *t_state = m->t + s * lam;
        m->t += s * lam;
        return PDNN_OK;
    }
    if (t_state && !(m->settled && !run_on)) *t_state = m->t + H;
    m->t += H;
    return PDNN_OK;
}

double pdnn_output_d(const PdnnModel *m, int i) { return m->y[i] / m->par[P_KAPPA]; }

double pdnn_settle_time(const PdnnModel *m)
{
    if (!m->started) return 0.0;
    return m->settled ? m->settle_time : m->t - m->t_change;
}

/* projection residual of the nominal LVI at d: || P(d - (M d + p)) - d ||_inf (lvi.LVI.residual) */
double pdnn_residual(const PdnnModel *m)
{
    K_LOCAL;
    double r = 0.0;
    int i, j;
    for (i = 0; i < K; i++) {
        double Md = 0.0, x, di = pdnn_output_d(m, i);
        for (j = 0; j < K; j++) Md += m->M[i * K + j] * pdnn_output_d(m, j);
        x = di - (Md + m->p[i]);
        x = fmin(fmax(x, inf_if_big(m->lo[i])), inf_if_big(m->hi[i]));
        if (fabs(x - di) > r) r = fabs(x - di);
    }
    return r;
}

/* ---------------------------------------------------------------- FMU state */
uint64_t pdnn_fnv1a64(const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    uint64_t h = 14695981039346656037ull;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= b[i];
        h *= 1099511628211ull;
    }
    return h;
}

/* the parts of a state in memory: header, scalars (padded to 8 bytes), doubles, ints */
#define PAD_DOUBLE(n) (((n) + sizeof(double) - 1) / sizeof(double) * sizeof(double))
#define STATE_SCALARS_BYTES PAD_DOUBLE(SCALARS_SIZE)
#define STATE_HEADER_BYTES PAD_DOUBLE(sizeof(PdnnStateHeader))

size_t pdnn_state_size(const PdnnModel *m)
{
    return STATE_HEADER_BYTES + STATE_SCALARS_BYTES + m->n_saved_doubles * sizeof(double)
           + m->n_saved_ints * sizeof(int);
}

size_t pdnn_state_bytes(const PdnnModel *m) { return pdnn_state_size(m) + sizeof(uint64_t); }

static unsigned char *state_scalars(const PdnnState *s) { return (unsigned char *)s + STATE_HEADER_BYTES; }
static double *state_doubles(const PdnnState *s) { return (double *)(state_scalars(s) + STATE_SCALARS_BYTES); }
static int *state_ints(const PdnnState *s, size_t n_doubles) { return (int *)(state_doubles(s) + n_doubles); }

static void state_header(PdnnStateHeader *h, const PdnnModel *m, const char *token, int fmi_version, int fmi_state)
{
    memset(h, 0, sizeof(*h));
    h->magic = PDNN_STATE_MAGIC;
    h->version = PDNN_STATE_VERSION;
    h->fmi_version = (uint32_t)fmi_version;
    h->fmi_state = (int32_t)fmi_state;
    strncpy(h->token, token, PDNN_TOKEN_MAX - 1);
    h->k = (uint64_t)m->k;
    h->n = (uint64_t)m->n;
    h->nin = PDNN_NIN(m->k);
    h->npar = P_NPAR;
    h->model_size = STATE_SCALARS_BYTES;
    h->state_size = pdnn_state_size(m);
    h->n_doubles = m->n_saved_doubles;
    h->n_ints = m->n_saved_ints;
}

void pdnn_state_save(PdnnState *s, const PdnnModel *m, const char *token, int fmi_version, int fmi_state)
{
    memset(s, 0, STATE_HEADER_BYTES + STATE_SCALARS_BYTES);
    state_header(&s->h, m, token, fmi_version, fmi_state);
    memcpy(state_scalars(s), (const char *)m + SCALARS_AT, SCALARS_SIZE);
    memcpy(state_doubles(s), m->M, m->n_saved_doubles * sizeof(double));
    memcpy(state_ints(s, m->n_saved_doubles), m->nzA_ptr, m->n_saved_ints * sizeof(int));
}

void pdnn_state_restore(PdnnModel *m, const PdnnState *s)
{
    memcpy((char *)m + SCALARS_AT, state_scalars(s), SCALARS_SIZE);
    memcpy(m->M, state_doubles(s), m->n_saved_doubles * sizeof(double));
    memcpy(m->nzA_ptr, state_ints(s, m->n_saved_doubles), m->n_saved_ints * sizeof(int));
}

int pdnn_state_check_header(const PdnnState *s, const PdnnModel *m, const char *token, int fmi_version,
                            int n_fmi_states, char *msg, int len)
{
    PdnnStateHeader want;
    const PdnnStateHeader *h = &s->h;
    int sk, sn, sns;
    if (h->magic != PDNN_STATE_MAGIC || h->version != PDNN_STATE_VERSION) {
        snprintf(msg, (size_t)len, "not an FMU state of this model (magic %#x, version %u; expected %#x, %u)",
                 (unsigned)h->magic, (unsigned)h->version, PDNN_STATE_MAGIC, PDNN_STATE_VERSION);
        return PDNN_ERROR;
    }
    state_header(&want, m, token, fmi_version, 0);
    if (memcmp(h->token, want.token, PDNN_TOKEN_MAX) != 0) {
        snprintf(msg, (size_t)len, "the state is of another FMU (token %.*s; this FMU: %s)", PDNN_TOKEN_MAX,
                 h->token, want.token);
        return PDNN_ERROR;
    }
    if (h->fmi_version != want.fmi_version) {
        snprintf(msg, (size_t)len, "the state was saved through FMI %u, not FMI %d", (unsigned)h->fmi_version,
                 fmi_version);
        return PDNN_ERROR;
    }
    if (h->k != want.k || h->n != want.n || h->nin != want.nin || h->npar != want.npar
        || h->model_size != want.model_size || h->state_size != want.state_size || h->n_doubles != want.n_doubles
        || h->n_ints != want.n_ints) {
        snprintf(msg, (size_t)len, "the state's sizes (k = %llu, n = %llu, %llu inputs, %llu parameters, "
                 "%llu + %llu bytes, %llu + %llu values) are not this FMU's (k = %d, n = %d, %u, %d, %llu + %llu, "
                 "%llu + %llu)",
                 (unsigned long long)h->k, (unsigned long long)h->n, (unsigned long long)h->nin,
                 (unsigned long long)h->npar, (unsigned long long)h->model_size, (unsigned long long)h->state_size,
                 (unsigned long long)h->n_doubles, (unsigned long long)h->n_ints,
                 m->k, m->n, (unsigned)want.nin, P_NPAR, (unsigned long long)want.model_size,
                 (unsigned long long)want.state_size, (unsigned long long)want.n_doubles,
                 (unsigned long long)want.n_ints);
        return PDNN_ERROR;
    }
    if (h->fmi_state < 0 || h->fmi_state >= n_fmi_states) {
        snprintf(msg, (size_t)len, "the state's instance state %d is out of range", (int)h->fmi_state);
        return PDNN_ERROR;
    }
    /* the sizes among the scalars are the model's (they fix where the arrays are) */
    memcpy(&sk, state_scalars(s) + (offsetof(PdnnModel, k) - SCALARS_AT), sizeof(int));
    memcpy(&sn, state_scalars(s) + (offsetof(PdnnModel, n) - SCALARS_AT), sizeof(int));
    memcpy(&sns, state_scalars(s) + (offsetof(PdnnModel, ns_max) - SCALARS_AT), sizeof(int));
    if (sk != m->k || sn != m->n || sns != m->ns_max) {
        snprintf(msg, (size_t)len, "the state is invalid: its model's sizes (k = %d, n = %d, %d states at most) "
                 "are not this FMU's (%d, %d, %d)", sk, sn, sns, m->k, m->n, m->ns_max);
        return PDNN_ERROR;
    }
    return PDNN_OK;
}

void pdnn_state_serialize(const PdnnState *s, unsigned char *bytes)
{
    uint64_t h;
    size_t n = (size_t)s->h.state_size;
    memcpy(bytes, s, n);
    h = pdnn_fnv1a64(bytes, n);
    memcpy(bytes + n, &h, sizeof(h));
}

int pdnn_state_deserialize(const unsigned char *bytes, size_t size, PdnnState *s, const PdnnModel *m,
                           const char *token, int fmi_version, int n_fmi_states, char *msg, int len)
{
    uint64_t h;
    const size_t want = pdnn_state_bytes(m), n = pdnn_state_size(m);
    PdnnModel view;
    if (size != want) {
        snprintf(msg, (size_t)len, "size %lu bytes is not that of a state of this FMU (%lu)", (unsigned long)size,
                 (unsigned long)want);
        return PDNN_ERROR;
    }
    memcpy(&h, bytes + n, sizeof(h));
    if (pdnn_fnv1a64(bytes, n) != h) {
        snprintf(msg, (size_t)len, "the state is corrupted (its FNV-1a checksum does not match)");
        return PDNN_ERROR;
    }
    memcpy(s, bytes, n);
    if (pdnn_state_check_header(s, m, token, fmi_version, n_fmi_states, msg, len) != PDNN_OK) return PDNN_ERROR;
    /* the state's model, read in place: m's pointers, the state's scalars, its arrays */
    memcpy(&view, m, sizeof(view));
    memcpy((char *)&view + SCALARS_AT, state_scalars(s), SCALARS_SIZE);
    layout(&view, state_doubles(s), state_ints(s, m->n_saved_doubles));
    return pdnn_check_model_state(&view, msg, len);
}

static int is_flag(int v) { return v == 0 || v == 1; }

int pdnn_check_model_state(const PdnnModel *m, char *msg, int len)
{
    K_LOCAL;
    int i, j, which, ri, q, ma, mb, ns;
    const char *why = NULL;
    state_layout(m, m->bw, m->ibw, m->rec, m->mbw, m->mpp, &ri, &q, &ma, &mb, &ns);
    if (!is_flag(m->inputs_changed) || !is_flag(m->bw) || !is_flag(m->ibw) || !is_flag(m->rec)
        || !is_flag(m->mbw) || !is_flag(m->mpp) || !is_flag(m->lags) || !is_flag(m->started)
        || !is_flag(m->settled) || (m->mpp && !m->mbw))
        why = "a flag is neither 0 nor 1";
    else if ((m->started || m->ns != 0)
                 ? (m->ns != ns || m->off_ri != ri || m->off_q != q || m->off_ma != ma || m->off_mb != mb
                    || m->lags != (m->bw || m->ibw || m->rec || m->mbw))
                 : (m->bw || m->ibw || m->rec || m->mbw || m->mpp || m->lags)) /* ns = 0: never programmed */
        why = "the number of states does not match the lags";
    else if (m->rate_n < 0 || m->rate_n > PDNN_RATE_BUF || m->rate_stride < 1 || m->rate_stride > (1 << 30)
             || (m->rate_stride & (m->rate_stride - 1)) != 0 || m->rate_count < 0)
        why = "the convergence record is inconsistent";
    else if (m->steps < 0)
        why = "negative step count";
    for (which = 0; !why && which < 2; which++) {
        const int *ptr = which ? m->nzB_ptr : m->nzA_ptr, *col = which ? m->nzB_col : m->nzA_col;
        if (ptr[0] != 0) why = "the nonzero-weight lists are inconsistent";
        for (i = 0; !why && i < K; i++) {
            if (ptr[i + 1] < ptr[i] || ptr[i + 1] - ptr[i] > K) why = "the nonzero-weight lists are inconsistent";
            for (j = ptr[i]; !why && j < ptr[i + 1]; j++)
                if (col[j] < 0 || col[j] >= K) why = "a nonzero-weight column is out of range";
        }
    }
    for (i = 0; !why && i < P_NPAR; i++)
        if (isnan(m->par[i])) why = "a parameter is NaN";
    for (i = 0; !why && i < (int)PDNN_NIN(K); i++) {
        char in_msg[512]; /* a message about an input, as long as the FMI layers' */
        if (pdnn_check_input_range(m, (unsigned)i, pdnn_get_input(m, (unsigned)i), in_msg, (int)sizeof(in_msg))
            != PDNN_OK) {
            snprintf(msg, (size_t)len, "the state is invalid: %s", in_msg);
            return PDNN_ERROR;
        }
    }
    if (why) {
        snprintf(msg, (size_t)len, "the state is invalid: %s", why);
        return PDNN_ERROR;
    }
    return PDNN_OK;
}
