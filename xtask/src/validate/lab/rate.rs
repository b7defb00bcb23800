//! The UCS of `data/scenes/ucs.ron` against the platen speed: the sample is poured, compacted,
//! bonded and seated once, and loaded from that state at each speed, the fastest first; the
//! peak must stop depending on the speed as it falls, as sigma_M does in hourglass-rate.

use super::Part;
use super::runner::{cached, lab_output, prepared};
use crate::Result;
use crate::validate::Context;
use crate::validate::result::{Table, Test, quantity};
use grainbond::RunOutcome;
use grainbond_geom::math::Vector;
use grainbond_scene::{Scene, Stage, WallMotion};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::path::Path;

/// The platen speeds (m/s), fastest first; the scene's own is 0.01 m/s.
const SPEEDS: [f64; 4] = [0.04, 0.02, 0.01, 0.005];
/// How far the peak may lie from the slowest speed's where the speed no longer matters.
const RATE_TOLERANCE: f64 = 0.05;
/// Version of the stored record.
const RECORD: u32 = 1;

/// What one compression gave.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Ucs {
    peak_pa: f64,
    strain_at_peak: f64,
    youngs_modulus_pa: Option<f64>,
    failed: bool,
    steps: u64,
}

/// `data/scenes/ucs.ron`.
pub fn ucs_scene() -> Result<Scene> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/scenes/ucs.ron");
    Ok(Scene::from_file(&path)?)
}

/// The index of the stage that sets the loading wall's velocity: the last `WallMotion` with a
/// `Velocity` before the first `Compress`.
fn loading_stage(scene: &Scene) -> Result<usize> {
    let compress = scene.stages.iter().position(|s| matches!(s, Stage::Compress(_))).ok_or("no Compress stage")?;
    (0..compress)
        .rev()
        .find(|&k| matches!(&scene.stages[k], Stage::WallMotion(m) if matches!(m.motion, WallMotion::Velocity(_))))
        .ok_or_else(|| "no WallMotion Velocity before the Compress stage".into())
}

/// `scene` with its loading wall at `speed` towards the sample (along its velocity's direction).
fn at_speed(scene: &Scene, k: usize, speed: f64) -> Result<Scene> {
    let mut scene = scene.clone();
    let Stage::WallMotion(stage) = &mut scene.stages[k] else { return Err("not a WallMotion stage".into()) };
    let WallMotion::Velocity(v) = stage.motion else { return Err("not a Velocity".into()) };
    let direction: Vector = v / v.norm();
    stage.motion = WallMotion::Velocity(direction * speed);
    scene.validate()?;
    Ok(scene)
}

fn derive(outcome: &RunOutcome) -> Result<Ucs> {
    let c = outcome.summary.compression.first().ok_or("no compression result")?;
    Ok(Ucs {
        peak_pa: c.peak_stress_pa,
        strain_at_peak: c.strain_at_peak,
        youngs_modulus_pa: c.youngs_modulus_pa,
        failed: c.failed,
        steps: outcome.summary.steps,
    })
}

/// Runs the UCS at every speed and judges the rate's effect.
pub fn run(ctx: &Context) -> Result<Part> {
    let mut scene = ucs_scene()?;
    scene.output = lab_output();
    let k = loading_stage(&scene)?;
    let mut prep = scene.clone();
    prep.stages.truncate(k);
    let from = prepared(ctx, "ucs-prepared", &prep)?;
    let mut runs = Vec::new();
    for speed in SPEEDS {
        let loaded = at_speed(&scene, k, speed)?;
        runs.push((speed, cached(ctx, &format!("ucs-{speed}"), &loaded, Some(&from), RECORD, derive)?));
    }
    let (slowest_speed, slowest) = runs.last().map(|(v, r)| (*v, r.peak_pa)).ok_or("no runs")?;
    // The fastest speed from which every slower one gives the slowest's peak within the tolerance.
    let settled = runs
        .iter()
        .enumerate()
        .find(|(j, _)| runs[*j..].iter().all(|(_, r)| (r.peak_pa / slowest - 1.0).abs() <= RATE_TOLERANCE))
        .map(|(_, (v, _))| *v);
    let (next_speed, next) = (runs[runs.len() - 2].0, runs[runs.len() - 2].1.peak_pa);
    let mut table = Table::new(
        "UCS of data/scenes/ucs.ron against the platen speed (one prepared sample)",
        &["speed (m/s)", "peak (Pa)", "against the slowest", "strain at peak", "E (Pa)", "failed", "steps"],
    );
    for (v, r) in &runs {
        table.row(vec![
            format!("{v}"),
            quantity(r.peak_pa, ""),
            format!("{:+.2} %", 100.0 * (r.peak_pa / slowest - 1.0)),
            quantity(r.strain_at_peak, ""),
            r.youngs_modulus_pa.map_or("-".into(), |e| quantity(e, "")),
            r.failed.to_string(),
            r.steps.to_string(),
        ]);
    }
    let tests = vec![
        Test::relative(
            format!("UCS at {next_speed} m/s"),
            format!("the UCS at the slowest speed, {slowest_speed} m/s: converged in the loading rate"),
            slowest,
            next,
            "Pa",
            RATE_TOLERANCE,
        )
        .against_engine(),
        Test::info(
            "the fastest speed from which the UCS no longer depends on it",
            format!("every slower speed within {} % of the slowest's UCS", 100.0 * RATE_TOLERANCE),
            "a speed of the table",
            settled.map_or("none of the speeds".into(), |v| format!("{v} m/s")),
        ),
    ];
    Ok(Part {
        summary: format!(
            "UCS {:.4e} Pa at {slowest_speed} m/s, {:+.1} % at {next_speed} m/s",
            slowest,
            100.0 * (next / slowest - 1.0)
        ),
        method: format!(
            "**Loading rate.** data/scenes/ucs.ron is run to its loading stage once (pour, compaction, bonding, \
             seating) and continued from that state with the platen at {SPEEDS:?} m/s. The UCS at the second \
             slowest speed must lie within {} % of the slowest's.",
            100.0 * RATE_TOLERANCE
        ),
        tests,
        tables: vec![table],
        data: json!({
            "speeds_m_s": SPEEDS, "peaks_pa": runs.iter().map(|(_, r)| r.peak_pa).collect::<Vec<_>>(),
            "settled_from_m_s": settled,
        }),
        ..Part::default()
    })
}
