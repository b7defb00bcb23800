//! One velocity Verlet step of a bonded simple-cubic lattice World (neighbour update, bond
//! and contact forces, both kicks), for about 1e3 and 1e4 particles.
//!
//! `cargo bench --bench world_step`; criterion's throughput is then particle-steps per second.

#![expect(missing_docs, reason = "criterion_group! defines an undocumented public function")]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use grainbond::{World, run_scene};
use grainbond_scene::Scene;
use std::time::Duration;

/// Touching 4 mm beads, every nearest-neighbour pair bonded, bottom layer fixed, the Table 1
/// material at dt = 1e-7 s (the lattice of `cargo xtask bench`).
fn bonded_lattice(counts: (u32, u32, u32)) -> World {
    let (nx, ny, nz) = counts;
    let text = format!(
        r#"Scene(
    name: "bonded lattice {nx}x{ny}x{nz}",
    materials: {{ "glass": (density: 2600.0, bond: Some(())) }},
    particles: [Lattice((origin: (0.0, 0.0, 0.0), spacing: 0.004, counts: ({nx}, {ny}, {nz}), radius: 0.002, material: "glass"))],
    time_step: Fixed(1e-7),
    stages: [
        Bond((material: "glass", tolerance: 1e-9)),
        Assign((group: "bottom", select: Region(Box(min: (-1.0, -1.0, -1.0), max: (1.0, 1.0, 0.002))), motion: Some(Fixed))),
    ],
    output: (final_checkpoint: false, plot: false),
)"#
    );
    let scene = Scene::from_ron(&text, "world_step bench").expect("valid lattice scene");
    // The Bond and Assign stages are instantaneous: run_scene only applies them.
    run_scene(&scene, None).expect("the setup stages run").world
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("world_step_bonded");
    for counts in [(10, 10, 10), (22, 22, 21)] {
        let mut world = bonded_lattice(counts);
        let n = world.particles.len();
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::from_parameter(n), |b| b.iter(|| world.step()));
    }
    group.finish();
}

criterion_group! {
    name = world_step;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .sample_size(20);
    targets = step
}
criterion_main!(world_step);
