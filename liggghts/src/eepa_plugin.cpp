/*
 * eepa_plugin.cpp — what runs when the plugin is loaded: the model names go into LIGGGHTS'
 * ContactModels::Factory, the compiled combinations into the pair and wall factories, and
 * every other combination that names `eepa` or `edem` gets a creator that stops the run with
 * a message naming it (instead of LIGGGHTS' generic "Unknown normal model").
 */
#include <mpi.h>

#include <sstream>
#include <string>

#include "contact_models.h"
#include "error.h"
#include "granular_pair_style.h"
#include "granular_wall.h"
#include "lammps.h"
#include "eepa_styles.h"

namespace {

using namespace LIGGGHTS;
using namespace LIGGGHTS::ContactModels;

struct ModelName {
    int id;
    const char *name;
};

// The identifiers and deck names of every sub-model this LIGGGHTS build and the plugin know,
// from the same generated style headers that define the identifiers.
const ModelName NORMAL_NAMES[] = {
    {NORMAL_OFF, "off"},
#define NORMAL_MODEL(IDENTIFIER, NAME, ID) {ID, #NAME},
#include "style_normal_model.h"
#undef NORMAL_MODEL
};
const ModelName TANGENTIAL_NAMES[] = {
    {TANGENTIAL_OFF, "off"},
#define TANGENTIAL_MODEL(IDENTIFIER, NAME, ID) {ID, #NAME},
#include "style_tangential_model.h"
#undef TANGENTIAL_MODEL
};
const ModelName COHESION_NAMES[] = {
    {COHESION_OFF, "off"},
#define COHESION_MODEL(IDENTIFIER, NAME, ID) {ID, #NAME},
#include "style_cohesion_model.h"
#undef COHESION_MODEL
};
const ModelName ROLLING_NAMES[] = {
    {ROLLING_OFF, "off"},
#define ROLLING_MODEL(IDENTIFIER, NAME, ID) {ID, #NAME},
#include "style_rolling_model.h"
#undef ROLLING_MODEL
};
const ModelName SURFACE_NAMES[] = {
#define SURFACE_MODEL(IDENTIFIER, NAME, ID) {ID, #NAME},
#include "style_surface_model.h"
#undef SURFACE_MODEL
};

#define COUNT(TABLE) (sizeof(TABLE) / sizeof(TABLE[0]))

template<size_t N>
const char *name_of(const ModelName (&table)[N], int id)
{
    for (size_t k = 0; k < N; k++)
        if (table[k].id == id) return table[k].name;
    return "?";
}

std::string describe(int64_t hash)
{
    std::ostringstream text;
    text << "model " << name_of(NORMAL_NAMES, static_cast<int>(hash & 63))
         << " tangential " << name_of(TANGENTIAL_NAMES, static_cast<int>((hash >> 6) & 63))
         << " cohesion " << name_of(COHESION_NAMES, static_cast<int>((hash >> 12) & 63))
         << " rolling_friction " << name_of(ROLLING_NAMES, static_cast<int>((hash >> 18) & 63))
         << " surface " << name_of(SURFACE_NAMES, static_cast<int>((hash >> 24) & 63));
    return text.str();
}

void refuse(LAMMPS_NS::LAMMPS *lmp, const char *command, int64_t hash)
{
    std::ostringstream message;
    message << "eepa plugin: " << command << " with `" << describe(hash)
            << "` is not a registered combination. The plugin registers model eepa with tangential "
               "off/no_history/history, cohesion off, rolling_friction off/cdt/epsd/epsd2/edem/edem/implicit, "
               "surface default; and rolling_friction edem and edem/implicit with models hooke, hooke/stiffness, "
               "hertz, edinburgh/stiffness (tangential off/no_history/history, cohesion off, surface default)";
    lmp->error->all(FLERR, message.str().c_str());
}

PairStyles::IGranularPairStyle *refuse_pair_style(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *, int64_t hash)
{
    refuse(lmp, "pair_style gran", hash);
    return NULL;
}

Walls::IGranularWall *refuse_wall(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::FixWallGran *, int64_t hash)
{
    refuse(lmp, "fix wall/gran", hash);
    return NULL;
}

/* Every combination of known sub-models that names eepa or edem and was not compiled. */
void register_refusals(const EepaShim::Registered &registered)
{
    for (size_t n = 0; n < COUNT(NORMAL_NAMES); n++)
        for (size_t t = 0; t < COUNT(TANGENTIAL_NAMES); t++)
            for (size_t c = 0; c < COUNT(COHESION_NAMES); c++)
                for (size_t r = 0; r < COUNT(ROLLING_NAMES); r++)
                    for (size_t s = 0; s < COUNT(SURFACE_NAMES); s++) {
                        const int normal = NORMAL_NAMES[n].id;
                        const int rolling = ROLLING_NAMES[r].id;
                        if (normal != EEPA && rolling != ROLLING_EDEM && rolling != ROLLING_EDEM_IMPLICIT) continue;
                        const int64_t hash = Utils::generate_gran_hashcode(
                            normal, TANGENTIAL_NAMES[t].id, COHESION_NAMES[c].id, rolling, SURFACE_NAMES[s].id);
                        if (registered.count(hash)) continue;
                        PairStyles::Factory::instance().addStyle("gran", hash, &refuse_pair_style);
                        Walls::Factory::instance().addStyle("gran", hash, &refuse_wall);
                    }
}

struct RegisterPlugin {
    RegisterPlugin()
    {
        ContactModels::Factory::instance().addNormalModel("eepa", EEPA);
        ContactModels::Factory::instance().addRollingModel("edem", ROLLING_EDEM);
        ContactModels::Factory::instance().addRollingModel("edem/implicit", ROLLING_EDEM_IMPLICIT);
        EepaShim::Registered registered;
        EepaShim::register_eepa_styles(registered);
        EepaShim::register_edem_styles(registered);
        EepaShim::register_edem_implicit_styles(registered);
        EepaShim::register_inline_baseline(registered);
        register_refusals(registered);
    }
} register_plugin;

} // namespace
