/*
 * rolling_model_edem.h — LIGGGHTS rolling model `edem`: the paper's rolling friction (EDEM's
 * default form), computed by the Rust library (eepa_rolling_torque, EEPA_ROLLING_EDEM).
 *
 *   pair_style gran model eepa tangential history rolling_friction edem
 *   fix m9 all property/global coefficientRollingFriction peratomtypepair 1 0.85
 *
 * Each body feels mu_r |Fn| R_own against its own spin, with Fn the normal force the normal
 * model set (any normal model: eepa, hertz, hooke/stiffness, edinburgh/stiffness). Unlike
 * LIGGGHTS' `cdt` (R* = R1R2/(R1+R2), relative spin, kn delta) it uses each particle's radius
 * and the actual normal force, so equal torque while loading needs half cdt's coefficient.
 * No history. The line below is read by the build (style_rolling_model.h); 40 is an
 * identifier that LIGGGHTS 3.8 does not use (it takes 0-4 and 6).
 */
#ifdef ROLLING_MODEL
ROLLING_MODEL(ROLLING_EDEM,edem,40)
#else
#ifndef ROLLING_MODEL_EDEM_H_
#define ROLLING_MODEL_EDEM_H_

#include "contact_models.h"
#include "rolling_model_base.h"
#include "global_properties.h"
#include "update.h"
#include "eepa_shim.h"

namespace LIGGGHTS {
namespace ContactModels {

template<>
class RollingModel<ROLLING_EDEM> : public RollingModelBase
{
public:
    RollingModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c)
        : RollingModelBase(lmp, hsetup, c), rolling_friction(NULL)
    {
        EepaShim::check_library(lmp);
    }

    void registerSettings(Settings &) {}
    inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}

    void connectToProperties(PropertyRegistry &registry)
    {
        static const char *caller = "rolling_model edem";
        // The same property, key and reader as LIGGGHTS' cdt/epsd models.
        registry.registerProperty("coeffRollFrict", &MODEL_PARAMS::createCoeffRollFrict);
        registry.connect("coeffRollFrict", rolling_friction, caller);

        const int max_type = registry.max_type();
        prepared.resize(max_type);
        for (int i = 1; i <= max_type; i++) {
            for (int j = 1; j <= max_type; j++) {
                // Only the rolling part of these parameters is read; the normal part keeps
                // the library's defaults, which validate.
                eepa_params p;
                eepa_default_params(&p);
                p.rolling_model = EEPA_ROLLING_EDEM;
                p.rolling_friction = rolling_friction[i][j];
                p.tangential_model = EEPA_TANGENTIAL_OFF;
                prepared.prepare(lmp, caller, i, j, p);
            }
        }
    }

    void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces)
    {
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
        // A wall has no radius and no spin of its own (radius_j <= 0 marks it).
        input.radius_j = sidata.is_wall ? 0.0 : sidata.radj;
        input.mass_i = sidata.mi;
        input.mass_j = sidata.is_wall ? 0.0 : sidata.mj;
        const double *omega_j = sidata.is_wall ? no_spin : sidata.omega_j;
        for (int k = 0; k < 3; k++) {
            input.omega_i[k] = sidata.omega_i[k];
            input.omega_j[k] = omega_j[k];
        }
        input.dt = update->dt;
        input.update_history = sidata.computeflag && sidata.shearupdate;

        eepa_rolling_output out;
        const int32_t status = eepa_rolling_torque(&prepared.at(sidata.itype, sidata.jtype), &input, NULL, &out);
        if (status != EEPA_OK)
            EepaShim::contact_failed(lmp, "rolling_friction edem", status, sidata.itype, sidata.jtype);

        if (sidata.is_wall) {
            // A mesh element's share, as the tangential model scales its torque.
            const double area_ratio = sidata.area_ratio;
            for (int k = 0; k < 3; k++) i_forces.delta_torque[k] += out.torque_i[k] * area_ratio;
        } else {
            for (int k = 0; k < 3; k++) {
                i_forces.delta_torque[k] += out.torque_i[k];
                j_forces.delta_torque[k] += out.torque_j[k];
            }
        }
    }

    void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void surfacesClose(SurfacesCloseData &, ForceData &, ForceData &) {}

private:
    double **rolling_friction;   // mu_r per type pair ([itype][jtype], 1-based)
    EepaShim::PreparedTable prepared;
};

} // namespace ContactModels
} // namespace LIGGGHTS

#endif // ROLLING_MODEL_EDEM_H_
#endif // ROLLING_MODEL
