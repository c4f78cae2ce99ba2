//! Prints the force–overlap cycle of the law for the paper's parameters (Table 1): virgin
//! loading to δmax, unloading onto the adhesive branch, a reload from the adhesive branch past
//! the old maximum, and final separation. Columns: step, overlap [m], force [N], branch.
//!
//! `cargo run --release -p eepa-law --example cycle [DELTA_MAX_M]`

use eepa_law::{hysteresis, with_shape, NormalParams};

fn main() {
    let delta_max: f64 = match std::env::args().nth(1).map(|s| s.parse::<f64>()) {
        None => 2e-5,
        Some(Ok(v)) if v.is_finite() && v > 0.0 => v,
        Some(_) => {
            eprintln!("usage: cycle [DELTA_MAX_M]  (a positive overlap in metres, e.g. 2e-5)");
            std::process::exit(2);
        }
    };
    let law = NormalParams::default().validate().expect("the paper's parameters are valid");
    println!("# eepa normal law, paper Table 1: k1 = 1e3 N/m, k2 = 2.5e4 N/m, kadh = 600 N/m, n = 1");
    println!("# step overlap_m force_N branch");
    let legs = [(0.0, delta_max), (delta_max, 0.4 * delta_max), (0.4 * delta_max, 1.2 * delta_max), (1.2 * delta_max, 0.0)];
    let mut max_overlap = 0.0;
    let mut step = 0;
    for (from, to) in legs {
        for k in 0..100 {
            let overlap = from + (to - from) * k as f64 / 100.0;
            let h = with_shape!(law.shape, e => hysteresis(e, &law, overlap, &mut max_overlap));
            println!("{step} {overlap:.6e} {:.6e} {:?}", h.force, h.branch);
            step += 1;
        }
    }
}
