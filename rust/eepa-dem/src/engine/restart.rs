//! `write_restart` and `read_restart`: what of the engine a restart file keeps (the format
//! itself is `state::restart`).

use super::{arg, Engine};
use crate::state::restart::{self, SavedFix, Snapshot};

impl Engine {
    pub(super) fn write_restart(&mut self, args: &[String]) -> Result<(), String> {
        let path = arg(args, 0, "write_restart FILE")?;
        if args.len() > 1 {
            return Err(format!("write_restart keyword '{}' is not supported", args[1]));
        }
        let path = path.replace('*', &self.step.to_string());
        let domain = self.scene.domain().map_err(|_| "Write_restart command before simulation box is defined".to_string())?;
        let c = &self.state.contacts;
        let fixes = self
            .fixes
            .iter()
            .filter_map(|f| f.save_state(&self.scene).map(|data| SavedFix { id: f.id().to_string(), style: f.style().to_string(), data }))
            .collect();
        let snapshot = Snapshot {
            step: self.step,
            time_origin: self.time_origin,
            time_origin_step: self.time_origin_step,
            dt: self.settings.dt,
            sort_every: self.settings.sort_every,
            sort_binsize: self.settings.sort_binsize,
            next_sort: self.state.next_sort,
            domain,
            groups: &self.groups,
            particles: &self.scene.particles,
            stride: c.stride,
            pairs: &c.pairs,
            ids_at_build: &self.state.ids_at_build,
            history: &c.history,
            touched: &c.touched,
            fixes,
        };
        restart::write(&snapshot, &path)
    }

    /// Read a restart file into a fresh engine state (no box may exist yet).
    pub(super) fn read_restart(&mut self, args: &[String]) -> Result<(), String> {
        let path = arg(args, 0, "read_restart FILE")?;
        if args.len() > 1 {
            return Err(format!("read_restart keyword '{}' is not supported", args[1]));
        }
        if self.scene.domain.is_some() {
            return Err("Cannot read_restart after simulation box is defined".into());
        }
        let r = restart::read(path)?;
        let n = r.particles.len();
        // Everything read: now change the engine.
        self.step = r.step;
        self.time_origin = r.time_origin;
        self.time_origin_step = r.time_origin_step;
        self.settings.dt = r.dt;
        self.settings.sort_every = r.sort_every;
        self.settings.sort_binsize = r.sort_binsize;
        self.state.next_sort = r.next_sort;
        self.settings.atom_style = true;
        self.settings.units = true;
        self.scene.boundary = Some(r.domain.boundary);
        self.scene.domain = Some(r.domain);
        self.groups = r.groups;
        self.scene.particles = r.particles;
        self.state.contacts.restore(r.stride, r.pairs, r.history, r.touched, n)?;
        self.state.ids_at_build = self.scene.particles.id.clone();
        self.state.force_rebuild = true;
        self.restart_states = r.fixes;
        self.has_run = false;
        let step = self.step;
        self.out.line(&format!("  {n} atoms, step {step}, from restart file {path}"));
        Ok(())
    }
}
