/* Calls every function of eepa.h from C, as a C host would, and checks what comes back.
 * Built and run by tests/c_program.rs; prints one line per failed check and exits non-zero. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "eepa.h"

static int failures = 0;
#define CHECK(cond, ...)                                                     \
    do {                                                                     \
        if (!(cond)) {                                                       \
            failures++;                                                      \
            printf("FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);           \
            printf(__VA_ARGS__);                                             \
            printf(" (last error: %s)\n", eepa_last_error());                \
        }                                                                    \
    } while (0)

int main(void) {
    CHECK(eepa_abi_version() == EEPA_ABI_VERSION, "abi %u", eepa_abi_version());
    CHECK(strncmp(eepa_version(), "eepa ", 5) == 0, "version %s", eepa_version());
    for (int s = 0; s <= 7; ++s) CHECK(eepa_status_message(s) != NULL && eepa_status_message(s)[0], "status %d", s);

    eepa_params params;
    CHECK(eepa_default_params(&params) == EEPA_OK, "defaults");
    CHECK(params.loading_stiffness == 1e3 && params.unloading_stiffness == 2.5e4, "paper k1 k2");
    params.rolling_model = EEPA_ROLLING_EPSD2;

    eepa_prepared prepared;
    memset(&prepared, 0, sizeof prepared);
    uint32_t count = 0;
    CHECK(eepa_history_size(&prepared, &count) == EEPA_ERR_NOT_PREPARED, "unprepared struct refused");
    CHECK(eepa_prepare(&params, &prepared) == EEPA_OK, "prepare");
    CHECK(eepa_history_size(&prepared, &count) == EEPA_OK && count == 7, "history size %u", count);
    const char *name = NULL;
    CHECK(eepa_history_name(&prepared, 0, &name) == EEPA_OK && strcmp(name, "max_overlap [m]") == 0, "name 0");
    CHECK(eepa_history_name(&prepared, 4, &name) == EEPA_OK && strcmp(name, "rolling_torque_x [N m]") == 0, "name 4");
    CHECK(eepa_history_name(&prepared, 7, &name) == EEPA_ERR_OUT_OF_RANGE, "name 7 out of range");
    int32_t flips = -1;
    CHECK(eepa_history_flips(&prepared, 0, &flips) == EEPA_OK && flips == 0, "max overlap keeps its sign");
    CHECK(eepa_history_flips(&prepared, 1, &flips) == EEPA_OK && flips == 1, "shear changes sign");
    CHECK(eepa_history_flips(&prepared, 7, &flips) == EEPA_ERR_OUT_OF_RANGE, "flips 7 out of range");

    /* Normal force: virgin loading to 1e-5 m gives k1 delta = 1e-2 N. */
    double history[EEPA_MAX_HISTORY] = {0};
    eepa_normal_input in = {1e-5, 0.0, 1.1e-6};
    eepa_normal_output out;
    CHECK(eepa_normal_force(&prepared, &in, history, &out) == EEPA_OK, "normal force");
    CHECK(fabs(out.force - 1e-2) < 1e-15 && out.branch == EEPA_BRANCH_VIRGIN, "F = %g", out.force);
    CHECK(out.friction_normal_force == out.force, "Coulomb limit: friction reads Fn (%g)", out.friction_normal_force);
    CHECK(history[0] == 1e-5, "max overlap %g", history[0]);
    CHECK(fabs(out.tangential_stiffness - 1e3 * 2.0 / 7.0) < 1e-9, "kt %g", out.tangential_stiffness);
    in.overlap = 0.5e-5; /* onto the adhesive branch */
    CHECK(eepa_normal_force(&prepared, &in, history, &out) == EEPA_OK && out.branch == EEPA_BRANCH_ADHESIVE, "adhesive");
    CHECK(fabs(out.force + 600.0 * 0.5e-5) < 1e-15, "F = %g", out.force);

    /* Bad inputs: NaN, null, non-positive mass; history untouched on error. */
    double saved = history[0];
    in.overlap = NAN;
    CHECK(eepa_normal_force(&prepared, &in, history, &out) == EEPA_ERR_INVALID_INPUT, "NaN overlap");
    CHECK(strstr(eepa_last_error(), "overlap") != NULL, "message names the input: %s", eepa_last_error());
    CHECK(history[0] == saved, "history untouched");
    in.overlap = 1e-5;
    in.effective_mass = 0.0;
    CHECK(eepa_normal_force(&prepared, &in, history, &out) == EEPA_ERR_INVALID_INPUT, "zero mass");
    CHECK(eepa_normal_force(&prepared, NULL, history, &out) == EEPA_ERR_NULL_POINTER, "null input");
    CHECK(eepa_normal_force(NULL, &in, history, &out) == EEPA_ERR_NULL_POINTER, "null prepared");

    /* Full contact: two spheres overlapping by 1e-5 m along z, i above j. */
    double h[EEPA_MAX_HISTORY] = {0};
    eepa_contact_input c;
    memset(&c, 0, sizeof c);
    c.delta[2] = 1e-3 - 1e-5;
    c.radius_i = c.radius_j = 5e-4;
    c.mass_i = c.mass_j = 2.278e-6;
    c.velocity_i[0] = 0.01;
    c.omega_i[1] = 5.0;
    c.dt = 1e-6;
    c.update_history = 1;
    eepa_contact_output co;
    CHECK(eepa_contact(&prepared, &c, h, &co) == EEPA_OK, "contact");
    CHECK(fabs(co.overlap - 1e-5) < 1e-15 && co.force_i[2] > 0.0, "overlap %g Fz %g", co.overlap, co.force_i[2]);
    CHECK(h[1] != 0.0, "shear history advanced");
    c.delta[2] = 2e-3; /* apart: history cleared */
    CHECK(eepa_contact(&prepared, &c, h, &co) == EEPA_OK && co.branch == EEPA_BRANCH_SEPARATED && h[0] == 0.0, "separated");
    c.radius_j = -1.0;
    CHECK(eepa_contact(&prepared, &c, h, &co) == EEPA_ERR_INVALID_INPUT, "negative radius");

    /* Rolling torque alone, EDEM form on the default parameters. */
    eepa_params edem = params;
    edem.rolling_model = EEPA_ROLLING_EDEM;
    eepa_prepared pe;
    CHECK(eepa_prepare(&edem, &pe) == EEPA_OK, "prepare edem");
    eepa_rolling_input ri;
    memset(&ri, 0, sizeof ri);
    ri.normal[2] = 1.0;
    ri.overlap = 1e-5;
    ri.normal_force = 1e-2;
    ri.radius_i = ri.radius_j = 5e-4;
    ri.omega_i[0] = 2.0;
    ri.dt = 1e-6;
    eepa_rolling_output ro;
    CHECK(eepa_rolling_torque(&pe, &ri, NULL, &ro) == EEPA_OK, "rolling");
    CHECK(fabs(ro.torque_i[0] + 0.85 * 1e-2 * 5e-4) < 1e-18 && ro.torque_j[0] == 0.0, "edem torque %g", ro.torque_i[0]);

    /* epsd: the spring takes kr omega dt with kr = 2.25 kn mu_r^2 R*^2, the dashpot
     * eta_r 2 sqrt(I kr) omega (I = 1.4 Ii Ij / (Ii + Ij), Ii = m R^2) comes on top. */
    eepa_params epsd = params;
    epsd.rolling_model = EEPA_ROLLING_EPSD;
    epsd.rolling_friction = 0.3;
    epsd.rolling_viscous_damping = 0.5;
    eepa_prepared pd;
    CHECK(eepa_prepare(&epsd, &pd) == EEPA_OK, "prepare epsd");
    ri.normal_stiffness = 1e3;
    ri.mass_i = ri.mass_j = 2.278e-6;
    double spring[3] = {0.0, 0.0, 0.0};
    ri.update_history = 1;
    CHECK(eepa_rolling_torque(&pd, &ri, spring, &ro) == EEPA_OK, "epsd");
    const double reff = 2.5e-4, kr = 2.25 * 1e3 * 0.09 * reff * reff;
    const double inertia = 1.4 * 2.278e-6 * 5e-4 * 5e-4 / 2.0;
    CHECK(fabs(spring[0] - kr * 2.0 * 1e-6) < 1e-12 * kr * 2.0 * 1e-6, "epsd spring %g", spring[0]);
    const double expected = spring[0] + 0.5 * 2.0 * sqrt(inertia * kr) * 2.0;
    CHECK(fabs(ro.torque_i[0] + expected) < 1e-12 * expected && ro.torque_j[0] == -ro.torque_i[0], "epsd torque %g", ro.torque_i[0]);
    ri.mass_j = 0.0;
    CHECK(eepa_rolling_torque(&pd, &ri, spring, &ro) == EEPA_ERR_INVALID_INPUT, "epsd without a mass");
    CHECK(strstr(eepa_last_error(), "mass_j"), "%s", eepa_last_error());
    ri.mass_j = 2.278e-6;
    epsd.rolling_viscous_damping = -0.1;
    CHECK(eepa_prepare(&epsd, &pd) == EEPA_ERR_INVALID_PARAM, "negative eta_r");
    CHECK(eepa_last_error_param() == EEPA_PARAM_ROLLING_VISCOUS_DAMPING, "param code %d", eepa_last_error_param());

    /* Time-step estimates. */
    eepa_timestep_estimate est;
    CHECK(eepa_stable_timestep(&prepared, 2.278e-6, 2.278e-6, 1e-5, &est) == EEPA_OK, "timestep");
    CHECK(est.spring > 1e-5 && est.spring < 2e-5, "spring %g", est.spring);
    double tr = 0.0;
    CHECK(eepa_rayleigh_time(5e-4, 4350.0, 1e10, 0.3, &tr) == EEPA_OK && tr > 1e-6 && tr < 1.3e-6, "rayleigh %g", tr);
    CHECK(eepa_rayleigh_time(5e-4, 4350.0, 1e10, 0.7, &tr) == EEPA_ERR_INVALID_INPUT, "bad poisson");

    /* Invalid parameters name the parameter and the rule. */
    eepa_params badp = params;
    badp.unloading_stiffness = 500.0;
    CHECK(eepa_prepare(&badp, &prepared) == EEPA_ERR_INVALID_PARAM, "k2 < k1");
    CHECK(strstr(eepa_last_error(), "unloading_stiffness") && strstr(eepa_last_error(), "k2 >= k1"), "%s", eepa_last_error());
    CHECK(eepa_last_error_param() == EEPA_PARAM_UNLOADING_STIFFNESS, "param code %d", eepa_last_error_param());
    badp = params;
    badp.rolling_model = 9;
    CHECK(eepa_prepare(&badp, &prepared) == EEPA_ERR_INVALID_PARAM, "unknown rolling model");
    CHECK(eepa_last_error_param() == EEPA_PARAM_ROLLING_MODEL, "param code %d", eepa_last_error_param());

    if (failures == 0) printf("abi_check: all checks passed\n");
    return failures == 0 ? 0 : 1;
}
