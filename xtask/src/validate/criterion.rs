//! `criterion`: the hourglass under the three failure criteria of the bond (docs/model.md section 4:
//! the paraboloid, and the linear sum and independent limits kept selectable): sigma_M and the
//! share of bonds broken in each mode, same packing; and one bond under a combined load where
//! tension dominates, whose break load each criterion gives in closed form.
//!
//! The upper bead of a bonded pair is driven at angle theta from the bond's axis, so the bond's
//! ratios grow in proportion, `r_n = cos(theta) x` and `r_s = 2 sin(theta) x` (`k_s = k_n`,
//! `C_s = C_n/2`), with `x = k u/C_n` for the travel `u`. The bond breaks at
//! `x = 1/(r_n' + r_s')` under the linear sum, at `r_n' x + r_s'^2 x^2 = 1` under the paraboloid
//! and at `x = 1/max(r_n', r_s')` under independent limits (primes: the ratios per unit x). Where
//! tension dominates (`r_n' > r_s'`, each ratio below one at the break) the three are ordered:
//! linear sum first, then the paraboloid, then independent limits. Where shear dominates the
//! paraboloid and independent limits change places, so the hourglass's ordering is judged only
//! when tension dominates its broken bonds.

use super::Context;
use super::hourglass::{
    PULL_HEADER, bookkeeping_test, describe, packing, pull, pull_row, pull_scene, rate_label, sigma,
};
use super::result::{Findings, Table, Test};
use super::single_bond::{self, C};
use crate::Result;
use grainbond_bond::Criterion;
use grainbond_geom::math::Vector;
use grainbond_io::{Chart, Series, SeriesStyle};
use grainbond_scene::HourglassSpec;
use serde_json::json;

/// `tan(theta)` of the combined load: tension dominates, `r_n' = 0.97 > r_s' = 0.49`.
const TAN_THETA: f64 = 0.25;
/// Drive speed (m/s) and step (s) of the combined load: the force grows by 2e-5 N a step, 5e-5 of
/// the break load.
const DRIVE: (f64, f64) = (1e-3, 1e-7);

/// The break load `x = k u / C_n` of a bond loaded along ratios `(a, b)` per unit x (normal,
/// shear) under `criterion` (module docs).
fn analytic_break(criterion: Criterion, (a, b): (f64, f64)) -> f64 {
    match criterion {
        Criterion::LinearSum => 1.0 / (a + b),
        Criterion::Paraboloid => (-a + (a * a + 4.0 * b * b).sqrt()) / (2.0 * b * b),
        Criterion::Independent => 1.0 / a.max(b),
    }
}

/// One bond under a combined load, each criterion against its closed form, and their order.
fn combined_load(ctx: &Context, tests: &mut Vec<Test>) -> Result<Table> {
    let cos = 1.0 / (1.0 + TAN_THETA * TAN_THETA).sqrt();
    let ratios = (cos, 2.0 * TAN_THETA * cos);
    let mut table = Table::new(
        format!(
            "One bond (two 4 mm beads, Table 1 bond, C = {C} N), the upper bead driven at {} m/s at atan({TAN_THETA})              from the bond's axis: normal load at the break",
            DRIVE.0
        ),
        &["criterion", "x = k u / C_n, closed form", "f_n at the break, closed form (N)", "measured (N)", "error"],
    );
    let mut breaks = Vec::new();
    for criterion in [Criterion::LinearSum, Criterion::Paraboloid, Criterion::Independent] {
        ctx.progress(format!("one bond under a combined load, {criterion:?}"));
        let direction = Vector::new(TAN_THETA * cos, 0.0, cos);
        let (_, _, broken) = single_bond::driven_pair_with(DRIVE.0 * direction, DRIVE.1, criterion)?;
        let broken = broken.ok_or("the bond under a combined load never broke")?;
        let x = analytic_break(criterion, ratios);
        let expected = ratios.0 * x * C;
        tests.push(Test::relative(
            format!("combined load, tension dominating: normal load at the break, {criterion:?}"),
            "closed form of the criterion for proportional loading (module docs)",
            expected,
            broken.loads.normal,
            "N",
            1e-3,
        ));
        table.row(vec![
            format!("{criterion:?}"),
            format!("{x:.4}"),
            format!("{expected:.5}"),
            format!("{:.5}", broken.loads.normal),
            format!("{:+.3} %", 100.0 * (broken.loads.normal / expected - 1.0)),
        ]);
        breaks.push(broken.loads.normal);
    }
    tests.push(Test::holds(
        "combined load, tension dominating: order of the break loads",
        "r^2 <= r for r <= 1: the linear sum breaks first, independent limits last",
        "LinearSum < Paraboloid < Independent",
        breaks.iter().map(|b| format!("{b:.4} N")).collect::<Vec<_>>().join(" < "),
        breaks.windows(2).all(|w| w[0] < w[1]),
    ));
    Ok(table)
}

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
    let combined = combined_load(ctx, &mut tests)?;
    for &v in &rates {
        let mut reference = None;
        let mut by_criterion = Vec::new();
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
            by_criterion.push((criterion, s, b.tension as f64 / b.total().max(1) as f64));
            match reference {
                None => reference = Some(s),
                Some(paraboloid) => tests.push(Test::compare(
                    format!("sigma_M, {criterion:?} at {v:e} m/s"),
                    "the paraboloid (the criterion of docs/model.md 4), same packing and rate",
                    paraboloid,
                    s,
                    "kPa",
                )),
            }
            data.push(json!({"criterion": format!("{criterion:?}"), "v_m_s": v, "sigma_m_kpa": s, "broken": p.broken, "traction": p.traction}));
        }
        tests.push(sample_order(v, &by_criterion));
    }
    tests.extend(bookkeeping_test(&all));
    let figure = ctx.figure(
        &chart,
        "criterion_curves",
        format!("Pulling force against grip travel under the three criteria at {:e} m/s", rates[0]),
    )?;
    Ok(Findings {
        title: "Failure criteria: one bond under a combined load, and the hourglass".into(),
        summary: tests
            .iter()
            .filter(|t| t.quantity.starts_with("sigma_M,"))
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
        tables: vec![combined, shares, runs],
        figures: vec![figure],
        notes: Vec::new(),
        data: json!(data),
    })
}

/// The order of the hourglass's sigma_M under the criteria (`(criterion, sigma_M, share of the
/// broken bonds in tension)`, paraboloid, linear sum, independent): judged only where tension
/// dominates every criterion's broken bonds (module docs).
fn sample_order(v: f64, by_criterion: &[(Criterion, f64, f64)]) -> Test {
    let of = |c: Criterion| by_criterion.iter().find(|b| b.0 == c).map_or((f64::NAN, 0.0), |b| (b.1, b.2));
    let order = [Criterion::LinearSum, Criterion::Paraboloid, Criterion::Independent].map(of);
    let measured = order
        .iter()
        .map(|(s, tension)| format!("{s:.2} kPa ({:.0} % of its broken bonds in tension)", 100.0 * tension))
        .collect::<Vec<_>>()
        .join(", ");
    let order = order.map(|(s, _)| s);
    let quantity = format!("sigma_M at {v:e} m/s: LinearSum <= Paraboloid <= Independent");
    let reference = "the bond-level order, where tension dominates (more than half of every criterion's broken bonds)";
    if by_criterion.iter().all(|b| b.2 > 0.5) {
        Test::holds(quantity, reference, "ordered", measured, order[0] <= order[1] && order[1] <= order[2])
    } else {
        Test::info(quantity, format!("{reference}: not judged, shear dominates"), "-", measured)
    }
}
