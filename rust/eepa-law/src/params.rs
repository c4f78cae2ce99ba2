//! Parameters of one type pair: what the user gives ([`PairParams`]) and what the kernels use
//! after validation ([`Law`]). Validation happens once, here; the kernels trust a [`Law`].

use std::f64::consts::PI;
use std::fmt;


/// The hysteretic normal law of the paper's Eq. 1 (Eq. 2 for n = 1), with EEPA's constant
/// pull-off force and viscous damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalParams {
    /// k1, virgin loading stiffness, N/m^n.
    pub loading_stiffness: f64,
    /// k2, unloading/reloading stiffness, N/m^n; k2 = k1 is elastic.
    pub unloading_stiffness: f64,
    /// kadh, adhesive-branch stiffness, N/m^χ; 0 is no adhesion.
    pub adhesion_stiffness: f64,
    /// n, exponent of the loading and unloading branches.
    pub overlap_exponent: f64,
    /// χ, exponent of the adhesive branch; `None` means χ = n (the paper).
    pub adhesion_exponent: Option<f64>,
    /// f0, constant force added to the normal force, N (negative pulls the bodies together).
    pub pull_off_force: f64,
    /// e, coefficient of restitution that sets the viscous damping, in (0, 1].
    pub restitution: f64,
}

/// Tangential sub-model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentialModel {
    /// No tangential force.
    Off,
    /// LIGGGHTS `tangential history`: incremental spring with Coulomb's limit.
    History,
    /// LIGGGHTS `tangential no_history`: viscous force with Coulomb's limit.
    NoHistory,
}

/// Rolling-friction sub-model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollingModel {
    /// No rolling resistance.
    Off,
    /// LIGGGHTS `rolling_friction cdt`: μr·kn·δ·R* along the relative spin, torsion removed.
    Cdt,
    /// EDEM's default, used by the paper: μr·|Fn|·R_i along each body's own spin.
    Edem,
    /// LIGGGHTS `rolling_friction epsd2`: elastic–plastic spring kr = kt·R*², limit μr·|Fn|·R*.
    Epsd2,
    /// LIGGGHTS `rolling_friction epsd`: elastic–plastic spring kr = 2.25 kn μr² R*², limit
    /// μr·|Fn|·R*, with a viscous dashpot ηr·2·sqrt(I kr) while the spring holds.
    Epsd,
    /// `rolling_friction edem/implicit`: EDEM's torque treated as a set-valued law per sphere.
    /// A contact adds μr·|Fn|·R_i to each body's bound C (no torque); the spin update then
    /// stops the spin exactly if the step's other torques leave |ω*| ≤ dt/2·C/I, else takes
    /// dt/2·C/I off |ω*| ([`crate::rolling::implicit_spin_kick`]).
    EdemImplicit,
}

impl RollingModel {
    /// Whether the model works through each sphere's rolling bound (the spin update) instead
    /// of a torque per contact.
    pub const fn is_implicit(self) -> bool {
        matches!(self, RollingModel::EdemImplicit)
    }
}

/// Which normal force bounds the tangential force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrictionLimit {
    /// μ |Fn|, as LIGGGHTS' `tangential history` applies it (Fn includes damping).
    Coulomb,
    /// μ |Fn + kadh δ^χ − f0| (Thakur et al. 2014): friction measured from the adhesive limit.
    Eepa,
    /// μ max(Fn, 0): only the repulsive part bounds friction, so a contact that pulls
    /// (Fn < 0) neither slides against friction nor resists rolling.
    Repulsive,
}

/// Everything the particle–particle contact needs for one type pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairParams {
    pub normal: NormalParams,
    /// kT / k1 (the paper: 2/7).
    pub tangential_stiffness_ratio: f64,
    /// Sliding friction coefficient μ.
    pub friction: f64,
    /// Rolling friction coefficient μr.
    pub rolling_friction: f64,
    /// Rolling viscous damping ratio ηr (`coefficientRollingViscousDamping`, `epsd` only).
    pub rolling_viscous_damping: f64,
    pub tangential: TangentialModel,
    pub rolling: RollingModel,
    pub friction_limit: FrictionLimit,
    /// Viscous tangential damping while sticking (LIGGGHTS' `tangential_damping`, default on).
    pub tangential_damping: bool,
}

impl Default for NormalParams {
    /// The paper's Table 1 (no damping, no pull-off force).
    fn default() -> Self {
        NormalParams {
            loading_stiffness: 1.0e3,
            unloading_stiffness: 2.5e4,
            adhesion_stiffness: 6.0e2,
            overlap_exponent: 1.0,
            adhesion_exponent: None,
            pull_off_force: 0.0,
            restitution: 1.0,
        }
    }
}

impl Default for PairParams {
    /// The paper's Table 1: kT = 2/7 k1, μ = 0.7, μr = 0.85 with EDEM's rolling friction.
    fn default() -> Self {
        PairParams {
            normal: NormalParams::default(),
            tangential_stiffness_ratio: 2.0 / 7.0,
            friction: 0.7,
            rolling_friction: 0.85,
            rolling_viscous_damping: 0.0,
            tangential: TangentialModel::History,
            rolling: RollingModel::Edem,
            friction_limit: FrictionLimit::Coulomb,
            tangential_damping: true,
        }
    }
}

/// A parameter of [`PairParams`], as a code: what a failed validation was about, so that a
/// host can name its own input for it (the LIGGGHTS shim names the deck property) without
/// reading the message. The numbers are the C ABI's `eepa_param` codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(i32)]
pub enum Param {
    LoadingStiffness = 1,
    UnloadingStiffness = 2,
    AdhesionStiffness = 3,
    OverlapExponent = 4,
    AdhesionExponent = 5,
    PullOffForce = 6,
    Restitution = 7,
    TangentialStiffnessRatio = 8,
    Friction = 9,
    RollingFriction = 10,
    TangentialModel = 11,
    RollingModel = 12,
    FrictionLimit = 13,
    TangentialDamping = 14,
    RollingViscousDamping = 15,
}

impl Param {
    /// The parameter's name as the Rust and C structs spell it.
    pub fn name(self) -> &'static str {
        match self {
            Param::LoadingStiffness => "loading_stiffness",
            Param::UnloadingStiffness => "unloading_stiffness",
            Param::AdhesionStiffness => "adhesion_stiffness",
            Param::OverlapExponent => "overlap_exponent",
            Param::AdhesionExponent => "adhesion_exponent",
            Param::PullOffForce => "pull_off_force",
            Param::Restitution => "restitution",
            Param::TangentialStiffnessRatio => "tangential_stiffness_ratio",
            Param::Friction => "friction",
            Param::RollingFriction => "rolling_friction",
            Param::TangentialModel => "tangential_model",
            Param::RollingModel => "rolling_model",
            Param::FrictionLimit => "friction_limit",
            Param::TangentialDamping => "tangential_damping",
            Param::RollingViscousDamping => "rolling_viscous_damping",
        }
    }
}

/// A parameter that broke a rule. Its `Display` is one line naming both.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub parameter: Param,
    /// The value given.
    pub value: f64,
    /// The rule, in words ("must be > 0").
    pub rule: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter {} = {:e} is invalid: {}", self.parameter.name(), self.value, self.rule)
    }
}

impl std::error::Error for ParamError {}

fn check(parameter: Param, value: f64, ok: bool, rule: impl Into<String>) -> Result<(), ParamError> {
    if value.is_finite() && ok {
        Ok(())
    } else if !value.is_finite() {
        Err(ParamError { parameter, value, rule: "must be a finite number".into() })
    } else {
        Err(ParamError { parameter, value, rule: rule.into() })
    }
}

/// The exponents, resolved once so the kernel never tests them per contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// n = χ = 1: Eq. 2, no `pow` at all.
    Linear,
    /// χ = n ≠ 1.
    Power { n: f64 },
    /// χ ≠ n.
    PowerChi { n: f64, chi: f64 },
}

impl Shape {
    /// The shape of δ^n and δ^χ: the one place where exponents become a [`Shape`].
    pub fn of(n: f64, chi: f64) -> Shape {
        if n == 1.0 && chi == 1.0 {
            Shape::Linear
        } else if chi == n {
            Shape::Power { n }
        } else {
            Shape::PowerChi { n, chi }
        }
    }

    /// (n, χ) as numbers.
    pub fn exponents(self) -> (f64, f64) {
        match self {
            Shape::Linear => (1.0, 1.0),
            Shape::Power { n } => (n, n),
            Shape::PowerChi { n, chi } => (n, chi),
        }
    }
}

/// Validated normal-law constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalLaw {
    /// k1, N/m^n.
    pub k1: f64,
    /// k2, N/m^n.
    pub k2: f64,
    /// kadh, N/m^χ.
    pub kadh: f64,
    /// f0, N.
    pub f0: f64,
    pub shape: Shape,
    /// 4 / (1 + (π / ln e)²): γ = sqrt(factor · m* · k). Zero for e = 1.
    pub damping_factor: f64,
    /// (k2 + kadh) / (k2 − k1): the adhesive-branch update δmax^n ← factor · δ^n for χ = n
    /// (LIGGGHTS' `fixKc` update for n = 1). Zero when k2 = k1 (the branch is unreachable).
    pub adhesive_update: f64,
}

/// A validated type pair: the only thing the contact kernels accept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Law {
    pub params: PairParams,
    pub normal: NormalLaw,
}

impl NormalParams {
    /// Check every rule and derive the kernel constants.
    pub fn validate(&self) -> Result<NormalLaw, ParamError> {
        let k1 = self.loading_stiffness;
        let k2 = self.unloading_stiffness;
        let kadh = self.adhesion_stiffness;
        let n = self.overlap_exponent;
        check(Param::LoadingStiffness, k1, k1 > 0.0, "must be > 0 (k1)")?;
        check(Param::UnloadingStiffness,
            k2,
            k2 >= k1,
            format!("must be >= loading_stiffness = {k1:e} (k2 >= k1)"),
        )?;
        check(Param::AdhesionStiffness, kadh, kadh >= 0.0, "must be >= 0 (kadh)")?;
        check(Param::OverlapExponent, n, n > 0.0, "must be > 0 (n)")?;
        let chi = match self.adhesion_exponent {
            None => n,
            Some(chi) => {
                check(Param::AdhesionExponent, chi, chi > 0.0, "must be > 0 (chi)")?;
                chi
            }
        };
        check(Param::PullOffForce, self.pull_off_force, true, "")?;
        let e = self.restitution;
        check(Param::Restitution, e, e > 0.0 && e <= 1.0, "must be in (0, 1]")?;

        let shape = Shape::of(n, chi);
        Ok(NormalLaw {
            k1,
            k2,
            kadh,
            f0: self.pull_off_force,
            shape,
            damping_factor: damping_factor(e),
            adhesive_update: if k2 > k1 { (k2 + kadh) / (k2 - k1) } else { 0.0 },
        })
    }
}

/// 4 / (1 + (π / ln e)²), the factor of LIGGGHTS' `edinburgh` and `hooke` damping
/// γ = sqrt(4 m* k / (1 + (π / ln e)²)): a linear spring–dashpot of stiffness k and this γ
/// rebounds with restitution e. Zero for e = 1 (ln e = 0).
pub fn damping_factor(restitution: f64) -> f64 {
    let log_e = restitution.ln();
    if log_e == 0.0 {
        return 0.0;
    }
    let ratio = PI / log_e;
    4.0 / (1.0 + ratio * ratio)
}

impl PairParams {
    /// Check every rule once per type pair and derive the kernel constants.
    pub fn validate(&self) -> Result<Law, ParamError> {
        let normal = self.normal.validate()?;
        let ratio = self.tangential_stiffness_ratio;
        check(Param::TangentialStiffnessRatio, ratio, ratio > 0.0, "must be > 0 (kT / k1)")?;
        check(Param::Friction, self.friction, self.friction >= 0.0, "must be >= 0")?;
        check(Param::RollingFriction, self.rolling_friction, self.rolling_friction >= 0.0, "must be >= 0")?;
        let eta = self.rolling_viscous_damping;
        check(Param::RollingViscousDamping, eta, eta >= 0.0, "must be >= 0")?;
        Ok(Law { params: *self, normal })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_defaults_validate_to_the_linear_shape() {
        let law = PairParams::default().validate().unwrap();
        assert_eq!(law.normal.shape, Shape::Linear);
        assert_eq!(law.normal.damping_factor, 0.0);
        assert!((law.normal.adhesive_update - 25600.0 / 24000.0).abs() < 1e-15);
    }

    #[test]
    fn each_rule_names_its_parameter() {
        let base = NormalParams::default();
        let cases: [(NormalParams, &str); 8] = [
            (NormalParams { loading_stiffness: 0.0, ..base }, "loading_stiffness"),
            (NormalParams { unloading_stiffness: 999.0, ..base }, "unloading_stiffness"),
            (NormalParams { adhesion_stiffness: -1.0, ..base }, "adhesion_stiffness"),
            (NormalParams { overlap_exponent: 0.0, ..base }, "overlap_exponent"),
            (NormalParams { adhesion_exponent: Some(-1.0), ..base }, "adhesion_exponent"),
            (NormalParams { restitution: 0.0, ..base }, "restitution"),
            (NormalParams { restitution: 1.5, ..base }, "restitution"),
            (NormalParams { pull_off_force: f64::NAN, ..base }, "pull_off_force"),
        ];
        for (params, name) in cases {
            let err = params.validate().unwrap_err();
            assert_eq!(err.parameter.name(), name, "{err}");
            assert!(err.to_string().contains(name));
        }
        let err = NormalParams { unloading_stiffness: 999.0, ..base }.validate().unwrap_err();
        assert!(err.to_string().contains("k2 >= k1"), "{err}");
    }

    #[test]
    fn non_finite_values_are_rejected_as_such() {
        let err = NormalParams { loading_stiffness: f64::INFINITY, ..Default::default() }
            .validate()
            .unwrap_err();
        assert!(err.rule.contains("finite"));
    }

    #[test]
    fn damping_factor_restitutes_a_linear_oscillator() {
        // ζ = ln(1/e) / sqrt(π² + ln² e), and γ = 2 ζ sqrt(m k) ⇔ γ² = 4 m k ζ².
        for e in [0.1, 0.5, 0.9] {
            let ln_e: f64 = f64::ln(e);
            let zeta2 = ln_e * ln_e / (PI * PI + ln_e * ln_e);
            assert!((damping_factor(e) - 4.0 * zeta2).abs() < 1e-15);
        }
    }

    #[test]
    fn history_layout_follows_the_sub_models() {
        let mut p = PairParams::default();
        assert_eq!(p.validate().unwrap().layout().len(), 4);
        p.rolling = RollingModel::Epsd2;
        let layout = p.validate().unwrap().layout();
        assert_eq!(layout.len(), 7);
        assert_eq!((layout.shear(), layout.rolling_spring()), (Some(1), Some(4)));
        // δmax keeps its sign seen from the other body; the shear and the spring torque flip.
        let flips: Vec<bool> = layout.iter().map(|v| v.flips_on_swap).collect();
        assert_eq!(flips, [false, true, true, true, true, true, true]);
        assert_eq!(layout.get(4).map(|v| v.name()), Some("rolling_torque_x [N m]"));
        assert_eq!(layout.get(7), None);
        p.tangential = TangentialModel::Off;
        let layout = p.validate().unwrap().layout();
        assert_eq!(layout.len(), 4);
        assert_eq!((layout.shear(), layout.rolling_spring()), (None, Some(1)));
        p.rolling = RollingModel::Cdt;
        let layout = p.validate().unwrap().layout();
        assert_eq!(layout.len(), 1);
        assert_eq!(layout.get(0).map(|v| v.name()), Some("max_overlap [m]"));
    }

    #[test]
    fn shapes_of_the_exponents() {
        assert_eq!(Shape::of(1.0, 1.0), Shape::Linear);
        assert_eq!(Shape::of(1.5, 1.5), Shape::Power { n: 1.5 });
        assert_eq!(Shape::of(1.0, 1.2), Shape::PowerChi { n: 1.0, chi: 1.2 });
        assert_eq!(Shape::of(1.5, 1.2).exponents(), (1.5, 1.2));
    }
}
