//! Energy bookkeeping (opt-in: `eepa-dem -energy FILE`): kinetic energy, the energy stored in
//! the contacts and the energy dissipated in them, against the work of gravity, of moving
//! walls and of inserted particles, every thermo step as a CSV row with the balance residual.
//!
//! ## The discrete balance
//!
//! LIGGGHTS' velocity Verlet kicks v by dt/2·F/m, drifts x by dt·v, computes F at the new x
//! (with the half-step velocities), kicks again. Per particle and step, with P_m = F_m·v_m the
//! power of the step-m force at the full-step velocity, this is exactly
//!
//! ```text
//! ½m v_m² − ½m v_(m−1)² = dt/2 (P_(m−1) + P_m) + dt²/(8m) (|F_(m−1)|² − |F_m|²)
//! ```
//!
//! (the same with τ, ω and I for spins). So the work of every force is integrated as the time
//! trapezoid of its power, and the kinetic energy agrees with the summed work up to the last
//! term, which telescopes: over a run it is −dt²/(8m)|F|² at the end minus the same at the
//! start, bounded and not accumulating.
//!
//! Forces are split into channels per particle as the contacts add them: the normal law's
//! elastic force (hysteretic or Hertz, with f0), the normal damping −γn vn, the tangential
//! force (spring, its damping, Coulomb slip) with its torques, the rolling torques; plus
//! gravity, and everything else (`w_other`, zero unless a fix adds forces the ledger does
//! not know). The power a contact absorbs through a channel is minus what that channel
//! delivers to the particles, plus, at a moving wall, the channel's force times the wall's
//! velocity (that part is work done by the wall, `w_walls`).
//!
//! - Damping and rolling resistance (`cdt`, `edem`) are purely dissipative: their absorbed
//!   work is their dissipation. The epsd and epsd2 springs store |M|²/(2 kr) (epsd's
//!   dashpot is dissipative); rolling dissipation is the absorbed work minus that.
//! - `edem/implicit` has no torque: its dissipation is what each implicit spin update takes
//!   out, ½ I (|ω*|² − |ω|²) ≥ 0 (`integrate::SpinEnergy`). Because the final update moves ω
//!   off ω* = ω + dt/2 τ/I, the trapezoid of τ·ω at full-step spins misses dt/2 (ω* − ω)·τ of
//!   the other torques' work per step; that term is added to the tangential channel (and to
//!   the total), so the balance stays closed to the same order.
//! - Friction: the absorbed work of the tangential channel minus the change of the stored
//!   shear-spring energy ½ kt |s|² (the Coulomb slip, the tangential damping, the energy the
//!   spring loses when LIGGGHTS projects it onto the rotated tangent plane or when kt changes
//!   with δ, and the spring energy a contact takes with it when it ends).
//! - Plastic: the law's closed form (`eepa_law::energy`) from the change of δmax along the
//!   law's own path, not a remainder; the stored normal energy is the law's closed form at
//!   (δ, δmax) (Hertz: 2/5 kn δ²; hooke: ½ kn δ²).
//!
//! The residual (KE + stored + dissipated − work in, relative to its value at the first set-up;
//! what deck commands change between runs is work in too, `w_deck`)
//! is therefore the difference between the trapezoid work of the normal elastic force and the
//! closed forms of stored energy and plastic dissipation, plus the bounded Verlet term. Both
//! are O(dt²) for a smooth history; each contact that forms or ends adds O(dt²) (the force is
//! continuous at δ = 0), except with a pull-off force f0 ≠ 0, where the force jumps and each
//! such event adds O(f0 |vn| dt). Stated tolerance: |residual| ≤ C dt² with C set by the
//! scene; the tests pin the order (halving dt quarters it) and the size on each case.
//!
//! Off (the default), nothing here runs: the pair and wall loops run with the `()` tally, the
//! same code as without this module. On, they run with [`LedgerTally`], which splits each
//! contact's force into the channels as it is added; the pair loop then runs serially and
//! unbatched, with the same additions in the same order, so the trajectory is bit-identical.

use std::fs::File;
use std::io::{BufWriter, Write};

use eepa_law::energy::spring_energy;
use eepa_law::{ContactForces, Kinematics, NormalModel, TangentialModel, Vec3};

use crate::scene::materials::ResolvedGran;
use crate::scene::particles::{Particles, INERTIA};
use crate::step::integrate::SpinEnergy;
use crate::step::force::{ContactKernel, Kernel, Models, SubKinds, Tally};

/// Which side of a contact is not particle i: particle type j, or a wall.
#[derive(Clone, Copy, Debug)]
pub enum Other {
    Particle(u32),
    Wall,
}

/// What a kernel knows about the energy of its contacts, beyond its forces.
pub trait ContactEnergy: ContactKernel {
    /// The energy stored by the normal law after this evaluation (J) and the plastic
    /// dissipation of the evaluation (J). `before` is the first history double before the
    /// evaluation (δmax for the hysteretic laws), `history` the contact's history after it.
    fn normal_energy(&self, itype: u32, other: Other, overlap: f64, before: f64, history: &[f64], forces: &ContactForces) -> (f64, f64);
    /// The energy the rolling spring (`epsd`, `epsd2`) stores, J; `spring` is its history.
    fn rolling_energy(&self, itype: u32, other: Other, forces: &ContactForces, effective_radius: f64, spring: &[f64]) -> f64;
}

/// Every kernel books its normal model's own closed forms (`NormalModel::energy`).
impl<T: Models, S: SubKinds> ContactEnergy for Kernel<'_, T, S> {
    fn normal_energy(&self, it: u32, other: Other, overlap: f64, before: f64, history: &[f64], forces: &ContactForces) -> (f64, f64) {
        let before = std::slice::from_ref(&before);
        let e = match other {
            Other::Particle(jt) => self.models.pair(it, jt).energy(overlap, before, history, &forces.normal),
            Other::Wall => self.models.wall(it).energy(overlap, before, history, &forces.normal),
        };
        (e.stored, e.plastic)
    }

    fn rolling_energy(&self, it: u32, other: Other, forces: &ContactForces, effective_radius: f64, spring: &[f64]) -> f64 {
        let sub = match other {
            Other::Particle(jt) => self.sub.get(it, jt),
            Other::Wall => self.sub.get_wall(it),
        };
        let n = &forces.normal;
        sub.rolling.stored_energy(n.stiffness, n.tangential_stiffness, effective_radius, sub.rolling_friction, spring)
    }
}

/// Where the sub-models keep their springs in a contact's history.
#[derive(Clone, Copy, Debug, Default)]
pub struct Layout {
    /// Offset of the shear displacement (3 doubles), `tangential history`.
    pub shear: Option<usize>,
    /// Offset of the rolling spring torque (3 doubles, `epsd` and `epsd2`).
    pub rolling_spring: Option<usize>,
}

impl Layout {
    pub fn of(law: &ResolvedGran) -> Layout {
        let Some(sub) = law.sub.values.first() else { return Layout::default() };
        let shear = (sub.tangential == TangentialModel::History).then_some(law.normal_history_len);
        let after_shear = law.normal_history_len + if shear.is_some() { 3 } else { 0 };
        Layout { shear, rolling_spring: (!sub.rolling.history().is_empty()).then_some(after_shear) }
    }
}

/// Per-particle force channels of one force evaluation.
#[derive(Debug, Default)]
struct Channels {
    /// Normal elastic force (hysteretic or Hertz, with f0), N.
    hys: Vec<Vec3>,
    /// Normal damping force, N.
    damp: Vec<Vec3>,
    /// Tangential force, N, and its torque, N m.
    tan: Vec<Vec3>,
    tan_torque: Vec<Vec3>,
    /// Rolling torque, N m.
    roll_torque: Vec<Vec3>,
}

/// Powers integrated by the trapezoid in time, W (index into `Ledger::power`).
const P_HYS: usize = 0;
const P_DAMP: usize = 1;
const P_TAN: usize = 2;
const P_ROLL: usize = 3;
/// Σ F_channel·v_wall over wall contacts (what the wall's motion puts in through a channel).
const Q_HYS: usize = 4;
const Q_DAMP: usize = 5;
const Q_TAN: usize = 6;
const P_GRAVITY: usize = 7;
/// Σ F·v + τ·ω of the total force.
const P_TOTAL: usize = 8;
const NPOWER: usize = 9;

/// The opt-in energy ledger of a deck (lives in the scene while `-energy` is given).
#[derive(Debug)]
pub struct Ledger {
    out: BufWriter<File>,
    path: String,
    channels: Channels,
    /// Σ F_channel·v_wall of the current evaluation.
    wall_power: [f64; 3],
    /// Energy stored in the contacts at the current evaluation, J: normal law, shear spring,
    /// epsd2 rolling spring.
    stored_normal: f64,
    stored_tangential: f64,
    stored_rolling: f64,
    /// Plastic dissipation since the start, J (closed form).
    plastic: f64,
    /// Powers of the last completed step, W, and their time integrals, J.
    power: [f64; NPOWER],
    work: [f64; NPOWER],
    /// Stored shear and rolling-spring energy at the first set-up, J.
    tangential_origin: f64,
    rolling_origin: f64,
    /// Kinetic energy brought in by inserted particles (less that of removed ones), J.
    inserted: f64,
    /// What changed between the end of a run and the next run's set-up, J (deck commands).
    deck: f64,
    /// The balance at the end of the last step, J (to find what the deck changed).
    last_total: Option<f64>,
    /// The balance at the first set-up (the residual's zero), J.
    baseline: f64,
    started: bool,
    /// The implicit rolling model's spin updates since the start.
    pub spin: SpinEnergy,
}

/// One row of the ledger, J.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Balance {
    pub ke_translational: f64,
    pub ke_rotational: f64,
    pub stored_normal: f64,
    pub stored_tangential: f64,
    pub stored_rolling: f64,
    pub w_gravity: f64,
    pub w_walls: f64,
    pub w_inserted: f64,
    pub w_other: f64,
    pub w_deck: f64,
    pub d_damping: f64,
    pub d_plastic: f64,
    pub d_friction: f64,
    pub d_rolling: f64,
}

impl Balance {
    /// KE + stored + dissipated − work in.
    pub fn total(&self) -> f64 {
        self.ke_translational + self.ke_rotational + self.stored_normal + self.stored_tangential + self.stored_rolling
            + self.d_damping
            + self.d_plastic
            + self.d_friction
            + self.d_rolling
            - self.w_gravity
            - self.w_walls
            - self.w_inserted
            - self.w_other
            - self.w_deck
    }

    /// The size of the terms, J: what the residual is small against.
    pub fn scale(&self) -> f64 {
        [
            self.ke_translational,
            self.ke_rotational,
            self.stored_normal,
            self.stored_tangential,
            self.stored_rolling,
            self.w_gravity,
            self.w_walls,
            self.w_inserted,
            self.w_other,
            self.w_deck,
            self.d_damping,
            self.d_plastic,
            self.d_friction,
            self.d_rolling,
        ]
        .iter()
        .map(|v| v.abs())
        .fold(0.0, f64::max)
    }
}

pub const CSV_HEADER: &str = "step,time,ke_translational,ke_rotational,stored_normal,stored_tangential,stored_rolling,w_gravity,w_walls,w_inserted,w_other,w_deck,d_damping,d_plastic,d_friction,d_rolling,residual,scale";

impl Ledger {
    /// A ledger writing its CSV to `path`.
    pub fn create(path: &str) -> Result<Ledger, String> {
        let file = File::create(path).map_err(|e| format!("cannot open energy file {path}: {e}"))?;
        let mut out = BufWriter::new(file);
        writeln!(out, "{CSV_HEADER}").map_err(|e| format!("energy file {path}: {e}"))?;
        Ok(Ledger {
            out,
            path: path.to_string(),
            channels: Channels::default(),
            wall_power: [0.0; 3],
            stored_normal: 0.0,
            stored_tangential: 0.0,
            stored_rolling: 0.0,
            plastic: 0.0,
            power: [0.0; NPOWER],
            work: [0.0; NPOWER],
            tangential_origin: 0.0,
            rolling_origin: 0.0,
            inserted: 0.0,
            deck: 0.0,
            last_total: None,
            baseline: 0.0,
            started: false,
            spin: SpinEnergy::default(),
        })
    }

    /// Forget everything but the file (a deck's `clear` starts a new simulation; its rows
    /// follow, from step 0).
    pub fn start_over(&mut self) {
        self.channels = Channels::default();
        self.wall_power = [0.0; 3];
        self.stored_normal = 0.0;
        self.stored_tangential = 0.0;
        self.stored_rolling = 0.0;
        self.plastic = 0.0;
        self.power = [0.0; NPOWER];
        self.work = [0.0; NPOWER];
        self.tangential_origin = 0.0;
        self.rolling_origin = 0.0;
        self.inserted = 0.0;
        self.deck = 0.0;
        self.last_total = None;
        self.baseline = 0.0;
        self.started = false;
        self.spin = SpinEnergy::default();
    }

    /// Start a force evaluation of `n` particles: clear the channels and the stored sums.
    pub fn begin_forces(&mut self, n: usize) {
        let c = &mut self.channels;
        for v in [&mut c.hys, &mut c.damp, &mut c.tan, &mut c.tan_torque, &mut c.roll_torque] {
            v.clear();
            v.resize(n, [0.0; 3]);
        }
        self.wall_power = [0.0; 3];
        self.stored_normal = 0.0;
        self.stored_tangential = 0.0;
        self.stored_rolling = 0.0;
    }

    /// Record one evaluated contact of particle i (and j, for a pair): split its force into
    /// the channels, add the energy it stores and, when `update` (a step, not a set-up), its
    /// plastic dissipation.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn record<K: ContactEnergy>(
        &mut self,
        kernel: &K,
        layout: Layout,
        i: usize,
        itype: u32,
        other: (Other, Option<usize>),
        kin: &Kinematics,
        c: &ContactForces,
        before: f64,
        history: &[f64],
        radius: f64,
        wall_velocity: Vec3,
        update: bool,
    ) {
        let en = kin.en;
        let fnormal = c.normal.force;
        // Fn = elastic + damping, damping = −γn vn (every kernel's order of summation).
        let damping = -c.normal.damping * kin.normal_velocity;
        let elastic = fnormal - damping;
        let f_hys = scale(en, elastic);
        let f_damp = scale(en, damping);
        let f_tan = [c.force_i[0] - fnormal * en[0], c.force_i[1] - fnormal * en[1], c.force_i[2] - fnormal * en[2]];
        let arm = cross(en, f_tan);
        let t_tan_i = scale(arm, -kin.lever_i);
        let t_roll_i = sub(c.torque_i, t_tan_i);
        let ch = &mut self.channels;
        add(&mut ch.hys[i], f_hys);
        add(&mut ch.damp[i], f_damp);
        add(&mut ch.tan[i], f_tan);
        add(&mut ch.tan_torque[i], t_tan_i);
        add(&mut ch.roll_torque[i], t_roll_i);
        if let Some(j) = other.1 {
            let t_tan_j = scale(arm, -kin.lever_j);
            let t_roll_j = sub(c.torque_j, t_tan_j);
            add(&mut ch.hys[j], scale(f_hys, -1.0));
            add(&mut ch.damp[j], scale(f_damp, -1.0));
            add(&mut ch.tan[j], scale(f_tan, -1.0));
            add(&mut ch.tan_torque[j], t_tan_j);
            add(&mut ch.roll_torque[j], t_roll_j);
        } else {
            self.wall_power[0] += dot(f_hys, wall_velocity);
            self.wall_power[1] += dot(f_damp, wall_velocity);
            self.wall_power[2] += dot(f_tan, wall_velocity);
        }
        let (stored, plastic) = kernel.normal_energy(itype, other.0, kin.overlap, before, history, c);
        self.stored_normal += stored;
        if update {
            self.plastic += plastic;
        }
        if layout.shear.is_some() || layout.rolling_spring.is_some() {
            let kt = c.normal.tangential_stiffness;
            if let Some(o) = layout.shear {
                self.stored_tangential += spring_energy(kt, [history[o], history[o + 1], history[o + 2]]);
            }
            if let Some(o) = layout.rolling_spring {
                self.stored_rolling += kernel.rolling_energy(itype, other.0, c, radius, &history[o..o + 3]);
            }
        }
    }
}

#[inline(always)]
fn add(a: &mut Vec3, b: Vec3) {
    a[0] += b[0];
    a[1] += b[1];
    a[2] += b[2];
}

#[inline(always)]
fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// Translational and rotational kinetic energy of all particles, J.
pub fn kinetic_energy(p: &Particles) -> (f64, f64) {
    let mut translational = 0.0;
    let mut rotational = 0.0;
    for i in 0..p.len() {
        translational += 0.5 * p.mass[i] * dot(p.v[i], p.v[i]);
        rotational += 0.5 * INERTIA * p.mass[i] * p.radius[i] * p.radius[i] * dot(p.omega[i], p.omega[i]);
    }
    (translational, rotational)
}

/// The ledger as a contact loop's tally (`force::Tally`): every evaluated contact, of the
/// pair loop and of the wall loops, is split into the channels as it is added.
pub struct LedgerTally<'a> {
    pub ledger: &'a mut Ledger,
    pub layout: Layout,
}

impl<K: ContactEnergy> Tally<K> for LedgerTally<'_> {
    const RECORDS: bool = true;
    fn pair(&mut self, kernel: &K, i: usize, j: usize, itype: u32, jtype: u32, kin: &Kinematics, c: &ContactForces, before: f64, history: &[f64], radius: f64, update: bool) {
        self.ledger.record(kernel, self.layout, i, itype, (Other::Particle(jtype), Some(j)), kin, c, before, history, radius, [0.0; 3], update);
    }
    fn wall(&mut self, kernel: &K, i: usize, itype: u32, kin: &Kinematics, c: &ContactForces, before: f64, history: &[f64], radius: f64, wall_velocity: Vec3, update: bool) {
        self.ledger.record(kernel, self.layout, i, itype, (Other::Wall, None), kin, c, before, history, radius, wall_velocity, update);
    }
}

impl Ledger {
    /// The powers of the current forces at the current (full-step) velocities, W.
    fn powers(&self, p: &Particles, gravity: &[(u32, Vec3)]) -> [f64; NPOWER] {
        let mut w = [0.0; NPOWER];
        let c = &self.channels;
        let n = p.len().min(c.hys.len());
        for i in 0..n {
            let (v, omega) = (p.v[i], p.omega[i]);
            w[P_HYS] += dot(c.hys[i], v);
            w[P_DAMP] += dot(c.damp[i], v);
            w[P_TAN] += dot(c.tan[i], v) + dot(c.tan_torque[i], omega);
            w[P_ROLL] += dot(c.roll_torque[i], omega);
            w[P_TOTAL] += dot(p.f[i], v) + dot(p.torque[i], omega);
        }
        w[Q_HYS] = self.wall_power[0];
        w[Q_DAMP] = self.wall_power[1];
        w[Q_TAN] = self.wall_power[2];
        for &(groupbit, a) in gravity {
            for i in 0..p.len() {
                if p.mask[i] & groupbit != 0 {
                    w[P_GRAVITY] += p.mass[i] * dot(a, p.v[i]);
                }
            }
        }
        w
    }

    /// The ledger's terms now.
    pub fn balance(&self, p: &Particles) -> Balance {
        let (ke_translational, ke_rotational) = kinetic_energy(p);
        let mut w = self.work;
        w[P_TAN] += self.spin.torque_work;
        w[P_TOTAL] += self.spin.torque_work;
        let tangential_absorbed = w[Q_TAN] - w[P_TAN];
        let rolling_absorbed = -w[P_ROLL] + self.spin.dissipated;
        Balance {
            ke_translational,
            ke_rotational,
            stored_normal: self.stored_normal,
            stored_tangential: self.stored_tangential,
            stored_rolling: self.stored_rolling,
            w_gravity: w[P_GRAVITY],
            w_walls: w[Q_HYS] + w[Q_DAMP] + w[Q_TAN],
            w_inserted: self.inserted,
            w_other: w[P_TOTAL] - (w[P_HYS] + w[P_DAMP] + w[P_TAN] + w[P_ROLL] + w[P_GRAVITY]),
            w_deck: self.deck,
            d_damping: w[Q_DAMP] - w[P_DAMP],
            d_plastic: self.plastic,
            d_friction: tangential_absorbed - (self.stored_tangential - self.tangential_origin),
            d_rolling: rolling_absorbed - (self.stored_rolling - self.rolling_origin),
        }
    }

    /// The residual now: the balance less its value at the first set-up, J.
    pub fn residual(&self, p: &Particles) -> f64 {
        self.balance(p).total() - self.baseline
    }
}

impl Ledger {
    /// Hook: the set-up's forces are computed. The powers become the start of the trapezoid;
    /// the first set-up is the residual's zero; at a later one, whatever the deck changed since
    /// the last step (velocities set, a wall removed with the energy stored in its contacts,
    /// spheres inserted at set-up) is booked as `w_deck`, so the residual carries on.
    /// `gravity`: the gravity fixes as (group bit, acceleration).
    pub fn setup(&mut self, p: &Particles, gravity: &[(u32, Vec3)]) {
        self.power = self.powers(p, gravity);
        if !self.started {
            self.tangential_origin = self.stored_tangential;
            self.rolling_origin = self.stored_rolling;
            self.started = true;
        }
        let now = self.balance(p).total();
        match self.last_total {
            Some(before) => self.deck += now - before,
            None => self.baseline = now,
        }
        self.last_total = Some(self.balance(p).total());
    }

    /// Hook: the step's final integration is done (full-step velocities): integrate the powers.
    pub fn end_of_step(&mut self, p: &Particles, gravity: &[(u32, Vec3)], dt: f64) {
        let now = self.powers(p, gravity);
        for k in 0..NPOWER {
            self.work[k] += 0.5 * dt * (self.power[k] + now[k]);
        }
        self.power = now;
        self.last_total = Some(self.balance(p).total());
    }

    /// Hook, after a neighbour rebuild: `before` is the kinetic energy before it, so the
    /// change is what insertion (or the loss of particles) brought in.
    pub fn rebuilt(&mut self, p: &Particles, before: f64) {
        let (t, r) = kinetic_energy(p);
        self.inserted += t + r - before;
    }

    /// Hook: a thermo line was written at `step` (simulated time `time`, s); write the row.
    pub fn write_row(&mut self, p: &Particles, step: u64, time: f64) -> Result<(), String> {
        let b = self.balance(p);
        let residual = b.total() - self.baseline;
        let values = [
            b.ke_translational,
            b.ke_rotational,
            b.stored_normal,
            b.stored_tangential,
            b.stored_rolling,
            b.w_gravity,
            b.w_walls,
            b.w_inserted,
            b.w_other,
            b.w_deck,
            b.d_damping,
            b.d_plastic,
            b.d_friction,
            b.d_rolling,
            residual,
            b.scale(),
        ];
        let mut row = format!("{step},{time:e}");
        for v in values {
            row.push_str(&format!(",{v:e}"));
        }
        writeln!(self.out, "{row}").and_then(|_| self.out.flush()).map_err(|e| format!("energy file {}: {e}", self.path))
    }
}
