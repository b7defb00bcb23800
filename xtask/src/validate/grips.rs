//! `grips`: the paper's grips (beads touching the lower cone held, touching the upper cone
//! driven), which put held and driven beads side by side at the neck wall, against grips kept
//! clear of the neck (`HourglassSpec::grip_clearance`): sigma_M and where the bonds break.

use super::Context;
use super::hourglass::{
    POUR_SEEDS, PULL_HEADER, QUASI_STATIC, bookkeeping_test, describe, packing, pull_row, pull_scene, shared_pull,
    sigma,
};
use super::math::{histogram, mean_sd};
use super::result::{Findings, Table, Test};
use crate::Result;
use grainbond_io::{Chart, Series, SeriesStyle};
use grainbond_scene::HourglassSpec;
use serde_json::json;

/// Width of the height bins of the broken bonds, in mean diameters.
const BIN_DIAMETERS: f64 = 0.5;
/// Bins on each side of the neck plane.
const BINS_EACH_SIDE: usize = 8;

pub fn run(ctx: &Context) -> Result<Findings> {
    let seeds = POUR_SEEDS;
    let base = HourglassSpec { pull_velocity: QUASI_STATIC, ..HourglassSpec::default() };
    let d = base.diameters.mean();
    let neck = base.cone_height;
    let width = BIN_DIAMETERS * d;
    let lo = -(BINS_EACH_SIDE as f64) * width;
    let choices = [
        ("paper's grips (touching the cones)", 0.0),
        ("grips clear of the neck (centres farther than one mean diameter from the neck plane)", d),
    ];
    let mut tests = Vec::new();
    let mut runs = Table::new(
        format!("Every pull at {QUASI_STATIC:e} m/s"),
        &[
            &["grips"][..],
            &PULL_HEADER[..],
            &["broken between a held and a driven bead", "broken within 1 d of the neck"],
        ]
        .concat(),
    );
    let mut counts = vec![vec![0usize; 2 * BINS_EACH_SIDE]; choices.len()];
    let mut outside = vec![0usize; choices.len()];
    let mut sigmas = vec![Vec::new(); choices.len()];
    let mut shares = vec![(0usize, 0usize, 0usize); choices.len()];
    let mut data = Vec::new();
    let mut all = Vec::new();
    for &seed in &seeds {
        let spec = HourglassSpec { seed, ..base.clone() };
        let packing = packing(ctx, &spec)?;
        for (k, (name, clearance)) in choices.iter().enumerate() {
            let spec = HourglassSpec { grip_clearance: *clearance, ..spec.clone() };
            let label = format!("seed{seed}-v{QUASI_STATIC:e}-clearance{:.0}um", clearance * 1e6);
            let p = shared_pull(ctx, &label, &pull_scene(&spec, &packing)?)?;
            let heights: Vec<f64> = p.broken_z.iter().map(|z| z - neck).collect();
            let (bins, below, above) = histogram(&heights, lo, width, 2 * BINS_EACH_SIDE);
            for (c, b) in counts[k].iter_mut().zip(&bins) {
                *c += b;
            }
            outside[k] += below + above;
            let near = heights.iter().filter(|h| h.abs() <= d).count();
            shares[k].0 += p.broken_between_grips;
            shares[k].1 += near;
            shares[k].2 += heights.len();
            let s = sigma(&p)?;
            sigmas[k].push(s);
            let mut row = vec![format!("{name}, seed {seed}")];
            row.extend(pull_row(label.clone(), &p)?);
            row.push(format!("{} of {}", p.broken_between_grips, heights.len()));
            row.push(format!("{near} of {}", heights.len()));
            runs.row(row);
            data.push(json!({"grips": name, "grip_clearance_m": clearance, "seed": seed, "sigma_m_kpa": s,
                "broken_in_load": heights.len(), "broken_between_grips": p.broken_between_grips,
                "broken_within_one_d": near, "broken_height_rel_neck_m": heights}));
            all.push((label, p));
        }
    }
    tests.extend(bookkeeping_test(&all));
    let means: Vec<f64> = sigmas.iter().map(|s| mean_sd(s).0).collect();
    for (k, (name, _)) in choices.iter().enumerate() {
        let (between, near, total) = shares[k];
        tests.push(Test::info(
            format!("{name}: where the bonds break"),
            "broken bonds of the load stage, by the height of their contact point",
            "-",
            format!(
                "{between} of {total} joined a held and a driven bead; {near} of {total} within one mean diameter of \
                 the neck plane; sigma_M {:.2} kPa",
                means[k]
            ),
        ));
    }
    tests.push(Test::compare(
        "sigma_M with grips clear of the neck",
        format!("the paper's grips, same packing(s), {QUASI_STATIC:e} m/s"),
        means[0],
        means[1],
        "kPa",
    ));
    let mut table = Table::new(
        format!(
            "Broken bonds of the load stage by the height of their contact point above the neck plane (bins of {} \
             mm, summed over seeds {seeds:?})",
            width * 1e3
        ),
        &["height above the neck (mm)", "paper's grips", "grips clear of the neck"],
    );
    let mut chart = Chart::new(
        "Hourglass: where bonds break, by grip choice",
        "height of the broken bond above the neck plane (mm)",
        "broken bonds per bin",
    );
    for (k, (name, _)) in choices.iter().enumerate() {
        let points = counts[k].iter().enumerate().map(|(b, n)| ((lo + (b as f64 + 0.5) * width) * 1e3, *n as f64));
        chart.series.push(Series::new(*name, points.collect(), SeriesStyle::LineAndPoints));
    }
    for (b, (paper, clear)) in counts[0].iter().zip(&counts[1]).enumerate() {
        let from = lo + b as f64 * width;
        table.row(vec![
            format!("{:+.0} to {:+.0}", from * 1e3, (from + width) * 1e3),
            format!("{paper}"),
            format!("{clear}"),
        ]);
    }
    table.row(vec!["farther".into(), format!("{}", outside[0]), format!("{}", outside[1])]);
    let figure = ctx.figure(
        &chart,
        "grips_broken_heights",
        "Broken bonds of the load stage by height above the neck plane, paper's grips against grips clear of the neck",
    )?;
    let (between, _, total) = shares[0];
    Ok(Findings {
        title: "Grips at the neck against grips clear of it".into(),
        summary: format!(
            "sigma_M {:.2} kPa with the paper's grips ({between} of {total} broken bonds joined a held and a driven \
             bead), {:.2} kPa with grips clear of the neck",
            means[0], means[1]
        ),
        method: format!(
            "{} Pulled at {QUASI_STATIC:e} m/s (quasi-static, see hourglass-rate), pour seeds {seeds:?}, with the \
             paper's grips (`grip_clearance: 0`: every bead within {} mm of a cone wall; one touching both belongs \
             to the held grip) and with `grip_clearance: {} mm`: beads whose centres lie within one mean diameter \
             of the neck plane belong to neither grip, so no held bead is bonded to a driven one. The built-in \
             scene keeps the paper's grips (docs/decisions.md, \"Hourglass grips\").",
            describe(&base),
            base.grip_tolerance * 1e3,
            d * 1e3
        ),
        tests,
        tables: vec![table, runs],
        figures: vec![figure],
        notes: Vec::new(),
        data: json!({"runs": data, "sigma_m_kpa": {"paper": means[0], "clear": means[1]}}),
    })
}
