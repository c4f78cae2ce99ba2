//! ns per contact evaluation of the law's kernels: normal force alone and the whole contact
//! (normal + tangential history + EDEM rolling), for n = 1 and n = 1.5.
//!
//! Each iteration evaluates a batch of contacts spread over all branches (virgin, unloading,
//! adhesive), so branch prediction sees a realistic mix. Run: `cargo bench -p eepa-law`.

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use eepa_law::{contact, normal_force, pair_kinematics, with_shape, Bodies, EepaNormal, NormalModel, NormalParams, PairParams};

const BATCH: usize = 1024;

/// Overlaps and histories that put the batch on every branch: δmax up to 2e-5 m, δ anywhere
/// from 0 to 1.2 δmax (so some load past the previous maximum).
fn contact_states() -> Vec<(f64, f64)> {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..BATCH)
        .map(|_| {
            let max_overlap = 2e-5 * uniform();
            (max_overlap * 1.2 * uniform(), max_overlap)
        })
        .collect()
}

fn normal_only(c: &mut Criterion) {
    let mut group = c.benchmark_group("normal_force");
    group.throughput(Throughput::Elements(BATCH as u64));
    for n in [1.0, 1.5] {
        let params = NormalParams { overlap_exponent: n, restitution: 0.5, ..Default::default() };
        let law = params.validate().unwrap();
        let states = contact_states();
        group.bench_function(format!("n={n}"), |b| {
            b.iter_batched_ref(
                || states.clone(),
                |states| {
                    with_shape!(law.shape, e => {
                        let mut sum = 0.0;
                        for (overlap, max_overlap) in states.iter_mut() {
                            sum += normal_force(e, &law, *overlap, -0.01, 1.1e-6, max_overlap).force;
                        }
                        black_box(sum)
                    })
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

fn full_contact(c: &mut Criterion) {
    let mut group = c.benchmark_group("full_contact");
    group.throughput(Throughput::Elements(BATCH as u64));
    for n in [1.0, 1.5] {
        let mut params = PairParams::default();
        params.normal.overlap_exponent = n;
        params.normal.restitution = 0.5;
        let law = params.validate().unwrap();
        let radius = 5e-4;
        let mass = 2.278e-6;
        let contacts: Vec<(Bodies, [f64; 4])> = contact_states()
            .into_iter()
            .enumerate()
            .map(|(k, (overlap, max_overlap))| {
                let phi = k as f64 * 0.1;
                let r = 2.0 * radius - overlap.max(1e-9);
                let bodies = Bodies {
                    delta: [r * phi.cos() * 0.6, r * phi.sin() * 0.6, r * 0.8],
                    radius_i: radius,
                    radius_j: radius,
                    velocity_i: [0.01, -0.02, 0.003],
                    velocity_j: [0.0, 0.01, -0.004],
                    omega_i: [3.0, -1.0, 0.5],
                    omega_j: [-2.0, 0.0, 1.0],
                    mass_i: mass,
                    mass_j: mass,
                };
                (bodies, [max_overlap, 1e-7, -2e-7, 0.0])
            })
            .collect();
        group.bench_function(format!("n={n}"), |b| {
            b.iter_batched_ref(
                || contacts.clone(),
                |contacts| {
                    let sub = law.sub_models();
                    with_shape!(law.normal.shape, e => {
                        let model = EepaNormal { law: &law, exponents: e };
                        let constants = model.pair_constants(0.5 * mass, 0.5 * radius);
                        let mut sum = 0.0;
                        for (bodies, history) in contacts.iter_mut() {
                            if let Some(kin) = pair_kinematics(bodies) {
                                let f = contact::pair(&model, &sub, &kin, bodies, &constants, 1e-6, history, true);
                                sum += f.force_i[2] + f.torque_i[0];
                            }
                        }
                        black_box(sum)
                    })
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, normal_only, full_contact);
criterion_main!(benches);
