/*
 * eepa_styles.h — registration of `pair_style gran` and `fix wall/gran` variants with
 * LIGGGHTS' run-time factories.
 *
 * LIGGGHTS selects a granular style by the hash of its sub-model identifiers; a combination
 * nobody registered falls back to the library's generic path, which knows only the models
 * compiled into the library and stops with "Unknown normal model". So each combination a deck
 * may name with `eepa` or `edem` is compiled here and added to the factories while the plugin
 * loads. The library adds its own styles later, in the LAMMPS constructor, under other hashes:
 * ours survive that.
 */
#ifndef EEPA_STYLES_H
#define EEPA_STYLES_H

#include <mpi.h>
// fix_insert_stream.h must precede pair_gran_base.h (the latter uses it without including it).
#include "fix_insert_stream.h"
#include "contact_models.h"
#include "granular_pair_style.h"
#include "granular_wall.h"
#include "pair_gran_base.h"
#include "fix_wall_gran_base.h"

#include <set>

namespace EepaShim {

using namespace LIGGGHTS;
using namespace LIGGGHTS::ContactModels;

template<typename PairStyle>
PairStyles::IGranularPairStyle *create_pair_style(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *parent, int64_t hash)
{
    return new PairStyle(lmp, parent, hash);
}

template<typename Wall>
Walls::IGranularWall *create_wall(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::FixWallGran *parent, int64_t hash)
{
    return new Wall(lmp, parent, hash);
}

/* Hashes of the combinations registered so far (the refusals must not shadow them). */
typedef std::set<int64_t> Registered;

/* Adds `pair_style gran` and `fix wall/gran` for one combination of sub-models (cohesion
 * off, default surface). */
template<int NORMAL, int TANGENTIAL, int ROLLING>
void register_combination(Registered &registered)
{
    typedef GranStyle<NORMAL, TANGENTIAL, COHESION_OFF, ROLLING, SURFACE_DEFAULT> Style;
    typedef ContactModel<Style> Model;
    PairStyles::Factory::instance().addStyle("gran", Style::HASHCODE, &create_pair_style<PairStyles::Granular<Model> >);
    Walls::Factory::instance().addStyle("gran", Style::HASHCODE, &create_wall<Walls::Granular<Model> >);
    // A copy, not the static member itself: that is declared in LIGGGHTS' header only.
    registered.insert(static_cast<int64_t>(Style::HASHCODE));
}

/* The three tangential models a deck may combine with one normal and one rolling model. */
template<int NORMAL, int ROLLING>
void register_tangential_variants(Registered &registered)
{
    register_combination<NORMAL, TANGENTIAL_OFF, ROLLING>(registered);
    register_combination<NORMAL, TANGENTIAL_NO_HISTORY, ROLLING>(registered);
    register_combination<NORMAL, TANGENTIAL_HISTORY, ROLLING>(registered);
}

/* `model eepa` with tangential off/no_history/history and rolling off/cdt/epsd/epsd2/edem
 * (eepa_register_eepa.cpp). */
void register_eepa_styles(Registered &registered);

/* `rolling_friction edem` with hooke, hooke/stiffness, hertz and edinburgh/stiffness, each
 * with tangential off/no_history/history (eepa_register_edem.cpp). */
void register_edem_styles(Registered &registered);

/* `rolling_friction edem/implicit` with eepa, hooke, hooke/stiffness, hertz and
 * edinburgh/stiffness, each with tangential off/no_history/history
 * (eepa_register_edem_implicit.cpp). */
void register_edem_implicit_styles(Registered &registered);

/* LIGGGHTS' edinburgh/stiffness with tangential history (rolling off/cdt) compiled here,
 * only when EEPA_LIGGGHTS_INLINE_BASELINE=1: the baseline of the speed comparison
 * (eepa_register_baseline.cpp). */
void register_inline_baseline(Registered &registered);

} // namespace EepaShim

#endif
