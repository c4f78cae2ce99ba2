/*
 * eepa_rolling_pass.h — `fix eepa/rolling/implicit`: the per-sphere pass of the implicit
 * rolling friction (`rolling_friction edem/implicit`).
 *
 * A contact model sees one contact; the implicit law needs each sphere's bound
 * C_i = sum over its contacts of mu_r |Fn| R_i before the spin update. The rolling model adds
 * each contact's share to this fix's per-atom array; the fix then runs the spin update of
 * both velocity-Verlet half steps against that bound (eepa_implicit_spin_kick, the one
 * formula, in Rust), for the atoms fix nve/sphere integrates.
 *
 * Where: the update must come after every torque of the step and replace nve/sphere's spin
 * update, whatever the order of the fixes in the deck. So it runs in `pre_initial_integrate`
 * and `pre_final_integrate` (LIGGGHTS calls them after all forces, post_force included, and
 * before any fix's integration): it updates omega itself and zeroes the torque of those atoms,
 * so that nve/sphere's own update (omega += dtirotate * 0) leaves the result as it is. The
 * torque of the final half is put back in `end_of_step` (for output: dumps show the contact
 * torques without the rolling friction, as eepa-dem does). Positions and velocities are
 * untouched. The bounds are summed between `pre_force` (cleared, sized to owned + ghost atoms)
 * and `pre_final_integrate`; with newton on they are reverse-communicated to the owners there,
 * with newton off each rank adds only to its owned atoms, as LIGGGHTS' pair loop adds forces.
 * They stay valid until the next step's `pre_initial_integrate`: atoms are exchanged and sorted
 * only after the initial integration.
 *
 * How it gets into a run: LIGGGHTS 3.8 keeps its fix style map private (modify.h), so the
 * plugin reaches it through an explicit template instantiation (the one standard-conforming
 * way to name a private member: access rules do not apply to the names in an explicit
 * instantiation), checked against the header's own type at compile time, and adds the style
 * when liggghts-eepa has built the LAMMPS instance and whenever an eepa model is created.
 * A pair style with `rolling_friction edem/implicit` then adds the fix itself, as
 * `fix eepa_rolling_implicit all eepa/rolling/implicit`, while its deck line is read (no deck
 * line needed). A wall cannot: fix wall/gran builds its contact model inside LIGGGHTS' own
 * add_fix, where adding another fix would corrupt the fix list; a deck whose only implicit
 * contacts are at walls names the fix (`fix ID all eepa/rolling/implicit`), and is told so.
 */
#ifndef EEPA_ROLLING_PASS_H
#define EEPA_ROLLING_PASS_H

#include <vector>

#include "fix.h"

namespace LAMMPS_NS { class LAMMPS; }

namespace EepaShim {

class RollingPass : public LAMMPS_NS::Fix {
public:
    static const char *const STYLE;
    static const char *const AUTO_ID;

    RollingPass(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg);

    int setmask();
    void init();
    void setup(int);
    void setup_pre_force(int);
    void pre_force(int);
    void pre_initial_integrate();
    void pre_final_integrate();
    void end_of_step();
    int pack_reverse_comm(int n, int first, double *buf);
    void unpack_reverse_comm(int n, int *list, double *buf);

    /* A contact's share of atom i's bound, N m (i < owned + ghost atoms of this step). */
    void add(int i, double share) { bound_[i] += share; }

private:
    void clear_bounds();
    void gather_ghost_bounds();
    void spin_update(bool keep_torque);

    std::vector<double> bound_;
    std::vector<double> torque_;   // the final half's torques, put back in end_of_step
    int integrated_;               // groupbits of the nve/sphere fixes
    bool restore_;
};

/* Adds `eepa/rolling/implicit` to this LAMMPS instance's fix styles (idempotent). */
void register_rolling_pass(LAMMPS_NS::LAMMPS *lmp);

/* Adds the fix (AUTO_ID, group all) unless one exists: for pair styles only (see above). */
void create_rolling_pass(LAMMPS_NS::LAMMPS *lmp);

/* The run's pass, for a rolling model at init; stops the run (error->all) naming `caller`
 * and the deck line to add when there is none. */
RollingPass *rolling_pass(LAMMPS_NS::LAMMPS *lmp, const char *caller);

} // namespace EepaShim

#endif
