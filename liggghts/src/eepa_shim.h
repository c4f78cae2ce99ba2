/*
 * eepa_shim.h — what the eepa LIGGGHTS models share: the library check, the per-type-pair
 * table of validated parameters, and the deck names of the properties.
 *
 * The shim is thin on purpose: LIGGGHTS' property registry and settings feed an eepa_params
 * per type pair, eepa_prepare validates it once per run, and the contact loop only packs
 * sidata into the C structs of eepa.h and writes the result back. The physics is in Rust.
 */
#ifndef EEPA_SHIM_H
#define EEPA_SHIM_H

#include "eepa.h"

#include <string>
#include <vector>

#include "global_properties.h"
#include "property_registry.h"

namespace LAMMPS_NS { class LAMMPS; }

namespace EepaShim {

/* Deck names (fix property/global ... peratomtypepair) of the eepa parameters. They carry an
 * `eepa` prefix because edinburgh/stiffness reads ratio-valued properties under the plain
 * names (its `UnloadingStiffness` is k2/k1); ours are the paper's physical values. */
extern const char *const LOADING_STIFFNESS;            /* k1, N/m^n */
extern const char *const UNLOADING_STIFFNESS;          /* k2, N/m^n */
extern const char *const ADHESION_STIFFNESS;           /* kadh, N/m^chi */
extern const char *const OVERLAP_EXPONENT;             /* n */
extern const char *const ADHESION_EXPONENT;            /* chi (0: same as n) */
extern const char *const PULL_OFF_FORCE;               /* f0, N */
extern const char *const TANGENTIAL_STIFFNESS_RATIO;   /* kT / k1 */
extern const char *const RESTITUTION;                  /* LIGGGHTS' coefficientRestitution */

/* Property creators for PropertyRegistry::registerProperty: read the named peratomtypepair
 * property as given, leaving the rules to eepa_prepare (one place for them). */
MatrixProperty *createLoadingStiffness(PropertyRegistry &registry, const char *caller, bool);
MatrixProperty *createUnloadingStiffness(PropertyRegistry &registry, const char *caller, bool);
MatrixProperty *createAdhesionStiffness(PropertyRegistry &registry, const char *caller, bool);
MatrixProperty *createOverlapExponent(PropertyRegistry &registry, const char *caller, bool);
MatrixProperty *createAdhesionExponent(PropertyRegistry &registry, const char *caller, bool);
MatrixProperty *createPullOffForce(PropertyRegistry &registry, const char *caller, bool);
MatrixProperty *createTangentialStiffnessRatio(PropertyRegistry &registry, const char *caller, bool);
MatrixProperty *createRestitution(PropertyRegistry &registry, const char *caller, bool);

/* Refuses (error->all) a law library whose ABI differs from the eepa.h the shim was built
 * with, naming both numbers; prints the library version once, on rank 0. Called by every
 * eepa model's constructor, so a run that names no eepa model never hears of it. */
void check_library(LAMMPS_NS::LAMMPS *lmp);

/* LIGGGHTS' newton flag ("1": the value changes sign when the pair is stored from the other
 * side; "0": it does not) of the normal law's history value `index`, as the law declares it
 * (eepa_history_flips). */
const char *newton_flag(LAMMPS_NS::LAMMPS *lmp, uint32_t index);

/* Validated parameters of every type pair 1..max_type, filled at init. */
class PreparedTable {
public:
    PreparedTable() : stride_(0) {}

    /* Resets to (max_type+1)^2 entries, all unprepared. */
    void resize(int max_type);

    /* Validates `params` for (itype, jtype) and stores it; on a broken rule stops LIGGGHTS
     * with error->all naming the model, the type pair, the property and the rule. */
    void prepare(LAMMPS_NS::LAMMPS *lmp, const char *model, int itype, int jtype,
                 const eepa_params &params);

    const eepa_prepared &at(int itype, int jtype) const { return table_[itype * stride_ + jtype]; }

private:
    std::vector<eepa_prepared> table_;
    int stride_;
};

/* Stops the run (error->one: only the rank that hit it knows) when the law refused one
 * contact's input, e.g. a NaN overlap; it names the model, the particle types and the law's
 * message. Kept out of line: the contact loop only tests the status. */
void contact_failed(LAMMPS_NS::LAMMPS *lmp, const char *model, int32_t status, int itype, int jtype);

/* Stops the run (error->one) for a contact whose overlap exceeds EEPA_MAX_OVERLAP_FRACTION
 * of the smaller radius `radius`, or whose approach or separation in one step `travel`
 * (|vn| dt) exceeds EEPA_MAX_STEP_FRACTION of it: names the step, the atoms (IDs; a wall
 * contact names its atom), what was exceeded, and the time step against this contact's
 * stable estimate 2 sqrt(m* / k) (eepa_stable_timestep). `i`, `j` are local atom indices. */
void contact_unstable(LAMMPS_NS::LAMMPS *lmp, const char *model, const eepa_prepared &law, int i, int j,
                      bool is_wall, double overlap, double travel, double radius, double effective_mass);

} // namespace EepaShim

#endif
