//! Atom-style formulas (`variable NAME atom FORMULA`): the same grammar and arithmetic as an
//! equal-style formula, evaluated for every atom at once. A leaf is either one number (a
//! literal, a thermo keyword, an equal-style variable, a global compute or fix value) or a
//! column with one value per atom (a bare atom vector such as `x` or `r`, a per-atom compute,
//! another atom-style variable). Each operation is done per atom in the order LIGGGHTS'
//! `Variable::eval_tree` does it, so every atom gets the bits of a one-atom evaluation.

use crate::expr::{
    binary, fail, finite_or_inf, parse_as, EvalFailure, Evaluator, Expr, ExprError, Failure,
    FormulaKind, MAX_VARIABLE_NESTING,
};
use crate::variables::Value;

/// An intermediate value: one number for every atom, or one per atom.
enum Column {
    Scalar(f64),
    Atoms(Vec<f64>),
}

type ColumnResult = Result<Column, EvalFailure>;

impl Evaluator<'_> {
    /// The per-atom values of atom-style variable `name` with formula `formula`, one per atom
    /// in the engine's order.
    pub(crate) fn atom_variable(&mut self, name: &str, formula: &str) -> Result<Vec<f64>, ExprError> {
        let n = self
            .context
            .atom_count()
            .map_err(|message| ExprError {
                message,
                formula: formula.to_string(),
                column: None,
                kind: FormulaKind::Equal,
                via: vec![name.to_string()],
            })?;
        Ok(match self.atom_reference(name, formula)? {
            Column::Scalar(value) => vec![value; n],
            Column::Atoms(values) => values,
        })
    }

    /// Evaluates atom-style variable `name`, guarding against cycles as equal-style ones are.
    fn atom_reference(&mut self, name: &str, formula: &str) -> Result<Column, ExprError> {
        if self.in_progress.iter().any(|active| active == name) || self.in_progress.len() >= MAX_VARIABLE_NESTING {
            let mut chain = self.in_progress.clone();
            chain.push(name.to_string());
            return Err(ExprError {
                message: format!("Variable has circular dependency (v_{})", chain.join(" -> v_")),
                formula: formula.to_string(),
                column: None,
                kind: FormulaKind::Equal,
                via: Vec::new(),
            });
        }
        self.in_progress.push(name.to_string());
        let result = parse_as(formula, true).and_then(|expr| {
            self.column(&expr).map_err(|failure| match failure {
                EvalFailure::Here(Failure { message, column }) => ExprError {
                    message,
                    formula: formula.to_string(),
                    column,
                    kind: FormulaKind::Equal,
                    via: Vec::new(),
                },
                EvalFailure::Nested(error) => error,
            })
        });
        self.in_progress.pop();
        result.map_err(|mut error| {
            error.via.insert(0, name.to_string());
            error
        })
    }

    fn column(&mut self, expr: &Expr) -> ColumnResult {
        let per_atom = |answer: Result<Vec<f64>, String>, column: usize| -> ColumnResult {
            let values = answer.map_err(|message| fail(column, message))?;
            for &v in &values {
                finite_or_inf(v, column)?;
            }
            Ok(Column::Atoms(values))
        };
        match expr {
            Expr::Neg(operand) => self.map(operand, |x| Ok(-x)),
            Expr::Not(operand) => self.map(operand, |x| Ok(if x == 0.0 { 1.0 } else { 0.0 })),
            Expr::Binary { op, left, right, column } => {
                let (left, right) = (self.column(left)?, self.column(right)?);
                let one = |a: f64, b: f64| binary(*op, a, b).map_err(|m| fail(*column, m)).and_then(|v| finite_or_inf(v, *column));
                Ok(match (left, right) {
                    (Column::Scalar(a), Column::Scalar(b)) => Column::Scalar(one(a, b)?),
                    (Column::Atoms(a), Column::Scalar(b)) => Column::Atoms(a.into_iter().map(|a| one(a, b)).collect::<Result<_, _>>()?),
                    (Column::Scalar(a), Column::Atoms(b)) => Column::Atoms(b.into_iter().map(|b| one(a, b)).collect::<Result<_, _>>()?),
                    (Column::Atoms(a), Column::Atoms(b)) => Column::Atoms(a.into_iter().zip(b).map(|(a, b)| one(a, b)).collect::<Result<_, _>>()?),
                })
            }
            Expr::AtomVector { name, column } => per_atom(self.context.atom_vector(name), *column),
            Expr::Compute { id, indices, column } => match self.context.compute_atom(id, indices) {
                Ok(Some(values)) => per_atom(Ok(values), *column),
                Ok(None) => Ok(Column::Scalar(self.eval(expr)?)),
                Err(message) => Err(fail(*column, message)),
            },
            Expr::Variable { name, .. } => match self.variables.value(name) {
                Some(Value::Atom { formula }) => {
                    let formula = formula.clone();
                    self.atom_reference(name, &formula).map_err(EvalFailure::Nested)
                }
                _ => Ok(Column::Scalar(self.eval(expr)?)),
            },
            Expr::Math { function, args, column } => {
                let mut values = Vec::with_capacity(args.len());
                for arg in args {
                    values.push(self.column(arg)?);
                }
                let n = values.iter().find_map(|v| match v {
                    Column::Atoms(a) => Some(a.len()),
                    Column::Scalar(_) => None,
                });
                let at = |k: usize, i: usize| match values.get(k) {
                    Some(Column::Scalar(x)) => *x,
                    Some(Column::Atoms(a)) => a[i],
                    None => 0.0,
                };
                let one = |i: usize| -> Result<f64, EvalFailure> {
                    let value = self.math(*function, [at(0, i), at(1, i), at(2, i)], *column)?;
                    finite_or_inf(value, *column)
                };
                Ok(match n {
                    None => Column::Scalar(one(0)?),
                    Some(n) => Column::Atoms((0..n).map(one).collect::<Result<_, _>>()?),
                })
            }
            // Numbers, thermo keywords, fix values, one atom's value, group functions.
            _ => Ok(Column::Scalar(self.eval(expr)?)),
        }
    }

    fn map(&mut self, operand: &Expr, f: impl Fn(f64) -> Result<f64, EvalFailure>) -> ColumnResult {
        Ok(match self.column(operand)? {
            Column::Scalar(x) => Column::Scalar(f(x)?),
            Column::Atoms(a) => Column::Atoms(a.into_iter().map(f).collect::<Result<_, _>>()?),
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::context::EvalContext;
    use crate::variables::Variables;

    /// Three atoms with radii 1, 2, 4 mm; `c_rad` is their radius, `c_ke` a global scalar.
    struct ThreeAtoms;

    impl EvalContext for ThreeAtoms {
        fn thermo_keyword(&self, name: &str) -> Result<f64, String> {
            match name {
                "step" => Ok(40.0),
                _ => Err(format!("unknown thermo keyword '{name}'")),
            }
        }
        fn compute_value(&self, id: &str, _indices: &[usize]) -> Result<f64, String> {
            match id {
                "ke" => Ok(0.5),
                _ => Err(format!("compute '{id}' does not exist")),
            }
        }
        fn fix_value(&self, id: &str, _indices: &[usize]) -> Result<f64, String> {
            Err(format!("fix '{id}' does not exist"))
        }
        fn group_function(&self, name: &str, _args: &[String]) -> Result<f64, String> {
            Err(format!("no group function {name}"))
        }
        fn atom_count(&self) -> Result<usize, String> {
            Ok(3)
        }
        fn atom_vector(&self, name: &str) -> Result<Vec<f64>, String> {
            match name {
                "r" => Ok(vec![1e-3, 2e-3, 4e-3]),
                "x" => Ok(vec![-1.0, 0.0, 2.0]),
                _ => Err(format!("atom vector '{name}' is not supported")),
            }
        }
        fn compute_atom(&self, id: &str, indices: &[usize]) -> Result<Option<Vec<f64>>, String> {
            match (id, indices) {
                ("rad", []) => Ok(Some(vec![1e-3, 2e-3, 4e-3])),
                _ => Ok(None),
            }
        }
    }

    fn define(lines: &[&str]) -> Variables {
        let mut v = Variables::new();
        for line in lines {
            let args: Vec<String> = line.split_whitespace().map(String::from).collect();
            v.define(&args).unwrap();
        }
        v
    }

    #[test]
    fn an_atom_formula_gives_each_atom_the_bits_of_its_own_arithmetic() {
        // The packing tutorial's growth: the factor is text by the time the variable is made.
        let rate = 1.0002629258_f64;
        let v = define(&[&format!("d atom {rate}*2.*c_rad"), "e equal 2*3", "m atom v_d*v_e+x-step"]);
        let radii = [1e-3, 2e-3, 4e-3];
        let d = v.atom("d", &ThreeAtoms).unwrap();
        assert_eq!(d, radii.map(|r| rate * 2. * r).to_vec());
        let m = v.atom("m", &ThreeAtoms).unwrap();
        let x = [-1.0, 0.0, 2.0];
        assert_eq!(m, (0..3).map(|i| d[i] * 6.0 + x[i] - 40.0).collect::<Vec<_>>());
        // Scalars only: one value for every atom; functions and comparisons per atom.
        let v = define(&["s atom c_ke*2", "f atom sqrt(r)*(x>0)"]);
        assert_eq!(v.atom("s", &ThreeAtoms).unwrap(), vec![1.0; 3]);
        assert_eq!(v.atom("f", &ThreeAtoms).unwrap(), vec![0.0, 0.0, 4e-3_f64.sqrt()]);
    }

    #[test]
    fn atom_variables_are_refused_where_one_number_is_needed() {
        let v = define(&["d atom 2*r", "q equal v_d+1", "bad atom sqrt(x)", "loop1 atom v_loop2", "loop2 atom v_loop1"]);
        let e = v.equal("q", &ThreeAtoms).unwrap_err().to_string();
        assert!(e.contains("Atom-style variable 'd' in equal-style variable formula"), "{e}");
        let e = v.text("d", &ThreeAtoms).unwrap_err().to_string();
        assert!(e.contains("Substitution for illegal variable"), "{e}");
        let e = v.atom("bad", &ThreeAtoms).unwrap_err().to_string();
        assert!(e.contains("Sqrt of negative value") && e.contains("(via v_bad)"), "{e}");
        let e = v.atom("loop1", &ThreeAtoms).unwrap_err().to_string();
        assert!(e.contains("circular dependency"), "{e}");
        assert!(v.atom("q", &ThreeAtoms).unwrap_err().to_string().contains("not atom-style"));
        // A bare atom vector is still an error in an equal-style formula.
        let v = define(&["z equal r*2"]);
        assert!(v.equal("z", &ThreeAtoms).unwrap_err().to_string().contains("Atom vector 'r'"));
    }
}
