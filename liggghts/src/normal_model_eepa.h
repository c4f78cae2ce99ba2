/*
 * normal_model_eepa.h — LIGGGHTS normal model `eepa`: the elasto-plastic adhesive normal law
 * of the Rust library (eepa.h), as NormalModel<EEPA>.
 *
 *   pair_style gran model eepa tangential history rolling_friction cdt
 *   fix m1 all property/global eepaLoadingStiffness peratomtypepair 1 1000   # k1, N/m^n
 *   ... (eepaUnloadingStiffness, eepaAdhesionStiffness, eepaOverlapExponent,
 *        eepaAdhesionExponent, eepaPullOffForce, eepaTangentialStiffnessRatio,
 *        coefficientRestitution; coefficientFriction / coefficientRollingFriction as the
 *        tangential / rolling models ask)
 *
 * Settings: `tangential_damping on|off` (default on, as LIGGGHTS' own models),
 * `eepaFrictionLimit on|off` (default off: LIGGGHTS' mu |Fn|; on: mu |Fn + kadh delta^chi - f0|,
 * Thakur et al. 2014) and `eepaRepulsiveFriction on|off` (default off; on: mu max(Fn, 0), no
 * friction while the contact pulls), for the tangential and rolling models that read sidata.Fn.
 *
 * The line below is read by the build (style_normal_model.h); 40 is an identifier that
 * LIGGGHTS 3.8 does not use (it takes 0-4 and 8-12).
 */
#ifdef NORMAL_MODEL
NORMAL_MODEL(EEPA,eepa,40)
#else
#ifndef NORMAL_MODEL_EEPA_H_
#define NORMAL_MODEL_EEPA_H_

#include "contact_models.h"
#include "normal_model_base.h"
#include "atom.h"
#include "error.h"
#include "update.h"
#include <cmath>
#include "eepa_shim.h"

namespace LIGGGHTS {
namespace ContactModels {

template<>
class NormalModel<EEPA> : public NormalModelBase
{
public:
    NormalModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c)
        : NormalModelBase(lmp, hsetup, c),
          loading_stiffness(NULL), unloading_stiffness(NULL), adhesion_stiffness(NULL),
          overlap_exponent(NULL), adhesion_exponent(NULL), pull_off_force(NULL),
          tangential_stiffness_ratio(NULL), restitution(NULL),
          // The settings' defaults, also for a pair style re-created from a restart file,
          // which LIGGGHTS builds without parsing settings.
          tangential_damping(true), eepa_friction_limit(false), eepa_repulsive_friction(false)
    {
        EepaShim::check_library(lmp);
        // The law's whole state is the maximum overlap of the contact (eepa_normal_force
        // reads and writes only history slot 0); LIGGGHTS migrates it with the atoms. The
        // law declares it the same seen from either body (newton flag "0"; with "1", as
        // edinburgh registers its deltaMax, LIGGGHTS hands the partner -deltaMax whenever the
        // pair is stored from the other side, after a neighbour rebuild or an exchange).
        history_offset = hsetup->add_history_value("eepaMaxOverlap", EepaShim::newton_flag(lmp, 0));
    }

    void registerSettings(Settings &settings)
    {
        settings.registerOnOff("tangential_damping", tangential_damping, true);
        settings.registerOnOff("eepaFrictionLimit", eepa_friction_limit, false);
        settings.registerOnOff("eepaRepulsiveFriction", eepa_repulsive_friction, false);
    }

    inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}

    void connectToProperties(PropertyRegistry &registry)
    {
        static const char *caller = "model eepa";
        if (eepa_friction_limit && eepa_repulsive_friction)
            error->all(FLERR, "model eepa: settings 'eepaFrictionLimit on' and 'eepaRepulsiveFriction on' are "
                              "alternatives (the normal force that bounds friction is Fn + kadh delta^chi - f0 "
                              "or max(Fn, 0)): turn one off");
        registry.registerProperty(EepaShim::LOADING_STIFFNESS, &EepaShim::createLoadingStiffness);
        registry.registerProperty(EepaShim::UNLOADING_STIFFNESS, &EepaShim::createUnloadingStiffness);
        registry.registerProperty(EepaShim::ADHESION_STIFFNESS, &EepaShim::createAdhesionStiffness);
        registry.registerProperty(EepaShim::OVERLAP_EXPONENT, &EepaShim::createOverlapExponent);
        registry.registerProperty(EepaShim::ADHESION_EXPONENT, &EepaShim::createAdhesionExponent);
        registry.registerProperty(EepaShim::PULL_OFF_FORCE, &EepaShim::createPullOffForce);
        registry.registerProperty(EepaShim::TANGENTIAL_STIFFNESS_RATIO, &EepaShim::createTangentialStiffnessRatio);
        registry.registerProperty(EepaShim::RESTITUTION, &EepaShim::createRestitution);

        registry.connect(EepaShim::LOADING_STIFFNESS, loading_stiffness, caller);
        registry.connect(EepaShim::UNLOADING_STIFFNESS, unloading_stiffness, caller);
        registry.connect(EepaShim::ADHESION_STIFFNESS, adhesion_stiffness, caller);
        registry.connect(EepaShim::OVERLAP_EXPONENT, overlap_exponent, caller);
        registry.connect(EepaShim::ADHESION_EXPONENT, adhesion_exponent, caller);
        registry.connect(EepaShim::PULL_OFF_FORCE, pull_off_force, caller);
        registry.connect(EepaShim::TANGENTIAL_STIFFNESS_RATIO, tangential_stiffness_ratio, caller);
        registry.connect(EepaShim::RESTITUTION, restitution, caller);

        // Validate every type pair once per run; the contact loop then trusts the table.
        const int max_type = registry.max_type();
        prepared.resize(max_type);
        for (int i = 1; i <= max_type; i++) {
            for (int j = 1; j <= max_type; j++) {
                eepa_params p;
                eepa_default_params(&p);
                p.loading_stiffness = loading_stiffness[i][j];
                p.unloading_stiffness = unloading_stiffness[i][j];
                p.adhesion_stiffness = adhesion_stiffness[i][j];
                p.overlap_exponent = overlap_exponent[i][j];
                p.adhesion_exponent = adhesion_exponent[i][j];
                p.pull_off_force = pull_off_force[i][j];
                p.restitution = restitution[i][j];
                p.tangential_stiffness_ratio = tangential_stiffness_ratio[i][j];
                // Friction and rolling belong to LIGGGHTS' own sub-models (or rolling edem),
                // which read their coefficients themselves.
                p.friction = 0.0;
                p.rolling_friction = 0.0;
                p.tangential_model = EEPA_TANGENTIAL_OFF;
                p.rolling_model = EEPA_ROLLING_OFF;
                p.friction_limit = eepa_friction_limit      ? EEPA_FRICTION_EEPA
                                   : eepa_repulsive_friction ? EEPA_FRICTION_REPULSIVE
                                                             : EEPA_FRICTION_COULOMB;
                p.tangential_damping = tangential_damping ? 1 : 0;
                prepared.prepare(lmp, caller, i, j, p);
            }
        }
    }

    inline double stressStrainExponent() { return 1.0; }

    inline void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces)
    {
        const eepa_prepared &law = prepared.at(sidata.itype, sidata.jtype);
        double *const max_overlap = &sidata.contact_history[history_offset];

        // The instability detector: an overlap past EEPA_MAX_OVERLAP_FRACTION of the smaller
        // radius, or an approach/separation per step past EEPA_MAX_STEP_FRACTION of it, means
        // the time step is above the contact's stable limit (or the contact is far too soft
        // for its load); stop with the step and the atoms rather than run on into NaN. Two
        // comparisons per contact; the message is built out of line.
        const double smaller_radius =
            (sidata.is_wall || sidata.radi < sidata.radj) ? sidata.radi : sidata.radj;
        const double travel = std::fabs(sidata.vn) * update->dt;
        if (sidata.deltan > EEPA_MAX_OVERLAP_FRACTION * smaller_radius ||
            travel > EEPA_MAX_STEP_FRACTION * smaller_radius)
            EepaShim::contact_unstable(lmp, "model eepa", law, sidata.i, sidata.j, sidata.is_wall,
                                       sidata.deltan, travel, smaller_radius, sidata.meff);

        eepa_normal_input input;
        input.overlap = sidata.deltan;
        input.normal_velocity = sidata.vn;
        input.effective_mass = sidata.meff;
        eepa_normal_output out;
        const int32_t status = eepa_normal_force(&law, &input, max_overlap, &out);
        if (status != EEPA_OK)
            EepaShim::contact_failed(lmp, "model eepa", status, sidata.itype, sidata.jtype);

        if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_NORMAL_MODEL;

        // LIGGGHTS' tangential and rolling models bound their forces by mu |sidata.Fn|: the law
        // gives the normal force they should read (Fn itself; with eepaFrictionLimit the EEPA
        // limit's Fn + kadh delta^chi - f0, Thakur et al. 2014; with eepaRepulsiveFriction
        // max(Fn, 0)). The force applied is Fn.
        const double Fn = out.force;
        sidata.Fn = out.friction_normal_force;
        sidata.kn = out.normal_stiffness;
        sidata.kt = out.tangential_stiffness;
        sidata.gamman = out.normal_damping;
        sidata.gammat = out.tangential_damping;

        // Normal force along en (from j to i); a mesh element's share is scaled by its area.
        if (sidata.is_wall) {
            const double Fn_wall = Fn * sidata.area_ratio;
            i_forces.delta_F[0] = Fn_wall * sidata.en[0];
            i_forces.delta_F[1] = Fn_wall * sidata.en[1];
            i_forces.delta_F[2] = Fn_wall * sidata.en[2];
        } else {
            i_forces.delta_F[0] = Fn * sidata.en[0];
            i_forces.delta_F[1] = Fn * sidata.en[1];
            i_forces.delta_F[2] = Fn * sidata.en[2];
            j_forces.delta_F[0] = -i_forces.delta_F[0];
            j_forces.delta_F[1] = -i_forces.delta_F[1];
            j_forces.delta_F[2] = -i_forces.delta_F[2];
        }
    }

    void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &)
    {
        // Out of contact: a new contact starts from a virgin history.
        if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_NORMAL_MODEL;
        scdata.contact_history[history_offset] = 0.0;
    }

    void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

private:
    // Per type pair, as connected from the registry ([itype][jtype], 1-based).
    double **loading_stiffness;
    double **unloading_stiffness;
    double **adhesion_stiffness;
    double **overlap_exponent;
    double **adhesion_exponent;
    double **pull_off_force;
    double **tangential_stiffness_ratio;
    double **restitution;
    bool tangential_damping;
    bool eepa_friction_limit;
    bool eepa_repulsive_friction;
    int history_offset;
    EepaShim::PreparedTable prepared;
};

} // namespace ContactModels
} // namespace LIGGGHTS

#endif // NORMAL_MODEL_EEPA_H_
#endif // NORMAL_MODEL
