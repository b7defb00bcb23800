//! Kernel benchmarks: one frictional contact, one bond, a bond store's pass, and a linked-cell
//! neighbour build.
//!
//! `cargo bench --bench kernels`; the whole-engine throughput is `cargo xtask bench`.

#![expect(missing_docs, reason = "criterion_group! defines an undocumented public function")]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use grainbond_bond::{BondMaterial, BondState, bond_interaction};
use grainbond_contact::{ContactHistory, ContactMaterial, StiffnessReading, frictional_contact};
use grainbond_geom::math::Vector;
use grainbond_geom::{Bodies, sphere_sphere};
use grainbond_neighbor::LinkedCells;
use grainbond_scene::{LatticeSpec, lattice};
use std::hint::black_box;
use std::time::Duration;

/// 4 mm glass beads (docs/model.md section 6).
const RADIUS: f64 = 0.002;
const DT: f64 = 1e-7;

/// Two beads overlapping by 1 um, sliding and spinning against each other, so every spring
/// of the law is exercised.
fn touching_pair() -> (Vector, Vector, [Vector; 4]) {
    let x_i = Vector::new(0.0, 0.0, 2.0 * RADIUS - 1e-6);
    let motion =
        [Vector::new(1e-3, 0.0, -1e-4), Vector::new(0.0, 0.5, 0.2), Vector::zeros(), Vector::new(0.1, 0.0, 0.0)];
    (x_i, Vector::zeros(), motion)
}

fn contact(c: &mut Criterion) {
    let material = ContactMaterial { mu_r: 0.1, mu_o: 0.1, ..ContactMaterial::default() };
    let mass = 2600.0 * 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3);
    let (x_i, x_j, [v_i, w_i, v_j, w_j]) = touching_pair();
    let geometry = sphere_sphere(x_i, RADIUS, x_j, RADIUS).expect("distinct centres");
    let kinematics = geometry.kinematics(v_i, w_i, v_j, w_j);
    let params = material.pair_parameters(RADIUS, Some(RADIUS), 0.5 * mass);
    let mut group = c.benchmark_group("contact");
    group.throughput(Throughput::Elements(1));
    // The history is restored every iteration so each one sees the same spring state.
    group.bench_function("frictional_contact", |b| {
        b.iter(|| {
            let mut history = ContactHistory::default();
            frictional_contact(black_box(&geometry), black_box(&kinematics), &params, &mut history, DT)
        })
    });
    // What the World does per touching pair: geometry, kinematics, parameters and the law.
    group.bench_function("pair_pipeline", |b| {
        b.iter(|| {
            let g = sphere_sphere(black_box(x_i), RADIUS, black_box(x_j), RADIUS).expect("distinct centres");
            let k = g.kinematics(black_box(v_i), w_i, v_j, w_j);
            let p = material.pair_parameters(RADIUS, Some(RADIUS), 0.5 * mass);
            let mut history = ContactHistory::default();
            frictional_contact(&g, &k, &p, &mut history, DT)
        })
    });
    group.finish();
}

fn bond(c: &mut Criterion) {
    let material = BondMaterial::default();
    let (x_i, x_j, [v_i, w_i, v_j, w_j]) = touching_pair();
    let geometry = sphere_sphere(x_i, RADIUS, x_j, RADIUS).expect("distinct centres");
    let kinematics = geometry.kinematics(v_i, w_i, v_j, w_j);
    let params = material.pair_parameters(StiffnessReading::Scaled, RADIUS, RADIUS);
    let created = material.create_bonds([(0, 1, geometry.overlap)]).expect("valid default material").state(0);
    let mut group = c.benchmark_group("bond");
    group.throughput(Throughput::Elements(1));
    // A fresh copy of the state each iteration: the springs would otherwise grow until the
    // bond breaks and the benchmark would time the cheaper broken path.
    group.bench_function("bond_interaction", |b| {
        b.iter(|| {
            let mut state: BondState = created;
            bond_interaction(black_box(&geometry), black_box(&kinematics), &params, &mut state, DT)
        })
    });
    // The store's pass over a chain of bonds, as the World runs it every step (four bonds at a
    // time in the lanes, in parallel blocks). The pair stands still (no spring grows, nothing
    // breaks), so every iteration times the same work.
    let bonds = 4096;
    let position: Vec<Vector> = (0..=bonds).map(|k| Vector::new(k as f64 * (2.0 * RADIUS - 1e-6), 0.0, 0.0)).collect();
    let radius = vec![RADIUS; bonds + 1];
    let still = vec![Vector::zeros(); bonds + 1];
    let spin: Vec<Vector> = (0..=bonds).map(|k| Vector::new(0.0, 0.1 * k as f64, 0.0)).collect();
    let bodies = Bodies {
        position: &position,
        radius: &radius,
        drift_velocity: &still,
        drift_spin: &still,
        velocity: &still,
        spin: &spin,
    };
    let pairs = (0..bonds as u32).map(|k| (k, k + 1, 1e-6));
    let mut store = material.create_bonds(pairs).expect("valid default material");
    let mut out = Vec::new();
    group.throughput(Throughput::Elements(bonds as u64));
    group.bench_function(BenchmarkId::new("store_pass", bonds), |b| {
        b.iter(|| store.interact_all(black_box(&bodies), &material, StiffnessReading::Scaled, DT, &mut out).len())
    });
    group.finish();
}

fn neighbor_build(c: &mut Criterion) {
    let mut group = c.benchmark_group("linked_cells");
    for counts in [(22, 22, 21), (46, 46, 47)] {
        let spec = LatticeSpec {
            origin: Vector::zeros(),
            spacing: 2.0 * RADIUS,
            counts,
            radius: RADIUS,
            material: "glass".into(),
        };
        let (positions, radii): (Vec<Vector>, Vec<f64>) = lattice(&spec).into_iter().unzip();
        let n = positions.len();
        group.throughput(Throughput::Elements(n as u64));
        // The World's Verlet list searches with a skin of a tenth of the diameter.
        let skin = 0.2 * RADIUS;
        let mut cells = LinkedCells::new();
        let mut pairs = Vec::new();
        group.bench_with_input(BenchmarkId::new("find_pairs", n), &positions, |b, positions| {
            b.iter(|| {
                cells.find_pairs(black_box(positions), &radii, skin, &mut pairs);
                pairs.len()
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = kernels;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    targets = contact, bond, neighbor_build
}
criterion_main!(kernels);
