/*
 * eepa.h — the C ABI of the eepa contact law (elasto-plastic adhesive DEM contact).
 *
 * This header is the contract between the Rust library (rust/eepa-capi, built as
 * libeepa_capi.{so,a}) and every C or C++ caller (the LIGGGHTS shim, the C test program).
 * The Rust declarations are generated from this file by bindgen, so the two cannot drift.
 *
 * Conventions
 *  - SI units throughout. Stiffnesses are in N/m^n (loading, unloading) and N/m^chi (adhesion).
 *  - Normal force is positive when repulsive. The normal unit vector points from body j to
 *    body i (en = (xi - xj)/|xi - xj|), and the normal relative velocity is
 *    vn = (vi - vj).en, so vn < 0 while the bodies approach (LIGGGHTS' sign convention).
 *  - Every function returns an eepa_status; EEPA_OK is 0. On error nothing is written to the
 *    output struct or the history, and eepa_last_error() gives a one-line message that names
 *    the offending parameter or input and the rule it broke; for a parameter,
 *    eepa_last_error_param() gives it as an eepa_param code.
 *  - No function ever aborts or unwinds into the caller: a Rust panic is caught and reported
 *    as EEPA_ERR_INTERNAL. A null pointer is answered with EEPA_ERR_NULL_POINTER.
 *  - Functions are thread-safe; eepa_last_error() is per thread.
 */
#ifndef EEPA_H
#define EEPA_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped on every incompatible change of a struct or function below. Callers compare it
 * with eepa_abi_version() at start-up and refuse to run on a mismatch. */
#define EEPA_ABI_VERSION 4u

/* Most history doubles any configuration needs (see eepa_history_size). */
#define EEPA_MAX_HISTORY 7u

/* The largest overlap a run should accept, as a fraction of the smaller radius of the two
 * bodies (the sphere's radius at a wall): the instability limit both engines stop at, where
 * the smaller sphere's centre reaches the other's surface. An integration above its stable
 * time step (eepa_stable_timestep) grows the overlaps geometrically and crosses it within a
 * few steps, long before a value overflows. (A constant: adding it changes no struct or
 * function of this ABI.) */
#define EEPA_MAX_OVERLAP_FRACTION 1.0

/* The largest approach or separation per step of a contact, |vn| dt, as a fraction of the
 * smaller radius: a contact that bounces its bodies apart faster than it can be resolved
 * (energy pumped into the bounces of an unstable integration) is stopped there. */
#define EEPA_MAX_STEP_FRACTION 0.5

typedef enum eepa_status {
    EEPA_OK = 0,
    EEPA_ERR_NULL_POINTER = 1,   /* a required pointer argument was NULL */
    EEPA_ERR_INVALID_PARAM = 2,  /* a parameter broke a rule (k1 > 0, k2 >= k1, ...) */
    EEPA_ERR_INVALID_INPUT = 3,  /* a non-finite or out-of-range input (NaN, inf, r <= 0) */
    EEPA_ERR_NOT_PREPARED = 4,   /* an eepa_prepared that eepa_prepare did not fill */
    EEPA_ERR_OUT_OF_RANGE = 5,   /* an index past the end (history slot) */
    EEPA_ERR_INTERNAL = 6        /* a bug in eepa (a caught panic); please report it */
} eepa_status;

/* Tangential sub-model. */
typedef enum eepa_tangential_model {
    EEPA_TANGENTIAL_OFF = 0,
    EEPA_TANGENTIAL_HISTORY = 1,    /* LIGGGHTS `tangential history`: spring + Coulomb limit */
    EEPA_TANGENTIAL_NO_HISTORY = 2  /* LIGGGHTS `tangential no_history`: viscous, Coulomb limit */
} eepa_tangential_model;

/* Rolling-friction sub-model. */
typedef enum eepa_rolling_model {
    EEPA_ROLLING_OFF = 0,
    EEPA_ROLLING_CDT = 1,   /* LIGGGHTS `cdt`: mu_r * kn*delta * R*, relative spin, no torsion */
    EEPA_ROLLING_EDEM = 2,  /* the paper's (EDEM's default): mu_r |Fn| R_i along each own spin */
    EEPA_ROLLING_EPSD2 = 3, /* LIGGGHTS `epsd2`: elastic-plastic spring, kr = kt R*^2 */
    EEPA_ROLLING_EDEM_IMPLICIT = 4, /* `edem/implicit`: no torque; each body's bound share
                                     * mu_r |Fn| R_i, applied by eepa_implicit_spin_kick */
    EEPA_ROLLING_EPSD = 5   /* LIGGGHTS `epsd`: elastic-plastic spring, kr = 2.25 kn mu_r^2 R*^2,
                             * with a dashpot eta_r 2 sqrt(I kr) while the spring holds */
} eepa_rolling_model;

/* Which normal force bounds the tangential force and the rolling torque. */
typedef enum eepa_friction_limit {
    EEPA_FRICTION_COULOMB = 0,  /* mu |Fn| (LIGGGHTS `tangential history`) */
    EEPA_FRICTION_EEPA = 1,     /* mu |Fn + kadh delta^chi - f0| (Thakur et al. 2014) */
    EEPA_FRICTION_REPULSIVE = 2 /* mu max(Fn, 0): none while the contact pulls */
} eepa_friction_limit;

/* A field of eepa_params: which one a failed eepa_prepare was about (eepa_last_error_param). */
typedef enum eepa_param {
    EEPA_PARAM_NONE = 0,                  /* the last failure was not about a parameter */
    EEPA_PARAM_LOADING_STIFFNESS = 1,
    EEPA_PARAM_UNLOADING_STIFFNESS = 2,
    EEPA_PARAM_ADHESION_STIFFNESS = 3,
    EEPA_PARAM_OVERLAP_EXPONENT = 4,
    EEPA_PARAM_ADHESION_EXPONENT = 5,
    EEPA_PARAM_PULL_OFF_FORCE = 6,
    EEPA_PARAM_RESTITUTION = 7,
    EEPA_PARAM_TANGENTIAL_STIFFNESS_RATIO = 8,
    EEPA_PARAM_FRICTION = 9,
    EEPA_PARAM_ROLLING_FRICTION = 10,
    EEPA_PARAM_TANGENTIAL_MODEL = 11,
    EEPA_PARAM_ROLLING_MODEL = 12,
    EEPA_PARAM_FRICTION_LIMIT = 13,
    EEPA_PARAM_TANGENTIAL_DAMPING = 14,
    EEPA_PARAM_ROLLING_VISCOUS_DAMPING = 15
} eepa_param;

/* Branch of the hysteretic normal law the contact was on after the last call. */
typedef enum eepa_branch {
    EEPA_BRANCH_SEPARATED = 0,  /* overlap <= 0: no force, history reset */
    EEPA_BRANCH_VIRGIN = 1,     /* k1 delta^n (Eq. 1, first case) */
    EEPA_BRANCH_ELASTIC = 2,    /* k2 (delta^n - delta_p^n), unloading/reloading */
    EEPA_BRANCH_ADHESIVE = 3    /* -kadh delta^chi */
} eepa_branch;

/* Parameters of one type pair, as a user gives them. */
typedef struct eepa_params {
    double loading_stiffness;          /* k1 > 0, N/m^n */
    double unloading_stiffness;        /* k2 >= k1, N/m^n */
    double adhesion_stiffness;         /* kadh >= 0, N/m^chi */
    double overlap_exponent;           /* n > 0 (1 = the paper's Eq. 2) */
    double adhesion_exponent;          /* chi > 0; 0 means "same as n" */
    double pull_off_force;             /* f0, N, added to the normal force (negative pulls) */
    double restitution;                /* e in (0, 1]; 1 = no viscous damping */
    double tangential_stiffness_ratio; /* kT / k1 > 0 (paper: 2/7) */
    double friction;                   /* sliding friction mu >= 0 */
    double rolling_friction;           /* rolling friction mu_r >= 0 */
    int32_t tangential_model;          /* eepa_tangential_model */
    int32_t rolling_model;             /* eepa_rolling_model */
    int32_t friction_limit;            /* eepa_friction_limit */
    int32_t tangential_damping;        /* 1: viscous tangential damping while sticking (LIGGGHTS default) */
    double rolling_viscous_damping;    /* epsd's damping ratio eta_r >= 0 (coefficientRollingViscousDamping) */
} eepa_params;

/* Doubles of storage eepa_prepared keeps for the validated law. */
#define EEPA_PREPARED_LAW_DOUBLES 32u

/* The validated law of one type pair: filled only by eepa_prepare, which validates the
 * parameters once and keeps the law it derives from them (kernel constants, exponent shape,
 * sub-models) in `law`, in the library's own form, so that no call derives them again.
 * Copy it whole (assignment, memcpy); never write into it. `magic` marks a filled struct. */
typedef struct eepa_prepared {
    uint32_t history_size;             /* doubles of history per contact */
    uint32_t magic;
    double law[EEPA_PREPARED_LAW_DOUBLES]; /* opaque */
} eepa_prepared;

/* One normal contact: what the normal law needs. */
typedef struct eepa_normal_input {
    double overlap;           /* delta = R_i + R_j - |x_i - x_j|, m (> 0 in contact) */
    double normal_velocity;   /* vn = (v_i - v_j).en, m/s (< 0 approaching) */
    double effective_mass;    /* m* = m_i m_j / (m_i + m_j), kg, > 0 */
} eepa_normal_input;

typedef struct eepa_normal_output {
    double force;                /* total normal force Fn = f_hys + f0 + damping, N */
    double friction_normal_force;/* the normal force that bounds the tangential and rolling
                                  * models (LIGGGHTS' sidata.Fn), N: `force`, or with
                                  * EEPA_FRICTION_EEPA Fn + kadh delta^chi - f0 */
    double elastic_force;        /* f_hys + f0 (no damping), N */
    double adhesion_force;       /* kadh delta^chi, N (the magnitude of the adhesive limit; 0 on
                                  * the virgin branch unless EEPA_FRICTION_EEPA needs it) */
    double normal_stiffness;     /* kn that LIGGGHTS rolling models use: k1, N/m^n */
    double tangential_stiffness; /* kT = ratio k1, N/m */
    double normal_damping;       /* gamma_n, kg/s */
    double tangential_damping;   /* gamma_t, kg/s (0 when tangential damping is off) */
    int32_t branch;              /* eepa_branch */
} eepa_normal_output;

/* One particle-particle contact, everything in the global frame. */
typedef struct eepa_contact_input {
    double delta[3];          /* x_i - x_j, m */
    double radius_i, radius_j;/* m, > 0 */
    double mass_i, mass_j;    /* kg, > 0 */
    double velocity_i[3], velocity_j[3];   /* m/s */
    double omega_i[3], omega_j[3];         /* angular velocities, rad/s */
    double dt;                /* time step, s, > 0 (shear history increment) */
    int32_t update_history;   /* 0: evaluate only (LIGGGHTS' shearupdate off) */
} eepa_contact_input;

typedef struct eepa_contact_output {
    double force_i[3];        /* force on body i, N; body j receives -force_i */
    double torque_i[3];       /* torque on body i, N m */
    double torque_j[3];       /* torque on body j, N m */
    double overlap;           /* m */
    double normal_force;      /* signed Fn, N */
    int32_t branch;           /* eepa_branch */
    int32_t sliding;          /* 1 if the Coulomb limit was active */
    double rolling_bound_i;   /* implicit rolling models: body i's share of its rolling bound, N m */
    double rolling_bound_j;   /* the same for body j (0 otherwise, and at a wall) */
} eepa_contact_output;

/* Rolling friction alone (for hosts whose own code computes normal and tangential parts). */
typedef struct eepa_rolling_input {
    double normal[3];         /* en, unit vector from j to i */
    double overlap;           /* m */
    double normal_force;      /* Fn the normal model computed, N */
    double normal_stiffness;  /* kn the normal model set, N/m */
    double tangential_stiffness; /* kt the normal model set, N/m (epsd2) */
    double radius_i, radius_j;/* m; radius_j <= 0 marks a wall */
    double mass_i, mass_j;    /* kg (epsd's dashpot, > 0 there; mass_j is not read at a wall) */
    double omega_i[3], omega_j[3];
    double dt;
    int32_t update_history;
} eepa_rolling_input;

typedef struct eepa_rolling_output {
    double torque_i[3];
    double torque_j[3];
    double bound_i;           /* implicit rolling models: body i's share of its rolling bound
                               * C_i = sum over contacts of mu_r |Fn| R_i, N m (else 0) */
    double bound_j;           /* the same for body j (0 at a wall) */
} eepa_rolling_output;

typedef struct eepa_timestep_estimate {
    double spring;            /* 2 sqrt(m* / k_max): explicit-integration limit of the stiffest branch, s */
    double spring_damped;     /* the same limit reduced by viscous damping, s */
} eepa_timestep_estimate;

/* Version of this ABI (compare with EEPA_ABI_VERSION) and of the library, "eepa X.Y.Z". */
uint32_t eepa_abi_version(void);
const char *eepa_version(void);

/* A static one-line description of a status code; never NULL. */
const char *eepa_status_message(int32_t status);
/* The detailed message of this thread's last failed call ("" if none); valid until the next
 * call on this thread. Never NULL. */
const char *eepa_last_error(void);
/* The eepa_param the last failed call on this thread was about (EEPA_PARAM_NONE if none). */
int32_t eepa_last_error_param(void);

/* Default parameters: the paper's Table 1 (k1 1e3, k2 2.5e4, kadh 600 N/m, n = chi = 1,
 * kT/k1 = 2/7, mu 0.7, mu_r 0.85 EDEM form, e = 1, tangential history). */
int32_t eepa_default_params(eepa_params *out);

/* Validate `params` and fill `out`. Rules: every value finite; k1 > 0; k2 >= k1; kadh >= 0;
 * n > 0; chi >= 0 (0 = n); 0 < e <= 1; ratio > 0; mu, mu_r, eta_r >= 0; enum values known. A
 * broken rule returns EEPA_ERR_INVALID_PARAM, with the field in eepa_last_error_param(). */
int32_t eepa_prepare(const eepa_params *params, eepa_prepared *out);

/* Doubles of contact history a contact needs with these parameters (<= EEPA_MAX_HISTORY),
 * the name and unit of each ("max_overlap [m]", "shear_x [m]", ...), and whether each
 * changes sign seen from the other body of the pair (`flips` 1: the shear displacement and
 * the rolling spring torque; 0: the maximum overlap; LIGGGHTS hosts register a value with
 * that newton flag). History starts as all zeros for a new contact. */
int32_t eepa_history_size(const eepa_prepared *prepared, uint32_t *count);
int32_t eepa_history_name(const eepa_prepared *prepared, uint32_t index, const char **name);
int32_t eepa_history_flips(const eepa_prepared *prepared, uint32_t index, int32_t *flips);

/* Normal force of one contact. `history` points at eepa_history_size doubles (only slot 0,
 * the maximum overlap, is read and written here). */
int32_t eepa_normal_force(const eepa_prepared *prepared, const eepa_normal_input *input,
                          double *history, eepa_normal_output *out);

/* The whole particle-particle contact: normal, tangential and rolling parts, with the same
 * kinematics as LIGGGHTS' default surface model, assembled as LIGGGHTS + eepa and eepa-dem
 * assemble it (the tangential and rolling models read friction_normal_force). */
int32_t eepa_contact(const eepa_prepared *prepared, const eepa_contact_input *input,
                     double *history, eepa_contact_output *out);

/* Rolling torque of the configured rolling model. `history` is the rolling part of the
 * history (3 doubles for epsd and epsd2, may be NULL otherwise). At a wall (radius_j <= 0)
 * cdt, epsd and epsd2 resist omega_i (pass LIGGGHTS' contact spin there for LIGGGHTS' wall form). */
int32_t eepa_rolling_torque(const eepa_prepared *prepared, const eepa_rolling_input *input,
                            double *history, eepa_rolling_output *out);

/* One half-step spin update of fix nve/sphere with an implicit rolling bound: omega (in/out,
 * rad/s) becomes omega* = omega + dtirotate * torque (nve/sphere's update; `torque` is the
 * torque of everything else, N m; dtirotate = dt/2 / (0.4 m R^2)), then stops exactly if
 * |omega*| <= dtirotate * bound, else is shortened by dtirotate * bound along itself.
 * `bound` is the sphere's summed bound (eepa_rolling_output.bound_i), N m, >= 0 (0: plain
 * nve/sphere). Zero components come out as +0.0. Non-finite input, dtirotate <= 0 or a
 * negative bound: EEPA_ERR_INVALID_INPUT and omega is left alone. */
int32_t eepa_implicit_spin_kick(double *omega, const double *torque, double dtirotate, double bound);

/* Stable time-step estimates for two bodies of masses m_i, m_j in contact at `overlap`
 * (the stiffest branch's tangent stiffness is evaluated there when n != 1). */
int32_t eepa_stable_timestep(const eepa_prepared *prepared, double mass_i, double mass_j,
                             double overlap, eepa_timestep_estimate *out);

/* Rayleigh time pi R sqrt(rho / G) / (0.1631 nu + 0.8766), s. */
int32_t eepa_rayleigh_time(double radius, double density, double shear_modulus,
                           double poisson_ratio, double *out);

#ifdef __cplusplus
}
#endif

#endif /* EEPA_H */
