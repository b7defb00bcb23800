//! `calibration`: is the quasi-static sigma_M of the hourglass with C = 0.42 N inside the
//! experiments' range, and if not, which bond strength C brings it to 30 kPa: a bracketing
//! search (regula falsi, Illinois variant) over full hourglass runs (bond, grips, relaxation,
//! pull) from the same three settled packings, every threshold scaled with C
//! (`ThresholdSpec::FromStrength`).
//!
//! A bond of strength C breaks after C/k of stretch, and a pull at v loads it in C/(k v): a
//! pull at C is the pull at C0 = 0.42 N seen in units of C/C0 when its rate and its travels
//! (the failure's confirmation window and the travel limit) are scaled by C/C0, so every
//! evaluation runs at the same dimensionless rate (v sqrt(k m)/C, the grip's step per bond
//! stretch v dt k/C) as the quasi-static pull at C0, in the same number of steps. Only gravity
//! does not scale: the weight hanging on the grip stays what it was.

use super::Context;
use super::hourglass::{
    EXPERIMENT_KPA, EXPERIMENT_RANGE_KPA, POUR_SEEDS, PULL_HEADER, QUASI_STATIC, bookkeeping_test, describe, load_end,
    packing, pull_row, pull_scene, shared_pull, sigma, with_load_end,
};
use super::result::{Findings, Table, Test};
use crate::Result;
use grainbond_bond::ThresholdSpec;
use grainbond_scene::{HourglassSpec, LoadEnd};
use serde_json::json;

/// The single-bond measurement (docs/model.md 7): mean and standard deviation (N).
const MEASURED_MEAN: f64 = 0.421;
const MEASURED_SD: f64 = 0.225;
/// Most evaluations of the search.
const MAX_EVALUATIONS: usize = 10;

/// Solves `f(x) = target` for an increasing or decreasing `f`, starting from `x0` with
/// `f(x0) = f0` and a first guess `x1`: steps outward by secants until the target is bracketed,
/// then narrows the bracket by regula falsi (Illinois: the end that stays has its offset halved),
/// until `|f(x)/target - 1| <= tolerance`. Every evaluation `(x, f(x))` is returned in order;
/// the last one is the answer. Errors if `f` fails, if `max` evaluations do not reach the
/// tolerance, or if the secant goes nowhere (a flat or non-positive `f`).
pub fn solve(
    mut f: impl FnMut(f64) -> Result<f64>,
    (x0, f0): (f64, f64),
    x1: f64,
    target: f64,
    tolerance: f64,
    max: usize,
) -> Result<Vec<(f64, f64)>> {
    let done = |y: f64| (y / target - 1.0).abs() <= tolerance;
    let mut evaluations = vec![(x0, f0)];
    if done(f0) {
        return Ok(evaluations);
    }
    let (mut a, mut b) = ((x0, f0), (x1, f(x1)?));
    evaluations.push(b);
    // Outward secant steps until a and b bracket the target.
    while !done(b.1) && (a.1 - target) * (b.1 - target) > 0.0 {
        if evaluations.len() >= max {
            return Err(format!("no bracket of {target} after {max} evaluations: {evaluations:?}").into());
        }
        let x = b.0 + (target - b.1) * (b.0 - a.0) / (b.1 - a.1);
        if !(x.is_finite() && x > 0.0) {
            return Err(format!("the secant leaves the positive axis: {evaluations:?}").into());
        }
        (a, b) = (b, (x, f(x)?));
        evaluations.push(b);
    }
    let mut kept = 0;
    while !done(b.1) {
        if evaluations.len() >= max {
            return Err(format!("not within {tolerance} of {target} after {max} evaluations: {evaluations:?}").into());
        }
        let (fa, fb) = (a.1 - target, b.1 - target);
        let x = b.0 - fb * (b.0 - a.0) / (fb - fa);
        let c = (x, f(x)?);
        evaluations.push(c);
        if (c.1 - target) * fb < 0.0 {
            a = b;
            kept = 0;
        } else {
            kept += 1;
            if kept > 1 {
                // Illinois: the end that stayed twice has its offset halved.
                a.1 = target + 0.5 * (a.1 - target);
            }
        }
        b = c;
    }
    Ok(evaluations)
}

pub fn run(ctx: &Context) -> Result<Findings> {
    let tolerance = if ctx.full { 0.01 } else { 0.03 };
    let base = HourglassSpec { pull_velocity: QUASI_STATIC, ..HourglassSpec::default() };
    let d_mean = base.diameters.mean();
    let ThresholdSpec::FromStrength { strength: c0, .. } = base.bond.thresholds else {
        return Err("HourglassSpec::default() no longer derives its thresholds from one strength".into());
    };
    let seeds = POUR_SEEDS;
    let packings =
        seeds.iter().map(|&seed| packing(ctx, &HourglassSpec { seed, ..base.clone() })).collect::<Result<Vec<_>>>()?;
    let mut runs = Table::new(
        format!("Every pull ({QUASI_STATIC:e} m/s x C/0.42 N)"),
        &[&["C (N)", "pour seed"][..], &PULL_HEADER[..]].concat(),
    );
    let mut all = Vec::new();
    // sigma_M at C, the mean over the pour seeds.
    let mut evaluate = |c: f64| -> Result<f64> {
        let mut sum = 0.0;
        for (seed, packing) in seeds.iter().zip(&packings) {
            let mut spec = HourglassSpec { seed: *seed, ..base.clone() };
            let scene = if c == c0 {
                pull_scene(&spec, packing)?
            } else {
                // The same pull in units of the bond: rate and travels scaled with C (module docs).
                let scale = c / c0;
                spec.bond.thresholds = ThresholdSpec::FromStrength { strength: c, d_mean };
                spec.pull_velocity = QUASI_STATIC * scale;
                let LoadEnd::Failure { drop_fraction, confirm_displacement, confirm_time, max_displacement } =
                    load_end(QUASI_STATIC)
                else {
                    return Err("the pulls no longer end on failure".into());
                };
                let until = LoadEnd::Failure {
                    drop_fraction,
                    confirm_displacement: confirm_displacement * scale,
                    confirm_time,
                    max_displacement: max_displacement * scale,
                };
                with_load_end(pull_scene(&spec, packing)?, until)
            };
            let label = format!("C{:.0}mN-seed{seed}", c * 1e3);
            ctx.progress(format!("C = {c:.4} N, pour seed {seed}, v = {:e} m/s", spec.pull_velocity));
            let p = shared_pull(ctx, &label, &scene)?;
            let mut row = vec![format!("{c:.4}"), format!("{seed}")];
            row.extend(pull_row(label.clone(), &p)?);
            runs.row(row);
            sum += sigma(&p)?;
            all.push((label, p));
        }
        Ok(sum / seeds.len() as f64)
    };
    let s0 = evaluate(c0)?;
    let inside = (EXPERIMENT_RANGE_KPA.0..=EXPERIMENT_RANGE_KPA.1).contains(&s0);
    let mut tests = vec![
        Test::holds(
            format!("quasi-static sigma_M of the Table 1 model (C = {c0} N)"),
            format!(
                "the experiments: about 30 kPa with a large spread, read as {} to {} kPa (docs/model.md 7; the paper's \
                 simulations reached 35 kPa)",
                EXPERIMENT_RANGE_KPA.0, EXPERIMENT_RANGE_KPA.1
            ),
            format!("{} to {} kPa", EXPERIMENT_RANGE_KPA.0, EXPERIMENT_RANGE_KPA.1),
            format!("{s0:.2} kPa, {:.2} of 30 kPa", s0 / EXPERIMENT_KPA),
            inside,
        )
        .against_experiment(),
    ];
    let evaluations = if inside {
        vec![(c0, s0)]
    } else {
        // sigma_M grows about as C: the first guess scales C by the missing factor.
        solve(&mut evaluate, (c0, s0), c0 * EXPERIMENT_KPA / s0, EXPERIMENT_KPA, tolerance, MAX_EVALUATIONS)?
    };
    let (c, s) = *evaluations.last().ok_or("no evaluation")?;
    tests.extend(bookkeeping_test(&all));
    tests.push(Test::info(
        "sigma_M at the calibrated C",
        format!("the search stops within {} % of the experiment's {EXPERIMENT_KPA} kPa", 100.0 * tolerance),
        format!("{EXPERIMENT_KPA} kPa"),
        format!("{s:.2} kPa after {} evaluations", evaluations.len()),
    ));
    let z = (c - MEASURED_MEAN) / MEASURED_SD;
    tests.push(
        Test::within(
            "calibrated bond strength C against the measured single-bond strength",
            format!(
                "single paraffin bond, measured: {MEASURED_MEAN} +/- {MEASURED_SD} N (docs/model.md 7); within 2 sd; the \
                 error is in sd"
            ),
            (MEASURED_MEAN, c),
            "N",
            MEASURED_SD,
            2.0,
        )
        .against_experiment(),
    );
    let mut search = Table::new(
        "The search: each row a full hourglass run",
        &["evaluation", "C (N)", "sigma_M (kPa)", "sigma_M / 30 kPa"],
    );
    for (k, (c, s)) in evaluations.iter().enumerate() {
        search.row(vec![
            format!("{}", k + 1),
            format!("{c:.4}"),
            format!("{s:.2}"),
            format!("{:.3}", s / EXPERIMENT_KPA),
        ]);
    }
    Ok(Findings {
        title: "Calibration of the bond strength against the experiment".into(),
        summary: format!(
            "with C = {c0} N sigma_M = {s0:.2} kPa ({} the experiments' {}-{} kPa); C = {c:.3} N gives {s:.2} kPa, \
             {:.1} times the measured {MEASURED_MEAN} N ({z:+.1} sd)",
            if inside { "inside" } else { "outside" },
            EXPERIMENT_RANGE_KPA.0,
            EXPERIMENT_RANGE_KPA.1,
            c / MEASURED_MEAN,
        ),
        method: format!(
            "{} sigma_M is the mean over pour seeds {seeds:?}, each run with every bond at strength C and its thresholds from it (C_n = C, \
             C_s = C/2, C_r = C_o = 2 d_mean C, docs/model.md 4), stiffness unchanged, pulled at {QUASI_STATIC:e} m/s \
             x C/0.42 N with the failure's confirmation travel (10 um) and travel limit scaled by C/0.42 N as \
             well: a bond breaks after C/k of stretch, so this is the quasi-static pull at 0.42 N (see \
             hourglass-rate) at the same dimensionless rate and in the same number of steps; only the weight \
             hanging on the grip does not scale. The root of sigma_M(C) = {EXPERIMENT_KPA} kPa \
             is found by secant steps until bracketed, then regula falsi (Illinois), to within {} %.",
            describe(&base),
            100.0 * tolerance
        ),
        tests,
        tables: vec![search, runs],
        figures: Vec::new(),
        notes: vec![
            format!(
                "Against the experiment: with the measured mean strength the model gives {:.2} of the experiments' \
                 30 kPa, and the strength that reaches 30 kPa lies {z:+.1} sd from the measured mean, where the \
                 measured bonds themselves scatter within about 2 sd. The bond strength alone does not close the \
                 gap; the candidates (grips, packing and coordination, criterion, scatter, the missing damage law) \
                 are listed with their checks' findings in the report's section \"The model against the experiment\".",
                s0 / EXPERIMENT_KPA
            ),
            "Every force of the model but gravity scales with C when the thresholds do and the stiffness does not: \
             the bonds stretch C/k before breaking, so the peak travel grows with C while the weight hanging on \
             the grip does not. sigma_M is therefore close to, not exactly, proportional to C."
                .into(),
            "The peak force grows in proportion to C; the residual (the mean force after the failure is \
             confirmed) depends on which fragments still hang on the grip at that moment and varies from run to \
             run by about 1 N, some 2 kPa of sigma_M: sigma_M(C) is rough at that level, which bounds how \
             closely C can be calibrated on three packings."
                .into(),
        ],
        data: json!({
            "c_n": c0, "sigma_m_kpa": s0, "inside": inside, "range_kpa": EXPERIMENT_RANGE_KPA,
            "calibrated_c_n": c, "calibrated_sigma_m_kpa": s,
            "evaluations": evaluations.iter().map(|(c, s)| json!({"c_n": c, "sigma_m_kpa": s})).collect::<Vec<_>>(),
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve_finds_the_root_of_a_line_at_once() {
        // sigma = 14 C + 0.1: the secant from (0.42, 5.98) is exact in one step.
        let f = |c: f64| Ok(14.0 * c + 0.1);
        let evaluations = solve(f, (0.42, f(0.42).unwrap()), 0.42 * 30.0 / 5.98, 30.0, 1e-9, 10).unwrap();
        let (c, s) = *evaluations.last().unwrap();
        assert!((c - 29.9 / 14.0).abs() < 1e-9 && (s - 30.0).abs() < 1e-8);
        assert!(evaluations.len() <= 3, "{evaluations:?}");
    }

    #[test]
    fn solve_brackets_and_narrows_a_curved_function() {
        // A saturating response, first guess far short of the root: outward secants, then
        // regula falsi, to the analytic root of 40 (1 - exp(-x)) = 30, x = ln 4.
        let f = |x: f64| Ok(40.0 * (1.0 - (-x).exp()));
        let evaluations = solve(f, (0.1, f(0.1).unwrap()), 0.2, 30.0, 1e-6, 40).unwrap();
        let (x, _) = *evaluations.last().unwrap();
        assert!((x - 4f64.ln()).abs() < 1e-5, "{evaluations:?}");
    }

    #[test]
    fn solve_reports_a_flat_function() {
        let f = |_: f64| Ok(5.0);
        assert!(solve(f, (1.0, 5.0), 2.0, 30.0, 0.01, 10).is_err());
        // Too few evaluations allowed.
        let g = |x: f64| Ok(x.powi(3));
        assert!(solve(g, (1.0, 1.0), 1.1, 30.0, 1e-9, 3).is_err());
    }
}
