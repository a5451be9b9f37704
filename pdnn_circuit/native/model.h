/* PDNN circuit core: the right-hand side of pdnn_circuit.emulator.CircuitModel and an
 * adaptive Dormand-Prince 5(4) integrator with the emulator's quiescence rule.
 *
 * Hand-written and static; every size and table comes from the generated header
 * model_data.h (k, n, structure masks, unit draws xi, default inputs and parameters),
 * which pdnn_circuit.fmu.export renders from the same Netlist and Realization objects
 * the Python emulator runs.  Time inside the integrator is in units of the nominal
 * lambda; voltages are volts; the FMI inputs and outputs are problem units.
 */
#ifndef PDNN_MODEL_H
#define PDNN_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "model_data.h"

/* the core indexes the k x k arrays with int */
#if PDNN_K > 46340
#error "k > 46340: k*k does not fit an int"
#endif

#define PDNN_KK (PDNN_K * PDNN_K)
#define PDNN_NS_MAX (6 * PDNN_K)
#define PDNN_INF_THRESHOLD 1e30 /* |x| >= 1e30 means infinite (thresholds, ideal gains) */
#define PDNN_RATE_BUF 2048       /* recorded (t, quiescence) points of one transient for the rate fit */
/* number of unit draws xi of one board, flat in the order of PdnnXi */
#define PDNN_NXI (6 * PDNN_KK + 16 * PDNN_K)

/* The unit draws xi in [-1, 1] of one board (realization.realize, the same order and shapes:
 * k x k row-major for the multipliers and their summer inputs, k x 3 / k x 2 for g2, g3, g5).
 * The FMUs use the tables of model_data.h; the ctypes kernel passes other boards' draws. */
typedef struct {
    const double *gmA, *omA, *gsA, *o1, *g2, *o2, *dlo, *dhi, *g3, *o3;
    const double *gmB, *omB, *gsB, *o4, *g5, *o5, *lam_ratio, *oI;
} PdnnXi;

/* parameters, in the order of pdnn_circuit.fmu.export.PARAMETERS */
enum {
    P_LAMBDA = 0, P_LAM_TOL, P_INT_DC_GAIN, P_INT_OFFSET, P_SLEW_RATE, P_SUM_GAIN_TOL,
    P_SUM_OFFSET, P_GBW, P_MUL_GAIN_TOL, P_MUL_OFFSET, P_LIM_THRESHOLD_TOL, P_LIM_KNEE,
    P_RAIL, P_KAPPA, P_TOL
};
#define P_NPAR 15
#if PDNN_NPAR != P_NPAR
#error "model_data.h does not match model.h (number of parameters)"
#endif

/* FMI 2 value references (the same layout is written into modelDescription.xml).  The
 * inputs' references VR_M ... VR_D - 1 double as the core's flat input index (M row-major,
 * then p, lo, hi) that pdnn_set_input and pdnn_get_input take. */
#define VR_M 0u
#define VR_P ((unsigned)PDNN_KK)
#define VR_LO (VR_P + PDNN_K)
#define VR_HI (VR_LO + PDNN_K)
#define VR_D (VR_HI + PDNN_K)
#define VR_RESIDUAL (VR_D + PDNN_K)
#define VR_SETTLE_TIME (VR_RESIDUAL + 1u)
#define VR_PAR (VR_SETTLE_TIME + 1u)
#define VR_SETTLED (VR_PAR + P_NPAR)
#define VR_MAX_STEPS (VR_SETTLED + 1u)
#define VR_SEED (VR_MAX_STEPS + 1u)
#define VR_KCONST (VR_SEED + 1u)
#define VR_NCONST (VR_KCONST + 1u)
#define VR_STEPS (VR_NCONST + 1u)
#define VR_RATE (VR_STEPS + 1u) /* convergence_rate, appended so earlier references stay put */
#define VR_COUNT (VR_RATE + 1u)
#define PDNN_NIN VR_D /* number of scalar inputs */

/* FMI 3 value references: one per (array) variable, mirrored by
 * pdnn_circuit.fmu.export.variable_names(k, fmi_version=3) */
#define VR3_TIME 0u
#define VR3_M 1u           /* k x k, row-major */
#define VR3_P 2u           /* k */
#define VR3_LO 3u          /* k */
#define VR3_HI 4u          /* k */
#define VR3_D 5u           /* k */
#define VR3_RESIDUAL 6u
#define VR3_SETTLE_TIME 7u
#define VR3_PAR 8u         /* P_NPAR Float64 parameters */
#define VR3_SETTLED (VR3_PAR + P_NPAR)
#define VR3_MAX_STEPS (VR3_SETTLED + 1u)
#define VR3_SEED (VR3_MAX_STEPS + 1u)
#define VR3_KCONST (VR3_SEED + 1u)
#define VR3_NCONST (VR3_KCONST + 1u)
#define VR3_STEPS (VR3_NCONST + 1u)
#define VR3_RATE (VR3_STEPS + 1u) /* convergence_rate (Float64) */
#define VR3_COUNT (VR3_RATE + 1u)

typedef struct {
    /* parameters and inputs (problem units) */
    double par[P_NPAR];
    int max_steps;
    double M[PDNN_KK], p[PDNN_K], lo[PDNN_K], hi[PDNN_K];
    int inputs_changed;

    /* component values (volts), set by pdnn_program from par, inputs and xi */
    int bw;               /* summers have poles (finite GBW): 6k states, else k */
    int ns;               /* number of states */
    double rail, A0, sr;  /* rail (inf = none), integrator DC gain, slew per lambda */
    double knee;
    double stiff;         /* sigma (1 + sigma), sigma ~ ||M||_2: the fastest rate (per lambda), pdnn.stiffness */
    double MA[PDNN_KK], GA[PDNN_KK], gsA[PDNN_KK], omA[PDNN_KK], cA[PDNN_K], maxMA[PDNN_K];
    double MB[PDNN_KK], GB[PDNN_KK], gsB[PDNN_KK], omB[PDNN_KK], cB[PDNN_K], maxMB[PDNN_K];
    double maxomA, maxomB;
    /* nonzero programmed weights per row (CSR): a multiplier of weight exactly 0 outputs its
     * offset, which the constants cA, cB already hold, so the products skip it */
    int nzA_ptr[PDNN_K + 1], nzA_col[PDNN_KK], nzB_ptr[PDNN_K + 1], nzB_col[PDNN_KK];
    double nzA_G[PDNN_KK], nzB_G[PDNN_KK];
    double o1[PDNN_K], g2[3 * PDNN_K], o2[PDNN_K], g3[2 * PDNN_K], o3[PDNN_K];
    double o4[PDNN_K], g5[2 * PDNN_K], o5[PDNN_K];
    double p_v[PDNN_K], lo_v[PDNN_K], hi_v[PDNN_K];
    double lam_ratio[PDNN_K], oI[PDNN_K], tau[5 * PDNN_K];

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
    double stage[8][PDNN_NS_MAX]; /* DOPRI5: 7 stages; ARK5(4)8L: 8 (f_E on the integrators, f_I on the poles) */
    double ytmp[PDNN_NS_MAX];
    double w_Y[PDNN_NS_MAX];      /* an ARK implicit stage */
    double w_ev[PDNN_NS_MAX];     /* the ARK error estimate */
    double w_lag[5 * PDNN_K];     /* the ARK lag weights of a step */
    double w_nets[5 * PDNN_K];    /* rhs: the nets Md, s, e, MTe, r */
    double w_tg[PDNN_K];          /* rhs, ARK stage: a multiplier bank's outputs */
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
/* Check parameters; returns PDNN_OK or PDNN_ERROR with a message in msg. */
int pdnn_check_parameters(const PdnnModel *m, char *msg, int len);
/* Check one input value (flat input index of M, p, lo, hi); returns PDNN_OK or PDNN_ERROR. */
int pdnn_check_input(unsigned idx, double value, char *msg, int len);
/* Set one input (flat index < PDNN_NIN) after checking it; a new value takes effect at the
 * start of the next step.  Returns PDNN_OK or PDNN_ERROR with a message (nothing is set). */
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
 * with fewer than 4 points between 10 % of its peak and the floor tol */
double pdnn_convergence_rate(const PdnnModel *m);

#endif
