//! The particle–wall contact loops of `fix wall/gran`, in LIGGGHTS' order: primitive walls
//! (fix_wall_gran.cpp post_force_primitive) and meshes (post_force_mesh with
//! fix_contact_history_mesh's bookkeeping). Each evaluated contact goes to a tally: `()` when
//! the energy ledger is off (the call compiles away), the ledger's otherwise.

use crate::scene::mesh::{Mesh, TriContact};
use crate::scene::particles::Particles;
use crate::scene::walls::Primitive;
use crate::step::force::{ContactKernel, Tally};

/// Largest history a wall contact keeps (normal 1 + shear 3 + rolling spring 3).
pub const MAX_WALL_HISTORY: usize = 8;

/// One sphere–triangle contact (fix_contact_history_mesh): which triangle, its history, and
/// whether it was seen this step.
#[derive(Clone, Copy, Debug)]
pub struct MeshContact {
    /// Triangle index, or −1 for a free slot.
    pub tri: i32,
    pub keep: bool,
    pub history: [f64; MAX_WALL_HISTORY],
}

/// A primitive wall's contacts (fix_wall_gran.cpp post_force_primitive): in ascending particle
/// order, each touching candidate adds its force to the particle's; a candidate that does not
/// touch loses its history.
#[allow(clippy::too_many_arguments)]
pub fn primitive_wall<K: ContactKernel, T: Tally<K>>(
    kernel: &K,
    shape: Primitive,
    candidates: &[u32],
    history: &mut [f64],
    stride: usize,
    p: &mut Particles,
    dt: f64,
    update: bool,
    tally: &mut T,
) {
    for &i in candidates {
        let i = i as usize;
        let h = &mut history[i * stride..(i + 1) * stride];
        let (gap, delta) = shape.resolve(p.x[i], p.radius[i]);
        if gap > 0.0 {
            h.iter_mut().for_each(|v| *v = 0.0);
            continue;
        }
        let to_centre = [-delta[0], -delta[1], -delta[2]];
        let kin = eepa_law::contact::wall_kinematics(to_centre, -gap, p.radius[i], p.v[i], [0.0; 3], p.omega[i]);
        let before = h.first().copied().unwrap_or(0.0);
        let c = kernel.wall(p.kind[i], &kin, p.radius[i], p.omega[i], p.mass[i], dt, h, update);
        tally.wall(kernel, i, p.kind[i], &kin, &c, before, h, p.radius[i], [0.0; 3], update);
        for d in 0..3 {
            p.f[i][d] += c.force_i[d];
            p.torque[i][d] += c.torque_i[d];
        }
        if let Some(b) = p.rolling_bound.get_mut(i) {
            *b += c.rolling_bound_i;
        }
    }
}

/// A mesh's contacts (post_force_mesh with fix_contact_history_mesh's bookkeeping): triangles
/// in order, their candidate particles in order; a face contact is dropped when a coplanar
/// neighbour triangle already holds this particle's contact this step, and a new face contact
/// inherits the history of a coplanar neighbour's earlier contact (a sphere rolling across a
/// flat mesh keeps its shear spring).
#[allow(clippy::too_many_arguments)]
pub fn mesh_wall<K: ContactKernel, T: Tally<K>>(
    kernel: &K,
    mesh: &mut Mesh,
    candidates: &[(u32, u32)],
    contacts: &mut [Vec<MeshContact>],
    stride: usize,
    p: &mut Particles,
    dt: f64,
    update: bool,
    tally: &mut T,
) {
    for slots in contacts.iter_mut() {
        for s in slots.iter_mut() {
            s.keep = false;
        }
    }
    for &(t, i) in candidates {
        let (t, i) = (t as usize, i as usize);
        if !mesh.may_touch(t, p.x[i], p.radius[i]) {
            continue;
        }
        let tc: TriContact = mesh.resolve(t, p.x[i], p.radius[i]);
        if tc.gap > 0.0 {
            continue;
        }
        let slots = &mut contacts[i];
        // haveContact
        let slot = match slots.iter().position(|s| s.tri == t as i32) {
            Some(s) => {
                slots[s].keep = true;
                s
            }
            None => {
                let face = tc.bary_sign == 7;
                if face
                    && slots.iter().any(|s| {
                        s.tri >= 0 && s.tri != t as i32 && s.keep && mesh.coplanar_node_neighbours(s.tri as usize, t)
                    })
                {
                    continue;
                }
                let new = MeshContact { tri: t as i32, keep: true, history: [0.0; MAX_WALL_HISTORY] };
                let s = match slots.iter().position(|s| s.tri < 0) {
                    Some(free) => {
                        slots[free] = new;
                        free
                    }
                    None => {
                        slots.push(new);
                        slots.len() - 1
                    }
                };
                if face {
                    for o in 0..slots.len() {
                        let other = slots[o];
                        if other.tri >= 0 && other.tri != t as i32 && mesh.coplanar_node_neighbours(other.tri as usize, t) {
                            slots[s].history = other.history;
                        }
                    }
                }
                s
            }
        };
        let v_wall = mesh.velocity_at(t, tc.bary);
        let to_centre = [-tc.delta[0], -tc.delta[1], -tc.delta[2]];
        let kin = eepa_law::contact::wall_kinematics(to_centre, -tc.gap, p.radius[i], p.v[i], v_wall, p.omega[i]);
        let h = &mut contacts[i][slot].history[..stride];
        let before = h.first().copied().unwrap_or(0.0);
        let c = kernel.wall(p.kind[i], &kin, p.radius[i], p.omega[i], p.mass[i], dt, h, update);
        tally.wall(kernel, i, p.kind[i], &kin, &c, before, h, p.radius[i], v_wall, update);
        tally.mesh_contact(i, t, tc.delta, tc.gap, v_wall, &c, h);
        let f_old = p.f[i];
        for d in 0..3 {
            p.f[i][d] += c.force_i[d];
            p.torque[i][d] += c.torque_i[d];
        }
        if let Some(b) = p.rolling_bound.get_mut(i) {
            *b += c.rolling_bound_i;
        }
        let f_pw = [p.f[i][0] - f_old[0], p.f[i][1] - f_old[1], p.f[i][2] - f_old[2]];
        mesh.add_contribution(t, p.x[i], p.v[i], p.kind[i], tc.delta, f_pw, v_wall, dt);
    }
    // cleanUpContacts
    for slots in contacts.iter_mut() {
        for s in slots.iter_mut() {
            if !s.keep {
                s.tri = -1;
                s.history = [0.0; MAX_WALL_HISTORY];
            }
        }
    }
}
