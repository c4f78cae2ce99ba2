//! Cost of the C ABI call path against the same law called directly in Rust: ns per normal
//! force evaluation, n = 1, a batch of contacts spread over all branches.
//! Run: `cargo bench -p eepa-capi`.

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use eepa_capi::ffi::{eepa_normal_input, eepa_normal_output, eepa_params, eepa_prepared};
use eepa_capi::{eepa_default_params, eepa_normal_force, eepa_prepare};
use eepa_law::{normal_force, with_shape, NormalParams};

const BATCH: usize = 1024;

fn states() -> Vec<(f64, f64)> {
    (0..BATCH)
        .map(|k| {
            let max_overlap = 2e-5 * ((k * 7919) % 1000) as f64 / 1000.0;
            (max_overlap * 1.2 * ((k * 104729) % 997) as f64 / 997.0, max_overlap)
        })
        .collect()
}

fn abi_against_direct(c: &mut Criterion) {
    let mut group = c.benchmark_group("normal_force_n1");
    group.throughput(Throughput::Elements(BATCH as u64));
    let law = NormalParams { restitution: 0.5, ..Default::default() }.validate().unwrap();
    group.bench_function("rust_direct", |b| {
        b.iter_batched_ref(
            states,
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
    let mut params = eepa_params::default();
    let mut prepared = eepa_prepared::default();
    unsafe {
        eepa_default_params(&mut params);
        params.restitution = 0.5;
        assert_eq!(eepa_prepare(&params, &mut prepared), 0);
    }
    group.bench_function("c_abi", |b| {
        b.iter_batched_ref(
            || states().into_iter().map(|(d, m)| (d, [m, 0.0, 0.0, 0.0])).collect::<Vec<_>>(),
            |states| {
                let mut sum = 0.0;
                let mut out = eepa_normal_output::default();
                for (overlap, history) in states.iter_mut() {
                    let input = eepa_normal_input { overlap: *overlap, normal_velocity: -0.01, effective_mass: 1.1e-6 };
                    let status = unsafe { eepa_normal_force(black_box(&prepared), &input, history.as_mut_ptr(), &mut out) };
                    sum += out.force + status as f64;
                }
                black_box(sum)
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

criterion_group!(benches, abi_against_direct);
criterion_main!(benches);
