/* PDNN circuit core: the right-hand side of pdnn_circuit.emulator.CircuitModel and an
 * adaptive Dormand-Prince 5(4) integrator with the emulator's quiescence rule.
 *
 * Hand-written and static; every size and table comes from the generated header
 * model_data.h (k, n, structure masks, unit draws xi, default inputs and parameters),
 * which pdnn_circuit.native.header renders from the same Netlist and Realization objects
 * the Python emulator runs, and every number shared with the Python code (tolerance
 * factors, the integrators' tableaus and step control, the parameter and role enums, the
 * layout of xi) from the generated pdnn_constants.h (pdnn_circuit.native.constants).
 * Time inside the integrator is in units of the nominal lambda; voltages are volts; the
 * FMI inputs and outputs are problem units.
 */
#ifndef PDNN_MODEL_H
#define PDNN_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "model_data.h"
#include "pdnn_constants.h"

/* the core indexes the k x k arrays with int */
#if PDNN_K > 46340
#error "k > 46340: k*k does not fit an int"
#endif

#define PDNN_KK (PDNN_K * PDNN_K)
/* states (emulator.CircuitModel): the integrators d (k), then the lags present, in this
 * order: the summers Md, s, e, MTe, r (5k, finite gbw), the integrator op-amp poles ri (k,
 * finite int_gbw), the limiters' overdrive memories q (k, lim_recovery > 0) and the
 * multiplier outputs of banks A and B (finite mul_bandwidth): with a slew limit one per
 * product (k x k each, row-major), without one their row sums through the summer's input
 * gains (k each: one tau, a linear lag, so the row sum is exact).  The arrays hold the
 * largest layout, PDNN_NS_MAX; |x| >= PDNN_BIG means infinite (thresholds, ideal
 * gains); PDNN_NXI unit draws xi per board, flat in the order of PdnnXi (all three from
 * pdnn_constants.h) */
#define PDNN_NS_MAX ((1 + PDNN_NROLES + 2) * PDNN_K + 2 * PDNN_KK)
#define PDNN_NLAG_MAX (PDNN_NS_MAX - PDNN_K) /* lag states at most */
#define PDNN_RATE_BUF 2048       /* recorded (t, quiescence) points of one transient for the rate fit */
#if PDNN_DP_STAGES > PDNN_ARK_STAGES
#error "the stage buffer holds PDNN_ARK_STAGES stages: DOPRI5 needs more"
#endif

/* The unit draws xi in [-1, 1] of one board (realization.realize, the same order and shapes:
 * k x k row-major for the multipliers and their summer inputs, k x PDNN_XI_COLS_G2 / _G3 / _G5
 * for g2, g3, g5; PDNN_XI_FIELDS of pdnn_constants.h lists them).
 * The FMUs use the tables of model_data.h; the ctypes kernel passes other boards' draws. */
#define PDNN_XI_MEMBER(name, count) const double *name;
typedef struct {
    PDNN_XI_FIELDS(PDNN_XI_MEMBER)
} PdnnXi;

/* the parameters P_LAMBDA ... P_TOL, P_NPAR of them, come from pdnn_constants.h
 * (the order of pdnn_circuit.native.header.PARAMETERS) */
#if PDNN_NPAR != P_NPAR
#error "model_data.h does not match model.h (number of parameters)"
#endif

/* the FMI 2 (VR_*) and FMI 3 (VR3_*) value references come from pdnn_constants.h
 * (pdnn_circuit.native.constants.FMI_VARIABLES, the layout of modelDescription.xml) */
#define PDNN_NIN VR_D /* number of scalar inputs */

typedef struct {
    /* parameters and inputs (problem units) */
    double par[P_NPAR];
    int max_steps;
    double M[PDNN_KK], p[PDNN_K], lo[PDNN_K], hi[PDNN_K];
    int inputs_changed;

    /* component values (volts), set by pdnn_program from par, inputs and xi */
    int bw;               /* summers have poles (finite GBW): 5k lag states */
    int ibw;              /* integrator op-amp poles (finite int_gbw): k lag states ri */
    int rec;              /* limiter overdrive recovery (lim_recovery > 0): k lag states q */
    int mbw;              /* multiplier poles (finite mul_bandwidth): lag states mA, mB ... */
    int mpp;              /* ... one per product (a finite mul_slew_rate: 2 k^2), else row sums (2k) */
    int lags;             /* any of the four: the IMEX integrator (ARK), else DOPRI5 */
    int ns;               /* number of states */
    int off_ri, off_q, off_ma, off_mb; /* offsets of those lag blocks in the state (where present) */
    double rail, A0, sr;  /* rail (inf = none), integrator DC gain, slew per lambda */
    double xr, srm;       /* multiplier input range (V, inf = none), output slew per lambda (inf = none) */
    double knee;
    double stiff;         /* sigma (1 + sigma), sigma ~ ||M||_2: the fastest rate (per lambda), ideal.stiffness */
    double MA[PDNN_KK], GA[PDNN_KK], gsA[PDNN_KK], omA[PDNN_KK], cA[PDNN_K], maxMA[PDNN_K];
    double MB[PDNN_KK], GB[PDNN_KK], gsB[PDNN_KK], omB[PDNN_KK], cB[PDNN_K], maxMB[PDNN_K];
    double maxomA, maxomB;
    /* nonzero programmed weights per row (CSR): a multiplier of weight exactly 0 outputs its
     * offset, which the constants cA, cB already hold, so the products skip it */
    int nzA_ptr[PDNN_K + 1], nzA_col[PDNN_KK], nzB_ptr[PDNN_K + 1], nzB_col[PDNN_KK];
    double nzA_G[PDNN_KK], nzB_G[PDNN_KK];
    double o1[PDNN_K], g2[PDNN_XI_COLS_G2 * PDNN_K], o2[PDNN_K], g3[PDNN_XI_COLS_G3 * PDNN_K], o3[PDNN_K];
    double o4[PDNN_K], g5[PDNN_XI_COLS_G5 * PDNN_K], o5[PDNN_K];
    double p_v[PDNN_K], lo_v[PDNN_K], hi_v[PDNN_K];
    double lam_ratio[PDNN_K], oI[PDNN_K];
    double tau[PDNN_NLAG_MAX]; /* the time constant of each lag state (units of lambda, 0: none),
                                * state K + i at tau[i]: the summers' rows in role order first */

    /* state */
    int started;          /* the state has been initialised (first doStep) */
    double y[PDNN_NS_MAX];
    double f[PDNN_NS_MAX];
    double t;             /* FMU time, s */
    double h;             /* next ODE step proposal, units of lambda (0: estimate) */
    double t_change;      /* time the inputs last changed, s */
    int settled;
    double settle_time;   /* s; frozen when settled */
    double q_last;        /* quiescence (V) at the last accepted step point (settle-time interpolation) */
    long steps;           /* accepted + rejected ODE steps since instantiation */

    /* convergence record of the present transient: quiescence (V) at accepted step points,
     * circuit seconds since the inputs changed; every rate_stride-th point once the buffer
     * has been thinned (emulator.ModelRun.convergence_rate fits the same points) */
    int rate_n, rate_stride;
    long rate_count;
    double rate_qmax;     /* peak quiescence of the transient (all points, thinned or not) */
    double rate_t[PDNN_RATE_BUF], rate_q[PDNN_RATE_BUF];

    /* scratch (not part of the meaningful state): every work array of the core lives here,
     * on the heap with the instance, so that no model-sized data is on the stack */
    double stage[PDNN_ARK_STAGES][PDNN_NS_MAX]; /* DOPRI5 or ARK5(4)8L stages (ARK: f_E on the
                                                 * integrators, f_I on the poles) */
    double ytmp[PDNN_NS_MAX];
    double w_Y[PDNN_NS_MAX];      /* an ARK implicit stage */
    double w_ev[PDNN_NS_MAX];     /* the ARK error estimate */
    double w_lag[PDNN_NLAG_MAX];         /* the ARK lag weights of a step */
    double w_nets[PDNN_NROLES * PDNN_K]; /* rhs, ARK stage: the nets Md, s, e, MTe, r */
    double w_tg[PDNN_K];          /* rhs, ARK stage: a multiplier bank's outputs */
    double w_xin[PDNN_K];         /* a multiplier bank's inputs after the input clip */
    double w_pow[3 * PDNN_K];     /* program: the power iteration's vectors */
} PdnnModel;

/* status codes of the core */
enum { PDNN_OK = 0, PDNN_ERROR = 1 };

/* FMU state (fmi2.c, fmi3.c): a header naming the FMU and its sizes, then the model.  Its
 * serialized form is these bytes followed by the 64-bit FNV-1a hash of them (8 bytes, host
 * byte order); a state is restored only if every byte checks (pdnn_state_deserialize). */
#define PDNN_STATE_MAGIC 0x534e4450u /* "PDNS" */
#define PDNN_STATE_VERSION 3u        /* 3: instantiation token, sizes and checksum (2: magic only) */
#define PDNN_TOKEN_MAX 64            /* GUID / instantiationToken, NUL-padded */
typedef struct {
    uint32_t magic, version;
    uint32_t fmi_version;            /* 2 or 3: the API layer that saved it */
    int32_t fmi_state;               /* the API layer's instance state */
    char token[PDNN_TOKEN_MAX];
    uint64_t k, n, nin, npar;        /* PDNN_K, PDNN_N, PDNN_NIN, P_NPAR */
    uint64_t model_size, state_size; /* sizeof(PdnnModel), sizeof(PdnnState) */
} PdnnStateHeader;
typedef struct {
    PdnnStateHeader h;
    PdnnModel m;
} PdnnState;
#define PDNN_STATE_BYTES (sizeof(PdnnState) + sizeof(uint64_t)) /* serialized size */

/* 64-bit FNV-1a of n bytes */
uint64_t pdnn_fnv1a64(const void *p, size_t n);
/* Fill s from the model and the API layer's state. */
void pdnn_state_save(PdnnState *s, const PdnnModel *m, const char *token, int fmi_version, int fmi_state);
/* Check a state in memory: its header is this FMU's (magic, version, token, API version,
 * sizes, 0 <= fmi_state < n_fmi_states).  PDNN_OK, or PDNN_ERROR with a message. */
int pdnn_state_check_header(const PdnnState *s, const char *token, int fmi_version, int n_fmi_states, char *msg,
                            int len);
/* Write the PDNN_STATE_BYTES bytes of a state. */
void pdnn_state_serialize(const PdnnState *s, unsigned char *bytes);
/* Read size bytes into s: refused (PDNN_ERROR with a message, s unspecified) unless the size
 * is PDNN_STATE_BYTES, the checksum matches, the header is this FMU's and the model's
 * sizes, indices and flags are consistent (pdnn_check_model_state). */
int pdnn_state_deserialize(const unsigned char *bytes, size_t size, PdnnState *s, const char *token,
                           int fmi_version, int n_fmi_states, char *msg, int len);
/* The invariants of a model that memory safety rests on (state sizes, the nonzero-weight
 * index lists, the rate buffer) and its parameters and inputs are not NaN / in range. */
int pdnn_check_model_state(const PdnnModel *m, char *msg, int len);

void pdnn_defaults(PdnnModel *m);
/* Check parameters, and the inputs M against mul_range; returns PDNN_OK or PDNN_ERROR with a
 * message in msg. */
int pdnn_check_parameters(const PdnnModel *m, char *msg, int len);
/* Check one input value (flat input index of M, p, lo, hi); returns PDNN_OK or PDNN_ERROR. */
int pdnn_check_input(unsigned idx, double value, char *msg, int len);
/* Check an input value against the parameters too: |M[i,j]| <= mul_range. */
int pdnn_check_input_range(const PdnnModel *m, unsigned idx, double value, char *msg, int len);
/* Set one input (flat index < PDNN_NIN) after checking it (pdnn_check_input_range); a new
 * value takes effect at the start of the next step.  Returns PDNN_OK or PDNN_ERROR with a
 * message (nothing is set). */
int pdnn_set_input(PdnnModel *m, unsigned idx, double value, char *msg, int len);
double pdnn_get_input(const PdnnModel *m, unsigned idx);
/* Set parameter i (< P_NPAR); NaN is refused at once, the range at pdnn_check_parameters. */
int pdnn_set_parameter(PdnnModel *m, int i, double value, char *msg, int len);
/* Check the arguments of a doStep (finite, step >= 0, the communication point matches the
 * FMU time); returns PDNN_OK or PDNN_ERROR with a message. */
int pdnn_check_step(const PdnnModel *m, double t_comm, double H, char *msg, int len);
/* Integrate over H seconds from the current time (inputs applied at its start), on the
 * board of model_data.h (not in a PDNN_RUNTIME_BOARD build) or on the board xi. */
#ifndef PDNN_RUNTIME_BOARD
int pdnn_do_step(PdnnModel *m, double H, char *msg, int len);
#endif
int pdnn_do_step_board(PdnnModel *m, const PdnnXi *xi, double H, char *msg, int len);
/* the PdnnXi of a flat array of PDNN_NXI draws (the order of PdnnXi) */
void pdnn_xi_from_flat(PdnnXi *xi, const double *flat);
/* Outputs */
double pdnn_output_d(const PdnnModel *m, int i);
double pdnn_residual(const PdnnModel *m);
double pdnn_settle_time(const PdnnModel *m);
/* fitted exponential decay rate (1/s) of the quiescence over the present transient; NaN
 * with fewer than PDNN_RATE_FIT_MIN_POINTS points between PDNN_RATE_FIT_TOP of its peak
 * and the floor tol */
double pdnn_convergence_rate(const PdnnModel *m);

#endif
