//! `criterion`: the hourglass under the three failure criteria of the bond (MODEL.md section 4:
//! the paraboloid, and the linear sum and independent limits kept selectable): sigma_M and the
//! share of bonds broken in each mode, same packing.

use super::Context;
use super::hourglass::{
    PULL_HEADER, bookkeeping_test, describe, packing, pull, pull_row, pull_scene, rate_label, sigma,
};
use super::result::{Findings, Table, Test};
use crate::Result;
use grainbond_bond::Criterion;
use grainbond_io::{Chart, Series, SeriesStyle};
use grainbond_scene::HourglassSpec;
use serde_json::json;

pub fn run(ctx: &Context) -> Result<Findings> {
    let rates: Vec<f64> = if ctx.full { vec![1e-2, 1e-3] } else { vec![1e-2] };
    let base = HourglassSpec::default();
    let packing = packing(ctx, &base)?;
    let mut tests = Vec::new();
    let mut shares = Table::new(
        "Share of the broken bonds by the mode that dominated g (tension / shear / bending / torsion)",
        &["criterion", "v (m/s)", "sigma_M (kPa)", "broken", "tension", "shear", "bending", "torsion"],
    );
    let mut runs = Table::new("Every pull (pour seed 1)", &PULL_HEADER);
    let mut chart = Chart::new(
        "Hourglass traction test under three failure criteria",
        "upper grip travel (um)",
        "pulling force F_z (N)",
    );
    let mut data = Vec::new();
    let mut all = Vec::new();
    for &v in &rates {
        let mut reference = None;
        for criterion in [Criterion::Paraboloid, Criterion::LinearSum, Criterion::Independent] {
            let mut spec = HourglassSpec { pull_velocity: v, ..base.clone() };
            spec.bond.criterion = criterion;
            let label = format!("{criterion:?}-{}", rate_label(v));
            let p = pull(ctx, &label, &pull_scene(&spec, &packing)?)?;
            all.push((label, p.clone()));
            let s = sigma(&p)?;
            let b = &p.broken;
            let share = |n: u64| format!("{:.0} %", 100.0 * n as f64 / b.total().max(1) as f64);
            shares.row(vec![
                format!("{criterion:?}"),
                format!("{v:e}"),
                format!("{s:.2}"),
                format!("{}", b.total()),
                share(b.tension),
                share(b.shear),
                share(b.bending),
                share(b.torsion),
            ]);
            runs.row(pull_row(format!("{criterion:?}, v = {v:e} m/s"), &p)?);
            if v == rates[0] {
                chart.series.push(Series::new(
                    format!("{criterion:?}"),
                    p.curve.iter().map(|(d, f)| (d * 1e6, *f)).collect(),
                    SeriesStyle::Line,
                ));
            }
            match reference {
                None => reference = Some(s),
                Some(paraboloid) => tests.push(Test::compare(
                    format!("sigma_M, {criterion:?} at {v:e} m/s"),
                    "the paraboloid (MODEL.md 4's criterion), same packing and rate",
                    paraboloid,
                    s,
                    "kPa",
                )),
            }
            data.push(json!({"criterion": format!("{criterion:?}"), "v_m_s": v, "sigma_m_kpa": s, "broken": p.broken, "traction": p.traction}));
        }
    }
    tests.extend(bookkeeping_test(&all));
    let figure = ctx.figure(
        &chart,
        "criterion_curves",
        format!("Pulling force against grip travel under the three criteria at {:e} m/s", rates[0]),
    )?;
    Ok(Findings {
        title: "Failure criteria in the hourglass".into(),
        summary: tests
            .iter()
            .filter(|t| t.error.is_some())
            .map(|t| format!("{}: {} (paraboloid {})", t.quantity, t.measured, t.expected))
            .collect::<Vec<_>>()
            .join("; "),
        method: format!(
            "{} The bond's criterion is the paraboloid g = f_n/C_n + (f_s/C_s)^2 + (M_r/C_r)^2 + (M_o/C_o)^2 - 1, \
             the linear sum g = f_n/C_n + f_s/C_s + M_r/C_r + M_o/C_o - 1, or independent limits (any one ratio \
             reaching 1); everything else the same. Rates {rates:?} m/s.",
            describe(&base)
        ),
        tests,
        tables: vec![shares, runs],
        figures: vec![figure],
        notes: Vec::new(),
        data: json!(data),
    })
}
