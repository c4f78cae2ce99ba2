//! Contact-model selection: `pair_style gran model M tangential T rolling_friction R settings...`
//! (and the same words in `fix wall/gran`) parsed into a [`GranSpec`], then resolved once per run
//! against the property store into a [`ResolvedGran`]: per type pair, validated constants of one
//! concrete normal model plus LIGGGHTS' tangential and rolling sub-models. The force loops are
//! monomorphised over the resolved law (see `step::force`), so nothing is dispatched per contact.

use eepa_law::contact::{Cohesion, SubModels};
use eepa_law::native::{effective_youngs_modulus, EdinburghNormal, EdinburghStiffness, Hertz, Hooke, HookeHysteresis, HookeStiffness};
use eepa_law::{FrictionLimit, HistoryValue, Law, Layout, Linear, NormalModel, NormalParams, PairParams, RollingModel, Shape, TangentialModel};

use super::parse::on_off;
use super::properties::Properties;

/// The normal models this engine implements (LIGGGHTS' names).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalKind {
    /// `eepa`: the project's law (eepa-law), property names as the LIGGGHTS shim registers them.
    Eepa,
    /// `edinburgh/stiffness` with `fixKc on`.
    EdinburghStiffness,
    /// `hooke/stiffness`.
    HookeStiffness,
    /// `hertz`.
    Hertz,
    /// `hooke`: kn from Young's modulus and `characteristicVelocity`.
    Hooke,
    /// `hooke/hysteresis`.
    HookeHysteresis,
}

/// LIGGGHTS' cohesion models (`cohesion sjkr | sjkr2 | off`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CohesionKind {
    Off,
    Sjkr,
    Sjkr2,
}

impl CohesionKind {
    pub fn name(self) -> &'static str {
        match self {
            CohesionKind::Off => "off",
            CohesionKind::Sjkr => "sjkr",
            CohesionKind::Sjkr2 => "sjkr2",
        }
    }
}

impl NormalKind {
    pub fn name(self) -> &'static str {
        match self {
            NormalKind::Eepa => "eepa",
            NormalKind::EdinburghStiffness => "edinburgh/stiffness",
            NormalKind::HookeStiffness => "hooke/stiffness",
            NormalKind::Hertz => "hertz",
            NormalKind::Hooke => "hooke",
            NormalKind::HookeHysteresis => "hooke/hysteresis",
        }
    }

    /// The model's history doubles, as the law declares them (the exponents do not change it).
    pub fn history(self) -> &'static [HistoryValue] {
        match self {
            NormalKind::Eepa => eepa_law::normal::EEPA_HISTORY,
            NormalKind::EdinburghStiffness => <EdinburghNormal<Linear> as NormalModel>::HISTORY,
            NormalKind::HookeStiffness => HookeStiffness::HISTORY,
            NormalKind::Hertz => Hertz::HISTORY,
            NormalKind::Hooke => Hooke::HISTORY,
            NormalKind::HookeHysteresis => HookeHysteresis::HISTORY,
        }
    }
}

/// A parsed `model ... tangential ... rolling_friction ... [settings]` specification.
#[derive(Clone, Debug, PartialEq)]
pub struct GranSpec {
    pub normal: NormalKind,
    pub tangential: TangentialModel,
    pub cohesion: CohesionKind,
    pub rolling: RollingModel,
    /// `tangential_damping` (default on for every model here).
    pub tangential_damping: bool,
    /// `limitForce`; `None` = the model's default (on for edinburgh/stiffness, off otherwise).
    pub limit_force: Option<bool>,
    /// `fixKc` (edinburgh/stiffness; must be on).
    pub fix_kc: bool,
    /// `absolute_damping` (hooke/stiffness).
    pub absolute_damping: bool,
    /// `eepaFrictionLimit` (eepa).
    pub eepa_friction_limit: bool,
    /// `eepaRepulsiveFriction` (eepa): sliding and rolling bounded by max(Fn, 0).
    pub eepa_repulsive_friction: bool,
    /// `torsionTorque` (rolling models; must be off).
    pub torsion_torque: bool,
    /// `ktToKnUser` (hooke): kt = 2/7 kn.
    pub kt_to_kn: bool,
}

impl GranSpec {
    /// Parse the model words at the start of `args` (`model M [tangential T] [cohesion off]
    /// [rolling_friction R] [surface default]`). Returns the spec with default settings and
    /// the number of words consumed.
    pub fn parse_models(args: &[String]) -> Result<(GranSpec, usize), String> {
        let mut i = 0;
        let word = |i: usize| args.get(i).map(|s| s.as_str());
        if word(0) != Some("model") || args.len() < 2 {
            return Err("expected 'model NAME' (e.g. 'model hertz tangential history')".into());
        }
        let normal = match args[1].as_str() {
            "eepa" => NormalKind::Eepa,
            "edinburgh/stiffness" => NormalKind::EdinburghStiffness,
            "hooke/stiffness" => NormalKind::HookeStiffness,
            "hertz" => NormalKind::Hertz,
            "hooke" => NormalKind::Hooke,
            "hooke/hysteresis" => NormalKind::HookeHysteresis,
            other => {
                return Err(format!(
                    "normal model '{other}' is not supported (supported: eepa, edinburgh/stiffness, hooke/stiffness, hertz, hooke, hooke/hysteresis)"
                ))
            }
        };
        i += 2;
        let mut tangential = TangentialModel::Off;
        if word(i) == Some("tangential") {
            tangential = match word(i + 1) {
                Some("history") => TangentialModel::History,
                Some("no_history") => TangentialModel::NoHistory,
                Some("off") => TangentialModel::Off,
                Some(other) => {
                    return Err(format!("tangential model '{other}' is not supported (supported: history, no_history, off)"))
                }
                None => return Err("'tangential' needs a model name".into()),
            };
            i += 2;
        }
        let mut cohesion = CohesionKind::Off;
        if word(i) == Some("cohesion") {
            cohesion = match word(i + 1) {
                Some("off") => CohesionKind::Off,
                Some("sjkr") => CohesionKind::Sjkr,
                Some("sjkr2") => CohesionKind::Sjkr2,
                Some(other) => return Err(format!("cohesion model '{other}' is not supported (supported: sjkr, sjkr2, off)")),
                None => return Err("'cohesion' needs a model name".into()),
            };
            i += 2;
        }
        let mut rolling = RollingModel::Off;
        if word(i) == Some("rolling_friction") {
            rolling = match word(i + 1) {
                Some("cdt") => RollingModel::Cdt,
                Some("epsd") => RollingModel::Epsd,
                Some("epsd2") => RollingModel::Epsd2,
                Some("edem") => RollingModel::Edem,
                Some("edem/implicit") => RollingModel::EdemImplicit,
                Some("off") => RollingModel::Off,
                Some(other) => {
                    return Err(format!(
                        "rolling_friction model '{other}' is not supported (supported: cdt, epsd, epsd2, edem, edem/implicit, off)"
                    ))
                }
                None => return Err("'rolling_friction' needs a model name".into()),
            };
            i += 2;
        }
        if word(i) == Some("surface") {
            match word(i + 1) {
                Some("default") => {}
                Some(other) => return Err(format!("surface model '{other}' is not supported (only 'default')")),
                None => return Err("'surface' needs a model name".into()),
            }
            i += 2;
        }
        // The LIGGGHTS plugin registers its models and rolling models with cohesion off only: a
        // model exists in both engines or in neither.
        if cohesion != CohesionKind::Off && (normal == NormalKind::Eepa || matches!(rolling, RollingModel::Edem | RollingModel::EdemImplicit)) {
            return Err(format!(
                "cohesion {} is not available with model eepa or rolling_friction edem / edem/implicit (the LIGGGHTS plugin registers those with cohesion off only)",
                cohesion.name()
            ));
        }
        for w in &args[i..] {
            if matches!(w.as_str(), "tangential" | "cohesion" | "rolling_friction" | "surface" | "model") {
                // LIGGGHTS' order is fixed: a sub-model word after the settings started is an error.
                return Err(format!(
                    "'{w}' is out of order: LIGGGHTS takes model, tangential, cohesion, rolling_friction, surface, then settings"
                ));
            }
        }
        let spec = GranSpec {
            normal,
            tangential,
            cohesion,
            rolling,
            tangential_damping: true,
            limit_force: None,
            fix_kc: false,
            absolute_damping: false,
            eepa_friction_limit: false,
            eepa_repulsive_friction: false,
            torsion_torque: false,
            kt_to_kn: false,
        };
        Ok((spec, i))
    }

    /// Parse `key on|off` settings (all of `args`).
    pub fn parse_settings(&mut self, args: &[String]) -> Result<(), String> {
        let mut i = 0;
        while i < args.len() {
            let key = args[i].as_str();
            let value = args.get(i + 1).ok_or_else(|| format!("setting '{key}' needs 'on' or 'off'"))?;
            let on = on_off(value, key)?;
            let normal = self.normal;
            match key {
                "tangential_damping" => self.tangential_damping = on,
                "limitForce" if normal != NormalKind::Eepa => self.limit_force = Some(on),
                "fixKc" if normal == NormalKind::EdinburghStiffness => self.fix_kc = on,
                "absolute_damping" if normal == NormalKind::HookeStiffness => self.absolute_damping = on,
                "eepaFrictionLimit" if normal == NormalKind::Eepa => self.eepa_friction_limit = on,
                "eepaRepulsiveFriction" if normal == NormalKind::Eepa => self.eepa_repulsive_friction = on,
                // hooke/hysteresis inherits hooke's settings (and reads neither).
                "ktToKnUser" if matches!(normal, NormalKind::Hooke | NormalKind::HookeHysteresis) => self.kt_to_kn = on,
                "viscous" if matches!(normal, NormalKind::Hooke | NormalKind::HookeHysteresis) => {
                    if on {
                        return Err("setting 'viscous on' (the Stokes-number restitution) is not supported".into());
                    }
                }
                "tangential_reduce" if self.cohesion != CohesionKind::Off => {
                    if on {
                        return Err("setting 'tangential_reduce on' is not supported".into());
                    }
                }
                "torsionTorque" if matches!(self.rolling, RollingModel::Cdt | RollingModel::Epsd | RollingModel::Epsd2) => {
                    if on {
                        return Err("setting 'torsionTorque on' is not supported".into());
                    }
                    self.torsion_torque = false;
                }
                "computeElasticPotential" | "computeDissipatedEnergy" | "heating_normal_hertz" | "heating_normal_hooke" | "heating_tracking"
                | "heating_tangential_history" | "disableNormalWhenBonded" => {
                    if on {
                        return Err(format!("setting '{key} on' is not supported"));
                    }
                }
                _ => return Err(format!("setting '{key}' is not supported by model {}", normal.name())),
            }
            i += 2;
        }
        if self.normal == NormalKind::EdinburghStiffness && !self.fix_kc {
            return Err("model edinburgh/stiffness needs 'fixKc on' (its fixKc off branch, the surface-energy adhesion, is not implemented)".into());
        }
        if self.eepa_friction_limit && self.eepa_repulsive_friction {
            return Err("settings 'eepaFrictionLimit on' and 'eepaRepulsiveFriction on' are alternatives (the normal force that bounds friction is Fn + kadh delta^chi - f0 or max(Fn, 0)): turn one off".into());
        }
        Ok(())
    }

    /// Which normal force bounds sliding and rolling (model eepa's settings).
    pub fn friction_limit(&self) -> FrictionLimit {
        match (self.eepa_friction_limit, self.eepa_repulsive_friction) {
            (true, _) => FrictionLimit::Eepa,
            (false, true) => FrictionLimit::Repulsive,
            (false, false) => FrictionLimit::Coulomb,
        }
    }

    /// Whether `limitForce` is in effect.
    pub fn limit_force(&self) -> bool {
        self.limit_force.unwrap_or(self.normal == NormalKind::EdinburghStiffness)
    }
}

/// A value per ordered type pair, row-major over 1-based types.
#[derive(Clone, Debug)]
pub struct Table<T> {
    pub n: usize,
    pub values: Vec<T>,
}

impl<T> Table<T> {
    /// The entry of particle types (itype, jtype) of a pair table.
    #[inline(always)]
    pub fn get(&self, itype: u32, jtype: u32) -> &T {
        &self.values[(itype as usize - 1) * self.n + (jtype as usize - 1)]
    }

    /// The entry of particle type `itype` of a wall table (one column: the wall's type).
    #[inline(always)]
    pub fn get_wall(&self, itype: u32) -> &T {
        &self.values[itype as usize - 1]
    }
}

/// The normal law resolved for every type pair.
#[derive(Clone, Debug)]
pub enum NormalLaws {
    Eepa { laws: Table<Law>, shape: Shape },
    Edinburgh { params: Table<EdinburghStiffness>, shape: Shape },
    Hooke(Table<HookeStiffness>),
    Hertz(Table<Hertz>),
    /// `hooke` (the Hooke above is `hooke/stiffness`).
    HookeFitted(Table<Hooke>),
    HookeHysteresis(Table<HookeHysteresis>),
}

/// Everything the force loop needs for one contact style (the pair style or one wall).
#[derive(Clone, Debug)]
pub struct ResolvedGran {
    pub spec: GranSpec,
    pub normal: NormalLaws,
    pub sub: Table<SubModels>,
    /// What each double of a contact's history holds, as the models declare it.
    pub layout: Layout,
    /// Doubles of history per contact: the normal model's, then the sub-models'.
    pub history_len: usize,
    /// Doubles of that history the normal model owns (they come first).
    pub normal_history_len: usize,
}

impl ResolvedGran {
    /// For each history double, whether LIGGGHTS negates it when a pair's i/j orientation
    /// flips at a rebuild (the newtonflag of `add_history_value`), as each model declares it:
    /// the shear spring and the epsd2 torque, as physics wants, but also edinburgh's maximum
    /// overlap, which LIGGGHTS registers with flag 1; the eepa shim registers its maximum
    /// overlap with flag 0.
    pub fn flip_on_swap(&self) -> Vec<bool> {
        self.layout.iter().map(|value| value.flips_on_swap).collect()
    }
}

/// Which side of a contact is a wall: `None` for particle pairs, `Some(type)` for a wall of atom
/// type `type` (properties are read at [particle type][wall type]).
pub type WallType = Option<u32>;

/// Material context for resolution.
pub struct MaterialContext<'a> {
    pub properties: &'a Properties,
    pub ntypes: usize,
    /// `hard_particles yes`.
    pub hard_particles: bool,
}

impl ResolvedGran {
    /// Validate and tabulate the law for all type pairs (particles) or for all particle types
    /// against `wall` (walls). `caller` names the command for error messages.
    pub fn resolve(spec: &GranSpec, ctx: &MaterialContext, wall: WallType, caller: &str) -> Result<ResolvedGran, String> {
        let n = ctx.ntypes;
        let props = ctx.properties;
        let model_caller = format!("{caller}: model {}", spec.normal.name());
        // Pairs (i, j) the table covers, 1-based; for walls j is fixed to the wall type.
        let pairs: Vec<(usize, usize)> = match wall {
            None => (1..=n).flat_map(|i| (1..=n).map(move |j| (i, j))).collect(),
            Some(w) => (1..=n).map(|i| (i, w as usize)).collect(),
        };
        if let Some(w) = wall {
            if w as usize > n || w == 0 {
                return Err(format!("{caller}: wall type {w} must be between 1 and the number of atom types ({n})"));
            }
        }
        let at = |table: &[f64], (i, j): (usize, usize)| table[(i - 1) * n + (j - 1)];
        let (tn, tj) = match wall {
            None => (n, n),
            Some(_) => (n, 1),
        };
        let _ = tn;
        fn make<T>(n: usize, values: Vec<T>) -> Table<T> {
            Table { n, values }
        }

        let restitution = |name: &str| -> Result<Vec<f64>, String> {
            let e = props.per_type_pair(name, n, &model_caller)?;
            if let Some(bad) = e.iter().find(|&&v| !(v > 0.05 && v <= 1.0)) {
                return Err(format!("{model_caller}: 0.05 < coefficientRestitution <= 1 required, got {bad}"));
            }
            Ok(e)
        };

        // Young's modulus and Poisson's ratio per type, checked as LIGGGHTS' Yeff and Geff do.
        let elastic = || -> Result<(Vec<f64>, Vec<f64>), String> {
            let youngs = props.per_type("youngsModulus", n, &model_caller)?;
            let poisson = props.per_type("poissonsRatio", n, &model_caller)?;
            for &y in &youngs {
                if y < 5e6 {
                    return Err(format!("{model_caller}: youngsModulus >= 5e6 required for SI units, got {y}"));
                }
                if y > 1e9 && !ctx.hard_particles {
                    return Err(format!(
                        "{model_caller}: youngsModulus <= 1e9 required for SI units (use command 'hard_particles yes' to override), got {y}"
                    ));
                }
            }
            if let Some(bad) = poisson.iter().find(|&&v| !(0.0..=0.5).contains(&v)) {
                return Err(format!("{model_caller}: 0 <= poissonsRatio <= 0.5 required, got {bad}"));
            }
            Ok((youngs, poisson))
        };
        // hooke's constants of each pair (also hooke/hysteresis's).
        let hooke = || -> Result<Vec<Hooke>, String> {
            let (youngs, poisson) = elastic()?;
            let e = restitution("coefficientRestitution")?;
            let velocity = props.scalar("characteristicVelocity", &model_caller)?;
            if !(velocity >= 1e-2) {
                return Err(format!("{model_caller}: characteristicVelocity >= 1e-2 required for SI units, got {velocity}"));
            }
            Ok(pairs
                .iter()
                .map(|&(i, j)| Hooke {
                    effective_youngs_modulus: effective_youngs_modulus(youngs[i - 1], poisson[i - 1], youngs[j - 1], poisson[j - 1]),
                    log_restitution: at(&e, (i, j)).ln(),
                    characteristic_velocity: velocity,
                    kt_to_kn: spec.kt_to_kn,
                    tangential_damping: spec.tangential_damping,
                    limit_force: spec.limit_force(),
                })
                .collect())
        };

        let normal = match spec.normal {
            NormalKind::Hooke => NormalLaws::HookeFitted(make(tj, hooke()?)),
            NormalKind::HookeHysteresis => {
                let ratio2 = props.per_type_pair("coefficientMaxElasticStiffness", n, &model_caller)?;
                let ratio_c = props.per_type_pair("coefficientAdhesionStiffness", n, &model_caller)?;
                let depth = props.per_type_pair("coefficientPlasticityDepth", n, &model_caller)?;
                let mut values = Vec::with_capacity(pairs.len());
                for (h, &p) in hooke()?.into_iter().zip(&pairs) {
                    let v = HookeHysteresis {
                        hooke: h,
                        max_stiffness_ratio: at(&ratio2, p),
                        adhesion_ratio: at(&ratio_c, p),
                        plasticity_depth: at(&depth, p),
                    };
                    // LIGGGHTS checks none of these; outside them its formulas divide by zero
                    // or give a negative plastic overlap.
                    if !(v.max_stiffness_ratio > 1.0) {
                        return Err(format!("{model_caller}: coefficientMaxElasticStiffness (k2max/kn) must be > 1, got {}", v.max_stiffness_ratio));
                    }
                    if !(v.adhesion_ratio >= 0.0) || !(v.plasticity_depth > 0.0) {
                        return Err(format!(
                            "{model_caller}: coefficientAdhesionStiffness >= 0 and coefficientPlasticityDepth > 0 required, got {} and {}",
                            v.adhesion_ratio, v.plasticity_depth
                        ));
                    }
                    values.push(v);
                }
                NormalLaws::HookeHysteresis(make(tj, values))
            }
            NormalKind::Hertz => {
                let (youngs, poisson) = elastic()?;
                let e = restitution("coefficientRestitution")?;
                let values = pairs
                    .iter()
                    .map(|&(i, j)| {
                        Hertz::from_materials(
                            youngs[i - 1],
                            poisson[i - 1],
                            youngs[j - 1],
                            poisson[j - 1],
                            at(&e, (i, j)),
                            spec.tangential_damping,
                            spec.limit_force(),
                        )
                    })
                    .collect();
                NormalLaws::Hertz(make(tj, values))
            }
            NormalKind::HookeStiffness => {
                let kn = props.per_type_pair("kn", n, &model_caller)?;
                let kt = props.per_type_pair("kt", n, &model_caller)?;
                let (gn_name, gt_name) =
                    if spec.absolute_damping { ("gamman_abs", "gammat_abs") } else { ("gamman", "gammat") };
                let gn = props.per_type_pair(gn_name, n, &model_caller)?;
                let gt = props.per_type_pair(gt_name, n, &model_caller)?;
                let values = pairs
                    .iter()
                    .map(|&p| HookeStiffness {
                        kn: at(&kn, p),
                        kt: at(&kt, p),
                        gamman: at(&gn, p),
                        gammat: at(&gt, p),
                        absolute_damping: spec.absolute_damping,
                        tangential_damping: spec.tangential_damping,
                        limit_force: spec.limit_force(),
                    })
                    .collect();
                NormalLaws::Hooke(make(tj, values))
            }
            NormalKind::EdinburghStiffness => {
                // LIGGGHTS connects all of these even with fixKc on.
                let k1 = props.per_type_pair("LoadingStiffness", n, &model_caller)?;
                let ratio2 = props.per_type_pair("UnloadingStiffness", n, &model_caller)?;
                let ratio_adh = props.per_type_pair("coefficientAdhesionStiffness", n, &model_caller)?;
                let e = restitution("coefficientRestitution")?;
                let dex = props.scalar("overlapExponent", &model_caller)?;
                let f0 = props.per_type_pair("pullOffForce", n, &model_caller)?;
                let cex = props.scalar("adhesionExponent", &model_caller)?;
                let _surface_energy = props.per_type_pair("surfaceEnergy", n, &model_caller)?;
                if !(dex > 0.0) || !(cex > 0.0) {
                    return Err(format!("{model_caller}: overlapExponent and adhesionExponent must be > 0"));
                }
                let values: Vec<EdinburghStiffness> = pairs
                    .iter()
                    .map(|&p| EdinburghStiffness {
                        k1: at(&k1, p),
                        unloading_ratio: at(&ratio2, p),
                        adhesion_ratio: at(&ratio_adh, p),
                        log_restitution: at(&e, p).ln(),
                        pull_off_force: at(&f0, p),
                        tangential_damping: spec.tangential_damping,
                        limit_force: spec.limit_force(),
                    })
                    .collect();
                for v in &values {
                    if !(v.k1 > 0.0) {
                        return Err(format!("{model_caller}: LoadingStiffness must be > 0, got {}", v.k1));
                    }
                    if !(v.unloading_ratio > 1.0) {
                        return Err(format!(
                            "{model_caller}: UnloadingStiffness (the ratio k2/k1) must be > 1, got {}",
                            v.unloading_ratio
                        ));
                    }
                    if !(v.adhesion_ratio >= 0.0) {
                        return Err(format!("{model_caller}: coefficientAdhesionStiffness must be >= 0"));
                    }
                }
                let shape = Shape::of(dex, cex);
                NormalLaws::Edinburgh { params: make(tj, values), shape }
            }
            NormalKind::Eepa => {
                let get = |name: &str| props.per_type_pair(name, n, &model_caller);
                let k1 = get("eepaLoadingStiffness")?;
                let k2 = get("eepaUnloadingStiffness")?;
                let kadh = get("eepaAdhesionStiffness")?;
                let nexp = get("eepaOverlapExponent")?;
                let chi = get("eepaAdhesionExponent")?;
                let f0 = get("eepaPullOffForce")?;
                let ratio = get("eepaTangentialStiffnessRatio")?;
                // The shim registers coefficientRestitution with its own reader: the law checks (0, 1].
                let e = get("coefficientRestitution")?;
                let mut laws = Vec::with_capacity(pairs.len());
                let mut shapes = Vec::new();
                for &p in &pairs {
                    let chi_value = at(&chi, p);
                    let params = PairParams {
                        normal: NormalParams {
                            loading_stiffness: at(&k1, p),
                            unloading_stiffness: at(&k2, p),
                            adhesion_stiffness: at(&kadh, p),
                            overlap_exponent: at(&nexp, p),
                            // The shim's convention: 0 means χ = n.
                            adhesion_exponent: if chi_value == 0.0 { None } else { Some(chi_value) },
                            pull_off_force: at(&f0, p),
                            restitution: at(&e, p),
                        },
                        tangential_stiffness_ratio: at(&ratio, p),
                        friction: 0.0,
                        rolling_friction: 0.0,
                        rolling_viscous_damping: 0.0,
                        tangential: spec.tangential,
                        rolling: spec.rolling,
                        friction_limit: spec.friction_limit(),
                        tangential_damping: spec.tangential_damping,
                    };
                    let law = params.validate().map_err(|err| {
                        format!("{model_caller}: type pair {} {}: {err}", p.0, p.1)
                    })?;
                    shapes.push(law.normal.shape);
                    laws.push(law);
                }
                // One exponent type for the whole table when all pairs agree, else the general one.
                let shape = if shapes.windows(2).all(|w| w[0] == w[1]) {
                    shapes[0]
                } else {
                    Shape::PowerChi { n: f64::NAN, chi: f64::NAN }
                };
                NormalLaws::Eepa { laws: make(tj, laws), shape }
            }
        };

        let friction = if spec.tangential != TangentialModel::Off {
            Some(props.per_type_pair("coefficientFriction", n, &format!("{caller}: tangential model"))?)
        } else {
            None
        };
        let rolling_friction = if spec.rolling != RollingModel::Off {
            Some(props.per_type_pair("coefficientRollingFriction", n, &format!("{caller}: rolling_friction model"))?)
        } else {
            None
        };
        let rolling_damping = if spec.rolling == RollingModel::Epsd {
            let table = props.per_type_pair("coefficientRollingViscousDamping", n, &format!("{caller}: rolling_friction model epsd"))?;
            if let Some(bad) = table.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                return Err(format!("{caller}: coefficientRollingViscousDamping must be a finite number >= 0, got {bad}"));
            }
            Some(table)
        } else {
            None
        };
        let cohesion_density = if spec.cohesion != CohesionKind::Off {
            Some(props.per_type_pair("cohesionEnergyDensity", n, &format!("{caller}: cohesion model"))?)
        } else {
            None
        };
        let sub_values: Vec<SubModels> = pairs
            .iter()
            .map(|&p| SubModels {
                tangential: spec.tangential,
                rolling: spec.rolling,
                cohesion: match (spec.cohesion, &cohesion_density) {
                    (CohesionKind::Sjkr, Some(k)) => Cohesion::Sjkr { energy_density: at(k, p) },
                    (CohesionKind::Sjkr2, Some(k)) => Cohesion::Sjkr2 { energy_density: at(k, p) },
                    _ => Cohesion::Off,
                },
                friction: friction.as_ref().map_or(0.0, |t| at(t, p)),
                rolling_friction: rolling_friction.as_ref().map_or(0.0, |t| at(t, p)),
                rolling_viscous_damping: rolling_damping.as_ref().map_or(0.0, |t| at(t, p)),
            })
            .collect();
        let sub = make(tj, sub_values);
        let layout = Layout::new(spec.normal.history(), spec.tangential, spec.rolling);
        let (history_len, normal_history_len) = (layout.len(), layout.normal_len());
        Ok(ResolvedGran { spec: spec.clone(), normal, sub, layout, history_len, normal_history_len })
    }
}

/// Whether an EEPA table's exponents differ between type pairs (marked with NaN exponents).
pub fn is_mixed_shape(shape: Shape) -> bool {
    matches!(shape, Shape::PowerChi { n, .. } if n.is_nan())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn model_words_are_consumed_in_liggghts_order() {
        let args = words("model edinburgh/stiffness tangential history rolling_friction cdt fixKc on limitForce off");
        let (mut spec, used) = GranSpec::parse_models(&args).unwrap();
        assert_eq!(used, 6);
        spec.parse_settings(&args[used..]).unwrap();
        assert_eq!((spec.tangential, spec.rolling, spec.fix_kc, spec.limit_force()), (TangentialModel::History, RollingModel::Cdt, true, false));
    }

    #[test]
    fn cohesion_and_hooke_settings_are_read() {
        let args = words("model hooke tangential history cohesion sjkr2 rolling_friction cdt ktToKnUser on tangential_reduce off viscous off");
        let (mut spec, used) = GranSpec::parse_models(&args).unwrap();
        assert_eq!(used, 8);
        spec.parse_settings(&args[used..]).unwrap();
        assert_eq!((spec.normal, spec.cohesion, spec.rolling, spec.kt_to_kn), (NormalKind::Hooke, CohesionKind::Sjkr2, RollingModel::Cdt, true));
        let (spec, _) = GranSpec::parse_models(&words("model hooke/hysteresis cohesion sjkr")).unwrap();
        assert_eq!((spec.normal, spec.cohesion), (NormalKind::HookeHysteresis, CohesionKind::Sjkr));
        assert_eq!(spec.normal.history().len(), 1);
        assert!(GranSpec::parse_models(&words("model hertz cohesion tangential history")).unwrap_err().contains("'tangential'"));
    }

    #[test]
    fn edinburgh_limit_force_defaults_on() {
        let args = words("model edinburgh/stiffness fixKc on");
        let (mut spec, used) = GranSpec::parse_models(&args).unwrap();
        spec.parse_settings(&args[used..]).unwrap();
        assert!(spec.limit_force());
    }

    #[test]
    fn unknown_models_and_settings_are_named() {
        let e = GranSpec::parse_models(&words("model luding")).unwrap_err();
        assert!(e.contains("'luding'"), "{e}");
        let args = words("model hertz tangential history bogus on");
        let (mut spec, used) = GranSpec::parse_models(&args).unwrap();
        let e = spec.parse_settings(&args[used..]).unwrap_err();
        assert!(e.contains("'bogus'"), "{e}");
        let e = GranSpec::parse_models(&words("model hertz rolling_friction cdt tangential history")).unwrap_err();
        assert!(e.contains("out of order"), "{e}");
    }

    #[test]
    fn fixkc_off_is_refused() {
        let args = words("model edinburgh/stiffness tangential history");
        let (mut spec, used) = GranSpec::parse_models(&args).unwrap();
        assert!(spec.parse_settings(&args[used..]).unwrap_err().contains("fixKc on"));
    }

    #[test]
    fn history_flags_follow_the_models_declarations() {
        let layout = |text: &str| {
            let (spec, _) = GranSpec::parse_models(&words(text)).unwrap();
            Layout::new(spec.normal.history(), spec.tangential, spec.rolling)
        };
        let flips = |l: Layout| l.iter().map(|v| v.flips_on_swap).collect::<Vec<_>>();
        // LIGGGHTS registers edinburgh's deltaMax with newton flag 1, the shim eepa's with 0.
        assert_eq!(flips(layout("model edinburgh/stiffness tangential history")), [true; 4]);
        assert_eq!(flips(layout("model eepa tangential history rolling_friction epsd2")), [false, true, true, true, true, true, true]);
        assert_eq!(layout("model hertz tangential no_history rolling_friction cdt").len(), 0);
    }
}
