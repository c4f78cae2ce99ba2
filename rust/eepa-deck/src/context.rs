//! What an expression can ask of the engine. The crate knows no physics: every thermo keyword,
//! compute, fix, group and atom value comes through [`EvalContext`].

/// Where the current run stands; needed by `ramp`, `vdisplace`, `swiggle` and `cwiggle`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunProgress {
    /// Current timestep number.
    pub step: i64,
    /// Timestep number at which the current `run` started.
    pub begin_step: i64,
    /// Timestep number at which the current `run` will end.
    pub end_step: i64,
    /// Timestep size (time units of the deck's `units`).
    pub dt: f64,
}

/// The engine's answers to the references an equal-style formula can contain.
///
/// Each method returns `Err(message)` with a one-line reason when the engine cannot answer
/// (unknown ID, wrong index, no simulation box yet...). Indices are 1-based, as written in the
/// deck (`c_ID[2]` passes `[2]`). The trait is object safe; hosts use interior mutability if
/// answering needs to update cached state.
pub trait EvalContext {
    /// A thermo keyword used as a bare word, e.g. `step`, `dt`, `time`, `atoms`, `ke`, `cpu`.
    fn thermo_keyword(&self, name: &str) -> Result<f64, String>;

    /// `c_ID` (no index), `c_ID[i]` or `c_ID[i][j]`.
    fn compute_value(&self, id: &str, indices: &[usize]) -> Result<f64, String>;

    /// `f_ID` (no index), `f_ID[i]` or `f_ID[i][j]`.
    fn fix_value(&self, id: &str, indices: &[usize]) -> Result<f64, String>;

    /// A group function such as `count(all)`, `mass(all)`, `xcm(all,z)`, `bound(all,zmax)`,
    /// `vcm(g,x)`, `ke(g,region)`. `args` are the raw comma-separated texts, trimmed; the first is
    /// the group ID.
    fn group_function(&self, name: &str, args: &[String]) -> Result<f64, String>;

    /// A per-atom value of the atom with global ID `atom_id`, e.g. `x[12]` or `vz[3]`.
    fn atom_value(&self, name: &str, atom_id: usize) -> Result<f64, String> {
        let _ = atom_id;
        Err(format!(
            "atom value '{name}[...]' is not supported by this engine"
        ))
    }

    /// How many atoms an atom-style formula gives values for.
    fn atom_count(&self) -> Result<usize, String> {
        Err("atom-style variables are not supported by this engine".into())
    }

    /// A bare per-atom vector in an atom-style formula (`x`, `vz`, `mass`, `r`, ...): one
    /// value per atom, in the engine's order.
    fn atom_vector(&self, name: &str) -> Result<Vec<f64>, String> {
        Err(format!("atom vector '{name}' is not supported by this engine"))
    }

    /// `c_ID` or `c_ID[k]` in an atom-style formula: `Some(values)` when it names the
    /// compute's per-atom vector or column k (one value per atom), `None` when it names a
    /// global value, which [`EvalContext::compute_value`] gives.
    fn compute_atom(&self, id: &str, indices: &[usize]) -> Result<Option<Vec<f64>>, String> {
        let _ = (id, indices);
        Ok(None)
    }

    /// The current run's step range, or `Err` between runs.
    fn run_progress(&self) -> Result<RunProgress, String> {
        Err("this function can only be used during a run".into())
    }

    /// Whether a `fix property/global` with variable name `name` exists; LIGGGHTS's
    /// `if "property_NAME" then ...` form asks this.
    fn has_global_property(&self, name: &str) -> Result<bool, String> {
        let _ = name;
        Err("'if \"property_...\"' is not supported by this engine".into())
    }
}

/// The context before a simulation box exists: every engine reference is an error, as in
/// LIGGGHTS ("Variable evaluation before simulation box is defined").
#[derive(Debug, Clone, Copy, Default)]
pub struct NoEngine;

const NO_BOX: &str = "Variable evaluation before simulation box is defined";

impl EvalContext for NoEngine {
    fn thermo_keyword(&self, _name: &str) -> Result<f64, String> {
        Err(NO_BOX.into())
    }
    fn compute_value(&self, _id: &str, _indices: &[usize]) -> Result<f64, String> {
        Err(NO_BOX.into())
    }
    fn fix_value(&self, _id: &str, _indices: &[usize]) -> Result<f64, String> {
        Err(NO_BOX.into())
    }
    fn group_function(&self, _name: &str, _args: &[String]) -> Result<f64, String> {
        Err(NO_BOX.into())
    }
    fn atom_value(&self, _name: &str, _atom_id: usize) -> Result<f64, String> {
        Err(NO_BOX.into())
    }
}
