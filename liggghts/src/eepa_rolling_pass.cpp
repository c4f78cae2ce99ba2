/*
 * eepa_rolling_pass.cpp — `fix eepa/rolling/implicit` (see eepa_rolling_pass.h for what it
 * does, where it runs and how it gets into a run).
 */
#include "eepa_rolling_pass.h"

#include <map>
#include <sstream>
#include <string>
#include <cstring>

#include "atom.h"
#include "comm.h"
#include "eepa.h"
#include "error.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "update.h"

namespace {

using LAMMPS_NS::Fix;
using LAMMPS_NS::LAMMPS;
using LAMMPS_NS::Modify;

typedef Fix *(*FixCreator)(LAMMPS *, int, char **);
typedef std::map<std::string, FixCreator> *Modify::*FixMapMember;

/* Modify::fix_map is private in LIGGGHTS 3.8. An explicit instantiation may name it
 * ([temp.explicit]: the usual access checking rules do not apply to names used to specify
 * explicit instantiations); the friend defined by that instantiation hands the member
 * pointer out. If a LIGGGHTS build changed the member's type, this stops compiling. */
FixMapMember fix_map_member();

template <FixMapMember Member>
struct FixMapAccess {
    friend FixMapMember fix_map_member() { return Member; }
};

template struct FixMapAccess<&Modify::fix_map>;

Fix *create(LAMMPS *lmp, int narg, char **arg)
{
    return new EepaShim::RollingPass(lmp, narg, arg);
}

/* fix_nve_sphere.cpp's INERTIA (moment of inertia prefactor of a solid sphere). */
const double INERTIA = 0.4;

} // namespace

namespace EepaShim {

const char *const RollingPass::STYLE = "eepa/rolling/implicit";
const char *const RollingPass::AUTO_ID = "eepa_rolling_implicit";

RollingPass::RollingPass(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), integrated_(0), restore_(false)
{
    if (narg != 3 || igroup != 0)
        error->all(FLERR, "fix eepa/rolling/implicit takes no arguments and group 'all' (it acts on every "
                          "sphere nve/sphere integrates): 'fix ID all eepa/rolling/implicit'");
    if (!atom->sphere_flag)
        error->all(FLERR, "fix eepa/rolling/implicit requires atom style sphere or granular (omega, torque, radius)");
    nevery = 1;
    comm_reverse = 1;
}

int RollingPass::setmask()
{
    using namespace LAMMPS_NS::FixConst;
    return PRE_INITIAL_INTEGRATE | PRE_FORCE | PRE_FINAL_INTEGRATE | END_OF_STEP;
}

void RollingPass::init()
{
    integrated_ = 0;
    for (int k = 0; k < modify->nfix; k++)
        if (strcmp(modify->fix[k]->style, "nve/sphere") == 0) integrated_ |= modify->fix[k]->groupbit;
    restore_ = false;
}

void RollingPass::clear_bounds()
{
    bound_.assign(static_cast<size_t>(atom->nlocal + atom->nghost), 0.0);
}

void RollingPass::setup_pre_force(int) { clear_bounds(); }

void RollingPass::pre_force(int) { clear_bounds(); }

void RollingPass::gather_ghost_bounds()
{
    if (force->newton_pair) comm->reverse_comm_fix(this);
}

// The set-up's forces are complete here (pair in Verlet::setup, walls in their setup, which
// may come later, but walls add to owned atoms only): the ghosts' shares reach their owners.
void RollingPass::setup(int) { gather_ghost_bounds(); }

void RollingPass::spin_update(bool keep_torque)
{
    double **omega = atom->omega;
    double **torque = atom->torque;
    const double *radius = atom->radius;
    const double *rmass = atom->rmass;
    const int *mask = atom->mask;
    const int nlocal = atom->nlocal;
    if (static_cast<int>(bound_.size()) < nlocal) clear_bounds();
    // fix_nve_sphere.cpp's factors, in its arithmetic.
    const double dtf = 0.5 * update->dt * force->ftm2v;
    const double dtfrotate = dtf / INERTIA;
    if (keep_torque) torque_.resize(3 * static_cast<size_t>(nlocal));
    for (int i = 0; i < nlocal; i++) {
        if (!(mask[i] & integrated_)) continue;
        const double dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i]);
        if (eepa_implicit_spin_kick(omega[i], torque[i], dtirotate, bound_[i]) != EEPA_OK) {
            std::ostringstream message;
            message << "fix eepa/rolling/implicit: step " << update->ntimestep << ", atom " << atom->tag[i] << ": "
                    << eepa_last_error();
            error->one(FLERR, message.str().c_str());
        }
        for (int k = 0; k < 3; k++) {
            if (keep_torque) torque_[3 * i + k] = torque[i][k];
            torque[i][k] = 0.0;
        }
    }
}

void RollingPass::pre_initial_integrate() { spin_update(false); }

void RollingPass::pre_final_integrate()
{
    gather_ghost_bounds();
    spin_update(true);
    restore_ = true;
}

void RollingPass::end_of_step()
{
    if (!restore_) return;
    restore_ = false;
    double **torque = atom->torque;
    const int *mask = atom->mask;
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal && 3 * static_cast<size_t>(i) < torque_.size(); i++)
        if (mask[i] & integrated_)
            for (int k = 0; k < 3; k++) torque[i][k] = torque_[3 * i + k];
}

int RollingPass::pack_reverse_comm(int n, int first, double *buf)
{
    for (int k = 0; k < n; k++) buf[k] = bound_[first + k];
    return 1;
}

void RollingPass::unpack_reverse_comm(int n, int *list, double *buf)
{
    for (int k = 0; k < n; k++) bound_[list[k]] += buf[k];
}

void register_rolling_pass(LAMMPS *lmp)
{
    std::map<std::string, FixCreator> *styles = lmp->modify->*fix_map_member();
    if (styles) (*styles)[RollingPass::STYLE] = &create;
}

void create_rolling_pass(LAMMPS *lmp)
{
    register_rolling_pass(lmp);
    if (lmp->modify->find_fix_style_strict(RollingPass::STYLE, 0)) return;
    const char *args[3] = {RollingPass::AUTO_ID, "all", RollingPass::STYLE};
    lmp->modify->add_fix(3, const_cast<char **>(args));
}

RollingPass *rolling_pass(LAMMPS *lmp, const char *caller)
{
    Fix *fix = lmp->modify->find_fix_style_strict(RollingPass::STYLE, 0);
    if (!fix) {
        std::ostringstream message;
        message << caller << ": rolling_friction edem/implicit needs the per-sphere pass: add "
                << "'fix eepa_rolling all eepa/rolling/implicit' to the deck (or use rolling_friction "
                << "edem/implicit in pair_style gran, which adds it)";
        lmp->error->all(FLERR, message.str().c_str());
    }
    return static_cast<RollingPass *>(fix);
}

} // namespace EepaShim

/* Called by liggghts-eepa once the LAMMPS instance exists, before any deck line: a deck may
 * then name the fix anywhere. (Models register the style too, for hosts that only preload
 * the plugin.) */
extern "C" void eepa_shim_attach(void *lmp)
{
    EepaShim::register_rolling_pass(static_cast<LAMMPS *>(lmp));
}
