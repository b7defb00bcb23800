//! `calibration`: is the quasi-static sigma_M of the hourglass with C = 0.42 N inside the
//! experiments' range, and if not, which bond strength C brings it to 30 kPa: the library's
//! bracketing search (`grainbond::calibrate::solve`: secants, then regula falsi, Illinois
//! variant) over full hourglass runs (bond, grips, relaxation, pull) from the same three settled
//! packings, each pull at C the quasi-static pull at C0 = 0.42 N with its thresholds, rate and
//! travels scaled by `grainbond::calibrate::at_strength` (whose module docs give the scaling
//! argument: every evaluation at the same dimensionless rate, in the same number of steps).

use super::Context;
use super::hourglass::{
    EXPERIMENT_KPA, EXPERIMENT_RANGE_KPA, POUR_SEEDS, PULL_HEADER, QUASI_STATIC, bookkeeping_test, describe, packing,
    pull_row, pull_scene, shared_pull, sigma,
};
use super::result::{Findings, Table, Test};
use crate::Result;
use grainbond::calibrate::{at_strength, scene_strength, solve};
use grainbond_scene::HourglassSpec;
use serde_json::json;

/// The single-bond measurement (docs/model.md 7): mean and standard deviation (N).
const MEASURED_MEAN: f64 = 0.421;
const MEASURED_SD: f64 = 0.225;
/// Most evaluations of the search.
const MAX_EVALUATIONS: usize = 10;

pub fn run(ctx: &Context) -> Result<Findings> {
    let tolerance = if ctx.full { 0.01 } else { 0.03 };
    let base = HourglassSpec { pull_velocity: QUASI_STATIC, ..HourglassSpec::default() };
    let seeds = POUR_SEEDS;
    // The quasi-static pull of each packing at the scene's own strength C0.
    let pulls = seeds
        .iter()
        .map(|&seed| {
            let spec = HourglassSpec { seed, ..base.clone() };
            pull_scene(&spec, &*packing(ctx, &spec)?)
        })
        .collect::<Result<Vec<_>>>()?;
    let c0 = scene_strength(&pulls[0])?;
    let mut runs = Table::new(
        format!("Every pull ({QUASI_STATIC:e} m/s x C/0.42 N)"),
        &[&["C (N)", "pour seed"][..], &PULL_HEADER[..]].concat(),
    );
    let mut all = Vec::new();
    // sigma_M at C, the mean over the pour seeds.
    let mut evaluate = |c: f64| -> Result<f64> {
        let mut sum = 0.0;
        for (seed, pull) in seeds.iter().zip(&pulls) {
            let scene = at_strength(pull, c)?;
            let label = format!("C{:.0}mN-seed{seed}", c * 1e3);
            ctx.progress(format!("C = {c:.4} N, pour seed {seed}, v = {:e} m/s", QUASI_STATIC * c / c0));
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
        solve(&mut evaluate, (c0, s0), c0 * EXPERIMENT_KPA / s0, EXPERIMENT_KPA, tolerance, MAX_EVALUATIONS)
            .map_err(|e| e.to_string())?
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
