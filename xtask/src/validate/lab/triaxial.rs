//! The triaxial test of `data/scenes/triaxial.ron` at several confinements: the sample is
//! poured, compacted and bonded once, and confined and loaded from that state at each
//! `sigma_3`. The side walls' servos must hold `sigma_3` within 1 % over the initial branch, and the
//! peaks give the Mohr-Coulomb friction angle and cohesion (`mohr.rs`).

use super::Part;
use super::mohr;
use super::runner::{cached, lab_output, prepared};
use crate::Result;
use crate::validate::Context;
use crate::validate::result::{Table, Test, quantity};
use grainbond::RunOutcome;
use grainbond_scene::{Scene, ServoTarget, Stage, WallMotion};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::path::Path;

/// The confining pressures (Pa).
const CONFINEMENTS: [f64; 3] = [5e3, 1e4, 2e4];
/// How far a side wall's stress may stray from `sigma_3` up to the peak.
const SERVO_TOLERANCE: f64 = 0.01;
/// The side walls whose stress is recorded (`WallStress` probes of the scene).
const SIDES: [&str; 2] = ["xmin", "ymin"];
/// Version of the stored record.
const RECORD: u32 = 1;

/// What one triaxial test gave.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Triaxial {
    /// The peak deviator stress q (Pa).
    peak_q_pa: f64,
    /// The mean confinement at the peak (Pa).
    confinement_pa: f64,
    strain_at_peak: f64,
    youngs_modulus_pa: Option<f64>,
    poisson_ratio: Option<f64>,
    /// The largest relative error of a recorded side wall's stress against `sigma_3` over the
    /// initial branch: from the start of the compression until `q` first passes half its peak.
    servo_error: f64,
    steps: u64,
}

/// `data/scenes/triaxial.ron`.
fn triaxial_scene() -> Result<Scene> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/scenes/triaxial.ron");
    Ok(Scene::from_file(&path)?)
}

/// The stages that set a servo after the Bond stage (the confinement), and the first of them,
/// where the prepared sample's stages end.
fn confining_stages(scene: &Scene) -> Result<(usize, Vec<usize>)> {
    let bond = scene.stages.iter().position(|s| matches!(s, Stage::Bond(_))).ok_or("no Bond stage")?;
    let servos: Vec<usize> = (bond + 1..scene.stages.len())
        .filter(|&k| matches!(&scene.stages[k], Stage::WallMotion(m) if matches!(m.motion, WallMotion::Servo(_))))
        .collect();
    if servos.is_empty() {
        return Err("no servo after the Bond stage".into());
    }
    Ok((servos[0], servos))
}

/// `scene` with every confining servo at `sigma_3`.
fn confined(scene: &Scene, servos: &[usize], sigma_3: f64) -> Result<Scene> {
    let mut scene = scene.clone();
    for &k in servos {
        if let Stage::WallMotion(stage) = &mut scene.stages[k]
            && let WallMotion::Servo(servo) = &mut stage.motion
            && let ServoTarget::Stress { stress, .. } = &mut servo.target
        {
            *stress = sigma_3;
        } else {
            return Err(format!("stages[{k}] is not a stress servo").into());
        }
    }
    scene.validate()?;
    Ok(scene)
}

fn derive(outcome: &RunOutcome, sigma_3: f64) -> Result<Triaxial> {
    let c = outcome.summary.compression.first().ok_or("no compression result")?;
    let stages = &outcome.summary.stages;
    let k = stages.iter().position(|r| r.stage.ends_with("(Compress)")).ok_or("no Compress report")?;
    let start = if k == 0 { 0.0 } else { stages[k - 1].end_time_s };
    let table = &outcome.recorder.table;
    let column = |name: &str| {
        table.columns().iter().position(|c| c == name).ok_or_else(|| format!("no column {name} in series.csv"))
    };
    let (time, top) = (column("time_s")?, column("wall_stress_pa:top")?);
    let sides: Vec<usize> =
        SIDES.iter().map(|w| column(&format!("wall_stress_pa:{w}"))).collect::<std::result::Result<_, _>>()?;
    let mut servo_error: f64 = 0.0;
    for row in table.rows().filter(|r| r[time] > start) {
        let lateral = sides.iter().map(|&s| row[s]).sum::<f64>() / sides.len() as f64;
        if row[top] - lateral > 0.5 * c.peak_stress_pa {
            break;
        }
        for &s in &sides {
            servo_error = servo_error.max((row[s] / sigma_3 - 1.0).abs());
        }
    }
    let confinement_pa = c.confinement_pa.ok_or("no confinement at the peak")?;
    Ok(Triaxial {
        peak_q_pa: c.peak_stress_pa,
        confinement_pa,
        strain_at_peak: c.strain_at_peak,
        youngs_modulus_pa: c.youngs_modulus_pa,
        poisson_ratio: c.poisson_ratio,
        servo_error,
        steps: outcome.summary.steps,
    })
}

/// Runs the triaxial tests and fits the envelope.
pub fn run(ctx: &Context) -> Result<Part> {
    let mut scene = triaxial_scene()?;
    scene.output = lab_output();
    let (first, servos) = confining_stages(&scene)?;
    let mut prep = scene.clone();
    prep.stages.truncate(first);
    let from = prepared(ctx, "triaxial-prepared", &prep)?;
    let mut runs = Vec::new();
    for sigma_3 in CONFINEMENTS {
        let test = confined(&scene, &servos, sigma_3)?;
        let label = format!("triaxial-{sigma_3}");
        runs.push((sigma_3, cached(ctx, &label, &test, Some(&from), RECORD, |o| derive(o, sigma_3))?));
    }
    let peaks: Vec<(f64, f64)> = runs.iter().map(|(_, r)| (r.confinement_pa, r.peak_q_pa + r.confinement_pa)).collect();
    let envelope = mohr::fit(&peaks);
    let mut table = Table::new(
        "Triaxial tests of data/scenes/triaxial.ron (one prepared sample)",
        &[
            "sigma_3 (Pa)",
            "at peak (Pa)",
            "peak q (Pa)",
            "sigma_1 (Pa)",
            "strain at peak",
            "E (Pa)",
            "nu",
            "servo error to q_peak/2",
        ],
    );
    for ((s3, r), (_, s1)) in runs.iter().zip(&peaks) {
        table.row(vec![
            quantity(*s3, ""),
            quantity(r.confinement_pa, ""),
            quantity(r.peak_q_pa, ""),
            quantity(*s1, ""),
            quantity(r.strain_at_peak, ""),
            r.youngs_modulus_pa.map_or("-".into(), |e| quantity(e, "")),
            r.poisson_ratio.map_or("-".into(), |nu| format!("{nu:.3}")),
            format!("{:.3} %", 100.0 * r.servo_error),
        ]);
    }
    let mut tests = Vec::new();
    for (s3, r) in &runs {
        tests.push(Test::within(
            format!("side walls' stress over the initial branch (q up to half its peak), sigma_3 = {s3} Pa"),
            "the servos' target sigma_3 (largest relative error of the recorded walls xmin, ymin)",
            (0.0, r.servo_error),
            "",
            1.0,
            SERVO_TOLERANCE,
        ));
        tests.push(Test::relative(
            format!("mean confinement at the peak, sigma_3 = {s3} Pa"),
            "the servos' target sigma_3 (the four side walls' mean stress at the peak of q)",
            *s3,
            r.confinement_pa,
            "Pa",
            SERVO_TOLERANCE,
        ));
    }
    let fitted = match envelope {
        Some(m) => format!(
            "phi = {:.2} deg, c = {:.4e} Pa (sigma_1 = {:.4} sigma_3 + {:.4e} Pa)",
            m.phi_deg, m.cohesion_pa, m.slope, m.intercept_pa
        ),
        None => "no envelope: the peaks do not rise with sigma_3 at least as fast as sigma_3".into(),
    };
    tests.push(Test::info(
        "Mohr-Coulomb friction angle and cohesion",
        "least-squares line sigma_1 = a sigma_3 + b through the peaks: sin phi = (a - 1)/(a + 1), \
         c = b (1 - sin phi)/(2 cos phi)",
        format!("{} confinements", CONFINEMENTS.len()),
        fitted.clone(),
    ));
    Ok(Part {
        summary: format!("triaxial {fitted}"),
        method: format!(
            "**Triaxial.** data/scenes/triaxial.ron is run to its first confining servo once (pour, compaction at 20 kPa, \
             bonding) and continued from that state with its five confining servos at sigma_3 = {CONFINEMENTS:?} Pa. \
             The side walls' stresses (xmin, ymin, recorded every 1e-4 s) must stay within {} % of sigma_3 from the \
             start of the compression until q first passes half its peak (the branch E and nu are measured on), \
             and the four side walls' mean stress at the peak of q within as much: the servos follow the beads they \
             touch (docs/model.md section 6, \"Servo walls\"). The peaks (sigma_1 = q + sigma_3 at the peak's \
             confinement) give the friction angle and the cohesion.",
            100.0 * SERVO_TOLERANCE
        ),
        tests,
        tables: vec![table],
        data: json!({
            "confinements_pa": CONFINEMENTS,
            "peak_q_pa": runs.iter().map(|(_, r)| r.peak_q_pa).collect::<Vec<_>>(),
            "phi_deg": envelope.map(|m| m.phi_deg), "cohesion_pa": envelope.map(|m| m.cohesion_pa),
        }),
        ..Part::default()
    })
}
