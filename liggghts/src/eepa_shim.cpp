/*
 * eepa_shim.cpp — the out-of-line parts of the eepa LIGGGHTS models: property readers, the
 * library check and the messages that stop a run.
 */
#include "eepa_shim.h"

#include <cstdio>
#include <cstring>
#include <sstream>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "lammps.h"
#include "update.h"

namespace EepaShim {

const char *const LOADING_STIFFNESS = "eepaLoadingStiffness";
const char *const UNLOADING_STIFFNESS = "eepaUnloadingStiffness";
const char *const ADHESION_STIFFNESS = "eepaAdhesionStiffness";
const char *const OVERLAP_EXPONENT = "eepaOverlapExponent";
const char *const ADHESION_EXPONENT = "eepaAdhesionExponent";
const char *const PULL_OFF_FORCE = "eepaPullOffForce";
const char *const TANGENTIAL_STIFFNESS_RATIO = "eepaTangentialStiffnessRatio";
const char *const RESTITUTION = "coefficientRestitution";

#define EEPA_PAIR_PROPERTY(CREATOR, NAME)                                                   \
    MatrixProperty *CREATOR(PropertyRegistry &registry, const char *caller, bool)          \
    {                                                                                       \
        return MODEL_PARAMS::createPerTypePairProperty(registry, NAME, caller);             \
    }

EEPA_PAIR_PROPERTY(createLoadingStiffness, LOADING_STIFFNESS)
EEPA_PAIR_PROPERTY(createUnloadingStiffness, UNLOADING_STIFFNESS)
EEPA_PAIR_PROPERTY(createAdhesionStiffness, ADHESION_STIFFNESS)
EEPA_PAIR_PROPERTY(createOverlapExponent, OVERLAP_EXPONENT)
EEPA_PAIR_PROPERTY(createAdhesionExponent, ADHESION_EXPONENT)
EEPA_PAIR_PROPERTY(createPullOffForce, PULL_OFF_FORCE)
EEPA_PAIR_PROPERTY(createTangentialStiffnessRatio, TANGENTIAL_STIFFNESS_RATIO)
EEPA_PAIR_PROPERTY(createRestitution, RESTITUTION)

#undef EEPA_PAIR_PROPERTY

namespace {

/* The deck property that sets a field of eepa_params (eepa_last_error_param's code), or NULL
 * for a field no property sets (the sub-model choices come from the pair style's words). */
const char *deck_property(int32_t param)
{
    switch (param) {
    case EEPA_PARAM_LOADING_STIFFNESS: return LOADING_STIFFNESS;
    case EEPA_PARAM_UNLOADING_STIFFNESS: return UNLOADING_STIFFNESS;
    case EEPA_PARAM_ADHESION_STIFFNESS: return ADHESION_STIFFNESS;
    case EEPA_PARAM_OVERLAP_EXPONENT: return OVERLAP_EXPONENT;
    case EEPA_PARAM_ADHESION_EXPONENT: return ADHESION_EXPONENT;
    case EEPA_PARAM_PULL_OFF_FORCE: return PULL_OFF_FORCE;
    case EEPA_PARAM_TANGENTIAL_STIFFNESS_RATIO: return TANGENTIAL_STIFFNESS_RATIO;
    case EEPA_PARAM_RESTITUTION: return RESTITUTION;
    case EEPA_PARAM_FRICTION: return "coefficientFriction";
    case EEPA_PARAM_ROLLING_FRICTION: return "coefficientRollingFriction";
    default: return NULL;
    }
}

bool library_announced = false;

/* error->one for a message that must survive: LIGGGHTS' Error::one writes it to the screen
 * only, unflushed, and aborts, so through a pipe or into a -screen file it is lost, and it
 * never reaches the log. Write it to both and flush, then let error->one abort with the
 * screen set aside (it would print the line a second time). */
void stop_one(LAMMPS_NS::LAMMPS *lmp, const char *file, int line, const std::string &text)
{
    const int me = lmp->comm->me;
    if (lmp->screen) {
        fprintf(lmp->screen, "ERROR on proc %d: %s (%s:%d)\n", me, text.c_str(), file, line);
        fflush(lmp->screen);
    }
    if (lmp->logfile) {
        fprintf(lmp->logfile, "ERROR on proc %d: %s (%s:%d)\n", me, text.c_str(), file, line);
        fflush(lmp->logfile);
    }
    lmp->screen = NULL;
    lmp->error->one(file, line, text.c_str());
}

} // namespace

void check_library(LAMMPS_NS::LAMMPS *lmp)
{
    const uint32_t library_abi = eepa_abi_version();
    if (library_abi != EEPA_ABI_VERSION) {
        std::ostringstream message;
        message << "eepa: the contact-law library has ABI version " << library_abi
                << " but this LIGGGHTS plugin was built against eepa.h ABI version "
                << EEPA_ABI_VERSION << " (" << eepa_version()
                << "): rebuild the plugin (cargo build --release -p eepa-liggghts)";
        lmp->error->all(FLERR, message.str().c_str());
    }
    if (!library_announced) {
        library_announced = true;
        if (lmp->comm->me == 0) {
            if (lmp->screen)
                fprintf(lmp->screen, "eepa: LIGGGHTS plugin, contact law %s (ABI %u)\n", eepa_version(), library_abi);
            if (lmp->logfile)
                fprintf(lmp->logfile, "eepa: LIGGGHTS plugin, contact law %s (ABI %u)\n", eepa_version(), library_abi);
        }
    }
}

const char *newton_flag(LAMMPS_NS::LAMMPS *lmp, uint32_t index)
{
    // The law's own history layout does not depend on the values of the parameters: the
    // defaults, with no tangential or rolling model, give the normal law's share.
    eepa_params params;
    eepa_prepared prepared;
    int32_t flips = 0;
    eepa_default_params(&params);
    params.tangential_model = EEPA_TANGENTIAL_OFF;
    params.rolling_model = EEPA_ROLLING_OFF;
    if (eepa_prepare(&params, &prepared) != EEPA_OK || eepa_history_flips(&prepared, index, &flips) != EEPA_OK) {
        std::ostringstream message;
        message << "eepa: the contact law did not declare history value " << index << ": " << eepa_last_error();
        lmp->error->all(FLERR, message.str().c_str());
    }
    return flips ? "1" : "0";
}

void PreparedTable::resize(int max_type)
{
    stride_ = max_type + 1;
    eepa_prepared unprepared;
    std::memset(&unprepared, 0, sizeof(unprepared));
    table_.assign(static_cast<size_t>(stride_) * stride_, unprepared);
}

void PreparedTable::prepare(LAMMPS_NS::LAMMPS *lmp, const char *model, int itype, int jtype,
                            const eepa_params &params)
{
    eepa_prepared &slot = table_[itype * stride_ + jtype];
    const int32_t status = eepa_prepare(&params, &slot);
    if (status == EEPA_OK) return;

    const std::string detail = eepa_last_error();
    const char *property = deck_property(eepa_last_error_param());
    std::ostringstream message;
    message << "eepa (" << model << "): type pair " << itype << " " << jtype << ": ";
    if (property)
        message << "property " << property << ": ";
    message << (detail.empty() ? eepa_status_message(status) : detail.c_str());
    lmp->error->all(FLERR, message.str().c_str());
}

void contact_failed(LAMMPS_NS::LAMMPS *lmp, const char *model, int32_t status, int itype, int jtype)
{
    const std::string detail = eepa_last_error();
    std::ostringstream message;
    message << "eepa (" << model << "): the law refused a contact between types " << itype
            << " and " << jtype << ": " << (detail.empty() ? eepa_status_message(status) : detail.c_str());
    stop_one(lmp, FLERR, message.str());
}

void contact_unstable(LAMMPS_NS::LAMMPS *lmp, const char *model, const eepa_prepared &law, int i, int j,
                      bool is_wall, double overlap, double travel, double radius, double effective_mass)
{
    std::ostringstream message;
    message.precision(4);
    message << "eepa (" << model << "): unstable run at step " << lmp->update->ntimestep << ": the contact of atom "
            << lmp->atom->tag[i];
    if (is_wall)
        message << " with a wall";
    else
        message << " and atom " << lmp->atom->tag[j];
    if (overlap > EEPA_MAX_OVERLAP_FRACTION * radius)
        message << " overlaps by " << overlap << " m, " << 100.0 * overlap / radius << " % of the smaller radius "
                << radius << " m (the limit is " << 100.0 * EEPA_MAX_OVERLAP_FRACTION << " %)";
    else
        message << " closes or opens by " << travel << " m in one step, " << 100.0 * travel / radius
                << " % of the smaller radius " << radius << " m (the limit is " << 100.0 * EEPA_MAX_STEP_FRACTION << " %)";
    // The estimate eepa-dem reports too: the unloading branch's spring at 1 % of the radius,
    // m* = the contact's (two bodies of 2 m* each).
    eepa_timestep_estimate estimate;
    const double dt = lmp->update->dt;
    if (eepa_stable_timestep(&law, 2.0 * effective_mass, 2.0 * effective_mass, 0.01 * radius, &estimate) == EEPA_OK) {
        message << "; the time step " << dt << " s is " << dt / estimate.spring_damped
                << " x this contact's stable estimate " << estimate.spring_damped << " s (2 sqrt(m*/k) of the unloading branch)";
        if (dt > estimate.spring_damped)
            message << ": the integration is unstable; reduce the time step below the estimate";
        else
            message << ": a particle with several stiff contacts can be unstable below the one-contact estimate (reduce the time step), or the contacts are too soft for the loads";
    }
    stop_one(lmp, FLERR, message.str());
}

} // namespace EepaShim
