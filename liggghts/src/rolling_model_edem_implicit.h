/*
 * rolling_model_edem_implicit.h — LIGGGHTS rolling model `edem/implicit`: the paper's rolling
 * friction (EDEM's constant torque mu_r |Fn| R_i against each sphere's own spin) treated
 * implicitly, per sphere, so that a spin comes to rest exactly instead of chattering.
 *
 *   pair_style gran model eepa tangential history rolling_friction edem/implicit
 *   fix m9 all property/global coefficientRollingFriction peratomtypepair 1 0.85
 *
 * A contact applies no torque: it adds mu_r |Fn| R to each body's bound (the Rust library,
 * eepa_rolling_torque with EEPA_ROLLING_EDEM_IMPLICIT), and `fix eepa/rolling/implicit`
 * (eepa_rolling_pass.h) runs each sphere's spin update against the summed bound. A pair style
 * adds that fix itself; a wall needs it in the deck. Only contacts whose forces are applied
 * (computeflag) count; a ghost partner counts where LIGGGHTS adds its force (j < nlocal, or
 * newton on, then reverse-communicated). 41 is an identifier LIGGGHTS 3.8 does not use.
 */
#ifdef ROLLING_MODEL
ROLLING_MODEL(ROLLING_EDEM_IMPLICIT,edem/implicit,41)
#else
#ifndef ROLLING_MODEL_EDEM_IMPLICIT_H_
#define ROLLING_MODEL_EDEM_IMPLICIT_H_

#include <string>

#include "contact_models.h"
#include "rolling_model_base.h"
#include "global_properties.h"
#include "atom.h"
#include "force.h"
#include "fix.h"
#include "eepa_shim.h"
#include "eepa_rolling_pass.h"

namespace LIGGGHTS {
namespace ContactModels {

template<>
class RollingModel<ROLLING_EDEM_IMPLICIT> : public RollingModelBase
{
public:
    RollingModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c)
        : RollingModelBase(lmp, hsetup, c), rolling_friction(NULL), pass(NULL), is_wall(c->is_wall())
    {
        EepaShim::check_library(lmp);
        EepaShim::register_rolling_pass(lmp);
        // A pair style is created while its deck line is read: the fix can be added then. A
        // wall's model is built inside LIGGGHTS' add_fix of the wall (see eepa_rolling_pass.h).
        if (!is_wall) EepaShim::create_rolling_pass(lmp);
        LAMMPS_NS::Fix *wall = is_wall ? dynamic_cast<LAMMPS_NS::Fix *>(hsetup) : NULL;
        caller = wall ? std::string("fix ") + wall->id + " wall/gran" : std::string("pair_style gran");
    }

    void registerSettings(Settings &) {}
    inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}

    void connectToProperties(PropertyRegistry &registry)
    {
        static const char *model = "rolling_model edem/implicit";
        registry.registerProperty("coeffRollFrict", &MODEL_PARAMS::createCoeffRollFrict);
        registry.connect("coeffRollFrict", rolling_friction, model);

        const int max_type = registry.max_type();
        prepared.resize(max_type);
        for (int i = 1; i <= max_type; i++) {
            for (int j = 1; j <= max_type; j++) {
                eepa_params p;
                eepa_default_params(&p);
                p.rolling_model = EEPA_ROLLING_EDEM_IMPLICIT;
                p.rolling_friction = rolling_friction[i][j];
                p.tangential_model = EEPA_TANGENTIAL_OFF;
                prepared.prepare(lmp, model, i, j, p);
            }
        }
        // At init, every run: the fix may have been removed (unfix) since the last one.
        pass = EepaShim::rolling_pass(lmp, caller.c_str());
    }

    void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &, ForceData &)
    {
        if (!sidata.computeflag) return;
        static const double no_spin[3] = {0.0, 0.0, 0.0};
        eepa_rolling_input input;
        input.normal[0] = sidata.en[0];
        input.normal[1] = sidata.en[1];
        input.normal[2] = sidata.en[2];
        input.overlap = sidata.deltan;
        input.normal_force = sidata.Fn;
        input.normal_stiffness = sidata.kn;
        input.tangential_stiffness = sidata.kt;
        input.radius_i = sidata.radi;
        input.radius_j = sidata.is_wall ? 0.0 : sidata.radj;
        input.mass_i = sidata.mi;
        input.mass_j = sidata.is_wall ? 0.0 : sidata.mj;
        const double *omega_j = sidata.is_wall ? no_spin : sidata.omega_j;
        for (int k = 0; k < 3; k++) {
            input.omega_i[k] = sidata.omega_i[k];
            input.omega_j[k] = omega_j[k];
        }
        input.dt = update->dt;
        input.update_history = 0;

        eepa_rolling_output out;
        const int32_t status = eepa_rolling_torque(&prepared.at(sidata.itype, sidata.jtype), &input, NULL, &out);
        if (status != EEPA_OK)
            EepaShim::contact_failed(lmp, "rolling_friction edem/implicit", status, sidata.itype, sidata.jtype);

        if (sidata.is_wall) {
            // A mesh element's share, as the explicit form scales its torque.
            pass->add(sidata.i, out.bound_i * sidata.area_ratio);
        } else {
            pass->add(sidata.i, out.bound_i);
            if (sidata.j < atom->nlocal || force->newton_pair) pass->add(sidata.j, out.bound_j);
        }
    }

    void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void surfacesClose(SurfacesCloseData &, ForceData &, ForceData &) {}

private:
    double **rolling_friction;   // mu_r per type pair ([itype][jtype], 1-based)
    EepaShim::PreparedTable prepared;
    EepaShim::RollingPass *pass;
    bool is_wall;
    std::string caller;
};

} // namespace ContactModels
} // namespace LIGGGHTS

#endif // ROLLING_MODEL_EDEM_IMPLICIT_H_
#endif // ROLLING_MODEL
