//! LIGGGHTS' random numbers (random_park.cpp): the Park–Miller minimal standard generator,
//! seeded as LIGGGHTS seeds it (random.cpp: the seed must be a prime above 10000). The state
//! is one integer, so restart files carry it exactly.

const IA: i32 = 16807;
const IM: i32 = 2147483647;
const AM: f64 = 1.0 / IM as f64;
const IQ: i32 = 127773;
const IR: i32 = 2836;

/// A Park–Miller generator (LIGGGHTS' RanPark).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RanPark {
    /// Current state, 1 ≤ seed < 2³¹ − 1.
    pub seed: i32,
    /// The second value of the last Box–Muller pair, handed out by the next `gaussian`.
    pub saved: Option<f64>,
}

impl RanPark {
    /// A generator from a seed that [`check_seed`] accepted (any seed > 0 works).
    pub fn new(seed: i32) -> RanPark {
        RanPark { seed: seed.max(1), saved: None }
    }

    /// Standard normal (RanPark::gaussian: polar Box–Muller, two values per pair).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(v) = self.saved.take() {
            return v;
        }
        loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                let fac = (-2.0 * rsq.ln() / rsq).sqrt();
                self.saved = Some(v1 * fac);
                return v2 * fac;
            }
        }
    }

    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        let k = self.seed / IQ;
        self.seed = IA.wrapping_mul(self.seed - k * IQ).wrapping_sub(IR.wrapping_mul(k));
        if self.seed < 0 {
            self.seed += IM;
        }
        AM * self.seed as f64
    }
}

/// Parse a seed as LIGGGHTS does: an integer that fits an `int`, above 10000 and prime.
pub fn check_seed(text: &str, what: &str) -> Result<i32, String> {
    let seed: i64 = text.parse().map_err(|_| format!("{what}: expected an integer seed, got '{text}'"))?;
    if seed > i32::MAX as i64 {
        return Err(format!("{what}: seed {seed} is larger than INT_MAX ({})", i32::MAX));
    }
    if seed <= 10000 || !is_prime(seed as u64) {
        return Err(format!(
            "{what}: the random seed must be a prime number > 10000 (LIGGGHTS' rule), got {seed}; e.g. 15485863, 32452843, 49979687, 86028157"
        ));
    }
    Ok(seed as i32)
}

fn is_prime(n: u64) -> bool {
    if n < 2 {
        return false;
    }
    let mut d = 2;
    while d * d <= n {
        if n % d == 0 {
            return false;
        }
        d += 1;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn park_miller_minimal_standard_sequence() {
        // Park & Miller (1988): from seed 1 the 10000th value is 1043618065.
        let mut r = RanPark::new(1);
        for _ in 0..10000 {
            r.uniform();
        }
        assert_eq!(r.seed, 1043618065);
    }

    #[test]
    fn seeds_must_be_large_primes() {
        assert_eq!(check_seed("15485863", "fix x").unwrap(), 15485863);
        assert!(check_seed("12345", "fix x").unwrap_err().contains("prime"));
        assert!(check_seed("7", "fix x").is_err());
        assert!(check_seed("abc", "fix x").is_err());
    }
}
