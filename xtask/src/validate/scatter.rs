//! `strength-scatter`: sigma_M of the hourglass with every bond at the mean strength against
//! bonds drawn from the measured scatter (docs/model.md sections 4 and 7: 421 +- 225 mN), same packing.

use super::Context;
use super::hourglass::{
    PULL_HEADER, bookkeeping_test, describe, packing, pull, pull_row, pull_scene, rate_label, sigma,
};
use super::math::mean_sd;
use super::result::{Findings, Table, Test};
use crate::Result;
use grainbond_bond::{StrengthDistribution, ThresholdSpec};
use grainbond_geom::Slot;
use grainbond_io::{Chart, Series, SeriesStyle};
use grainbond_scene::{HourglassSpec, Scene};
use serde_json::json;

const MEAN: f64 = 0.421;
const SD: f64 = 0.225;
const FLOOR: f64 = 0.01;

pub fn run(ctx: &Context) -> Result<Findings> {
    let (rates, seeds): (Vec<f64>, Vec<u64>) =
        if ctx.full { (vec![1e-2, 1e-3], vec![1, 2, 3]) } else { (vec![1e-2], vec![1]) };
    let base = HourglassSpec::default();
    let packing = packing(ctx, &base)?;
    let thresholds = ThresholdSpec::FromStrength { strength: MEAN, d_mean: base.diameters.mean() };
    let mut tests = Vec::new();
    let mut table = Table::new(
        "Pulls from the same packing (pour seed 1); the drawn strengths are those of the bonds created, in their order",
        &[&["bond strength", "drawn mean (mN)", "drawn sd (mN)"][..], &PULL_HEADER[..]].concat(),
    );
    let mut chart = Chart::new(
        "Hourglass traction test: constant against scattered bond strength",
        "upper grip travel (um)",
        "pulling force F_z (N)",
    );
    let mut data = Vec::new();
    let mut all = Vec::new();
    for &v in &rates {
        let mut spec = HourglassSpec { pull_velocity: v, ..base.clone() };
        spec.bond.thresholds = thresholds;
        spec.bond.strength = StrengthDistribution::Constant;
        let label = format!("constant-{}", rate_label(v));
        let constant = pull(ctx, &label, &pull_scene(&spec, &packing)?)?;
        all.push((label, constant.clone()));
        let s_constant = sigma(&constant)?;
        let mut row = vec![format!("constant {MEAN} N"), format!("{:.0}", MEAN * 1e3), "0".into()];
        row.extend(pull_row(format!("v = {v:e} m/s"), &constant)?);
        table.row(row);
        if v == rates[0] {
            chart.series.push(Series::new(
                format!("constant C, v = {v:e} m/s"),
                constant.curve.iter().map(|(d, f)| (d * 1e6, *f)).collect(),
                SeriesStyle::Line,
            ));
        }
        let mut scattered = Vec::new();
        for &seed in &seeds {
            spec.bond.strength = StrengthDistribution::Normal { mean: MEAN, std_dev: SD, floor: FLOOR };
            spec.bond.strength_seed = seed;
            let label = format!("normal-seed{seed}-{}", rate_label(v));
            let scene = pull_scene(&spec, &packing)?;
            let p = pull(ctx, &label, &scene)?;
            all.push((label, p.clone()));
            let drawn = created_strengths(&scene)?;
            let (m, sd) = mean_sd(&drawn);
            let s = sigma(&p)?;
            let mut row = vec![
                format!("Normal({MEAN}, {SD}) from {FLOOR} N, seed {seed}"),
                format!("{:.0}", m * 1e3),
                format!("{:.0}", sd * 1e3),
            ];
            row.extend(pull_row(format!("v = {v:e} m/s"), &p)?);
            table.row(row);
            if v == rates[0] && seed == seeds[0] {
                chart.series.push(Series::new(
                    format!("scattered C (seed {seed}), v = {v:e} m/s"),
                    p.curve.iter().map(|(d, f)| (d * 1e6, *f)).collect(),
                    SeriesStyle::Line,
                ));
            }
            data.push(json!({"v_m_s": v, "strength_seed": seed, "sigma_m_kpa": s, "drawn_mean_n": m, "drawn_sd_n": sd, "traction": p.traction, "broken": p.broken}));
            scattered.push(s);
        }
        let (mean_scattered, _) = mean_sd(&scattered);
        tests.push(Test::compare(
            format!("sigma_M with scattered strengths at {v:e} m/s (mean over {} draw(s))", seeds.len()),
            format!("every bond at the mean strength {MEAN} N, same packing and rate"),
            s_constant,
            mean_scattered,
            "kPa",
        ));
        data.push(json!({"v_m_s": v, "constant_sigma_m_kpa": s_constant}));
    }
    tests.extend(bookkeeping_test(&all));
    let figure = ctx.figure(
        &chart,
        "strength_scatter_curves",
        "Pulling force against grip travel with constant and with scattered bond strengths",
    )?;
    let first = &tests[0];
    Ok(Findings {
        title: "Bond strength scatter in the hourglass".into(),
        summary: format!(
            "sigma_M {} with scattered strengths against {} with constant ones at {:e} m/s",
            first.measured, first.expected, rates[0]
        ),
        method: format!(
            "{} Here every bond has C = {MEAN} N (the measured mean), or draws its C from the normal law of the \
             single-bond experiment (mean {MEAN} N, sd {SD} N) truncated at {FLOOR} N, each bond's four \
             thresholds scaled by C_b/{MEAN}. Same packing, same pull; rates {rates:?} m/s, strength seeds {seeds:?}.",
            describe(&base)
        ),
        tests,
        tables: vec![table],
        figures: vec![figure],
        notes: vec![
            "The truncation raises the drawn mean above 421 mN (about 438 mN at a 10 mN floor): the nominal mean \
             the thresholds are scaled by stays 421 mN, as the engine documents."
                .into(),
        ],
        data: json!(data),
    })
}

/// The strengths (N) of the bonds the Bond stage that opens `scene` creates.
fn created_strengths(scene: &Scene) -> Result<Vec<f64>> {
    let world = super::dt_sweep::bonded_world(scene)?;
    let bonds = world.bonds.as_ref().ok_or("the scene created no bonds")?;
    let draws = bonds.material.strength.draws(bonds.material.strength_seed)?;
    let store = &bonds.store;
    let ids = |k: usize| {
        let (i, j) = store.pair(k);
        (world.id(Slot(i)), world.id(Slot(j)))
    };
    Ok((0..store.len()).map(ids).filter_map(|(i, j)| draws.strength(i, j)).collect())
}
