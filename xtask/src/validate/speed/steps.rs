//! The hourglass at one rate with the time step at fractions of the critical step and with
//! several neighbour skins: sigma_M's error against the smallest step, and the wall time each
//! costs.

use super::super::Context;
use super::super::hourglass::{
    POUR_SEEDS, PULL_HEADER, bookkeeping_test, describe, packing as packing_of, pull, pull_row, pull_scene,
    shared_pull, sigma,
};
use super::super::math::mean_sd;
use super::super::result::{Part, Table, Test};
use crate::Result;
use grainbond_io::{Chart, Series, SeriesStyle};
use grainbond_scene::{HourglassSpec, TimeStep};
use serde_json::json;

/// The pull rate (m/s): the fastest of hourglass-rate, where the run is short.
const RATE: f64 = 1e-1;

/// One setting: the step (a fraction of the critical one, or the scene's own) and the skin.
struct Setting {
    /// `Auto(fraction)`, or `None` for the scene's Fixed step.
    fraction: Option<f64>,
    /// Verlet skin as a fraction of the largest diameter; `None` for the engine's default.
    skin: Option<f64>,
}

impl Setting {
    fn label(&self) -> String {
        let dt = self.fraction.map_or("builtin".into(), |f| format!("auto{f:.3}"));
        let skin = self.skin.map_or("default".into(), |s| format!("{s:.3}"));
        format!("dt-{dt}-skin-{skin}")
    }
}

pub fn run(ctx: &Context) -> Result<Part> {
    let fractions: Vec<f64> = if ctx.full { vec![0.5, 0.2, 0.1, 0.05, 0.02] } else { vec![0.5, 0.2, 0.1] };
    // The engine's default skin is a tenth of the largest diameter.
    let skins: Vec<Option<f64>> = if ctx.full { vec![None, Some(0.025), Some(0.4)] } else { vec![None, Some(0.4)] };
    let spec = HourglassSpec { pull_velocity: RATE, ..HourglassSpec::default() };
    let d_max = spec.diameters.max();
    let packing = packing_of(ctx, &spec)?;
    let mut settings = vec![Setting { fraction: None, skin: None }];
    for &skin in &skins {
        settings.extend(fractions.iter().map(|&f| Setting { fraction: Some(f), skin }));
    }
    let mut results = Vec::new();
    let mut all = Vec::new();
    for setting in &settings {
        let mut scene = pull_scene(&spec, &packing)?;
        if let Some(f) = setting.fraction {
            scene.time_step = TimeStep::Auto(f);
        }
        scene.neighbor.skin = setting.skin.map(|s| s * d_max);
        let label = setting.label();
        let p = pull(ctx, &label, &scene)?;
        results.push((setting, sigma(&p)?, p.clone()));
        all.push((label, p));
    }
    let smallest = fractions.iter().cloned().fold(f64::INFINITY, f64::min);
    let reference = results
        .iter()
        .find(|(s, _, _)| s.fraction == Some(smallest) && s.skin.is_none())
        .map(|r| r.1)
        .ok_or("no reference run")?;
    let mut tests = Vec::new();
    tests.extend(bookkeeping_test(&all));
    let mut table = Table::new(
        format!(
            "The hourglass at {RATE:e} m/s (pour seed 1): error of sigma_M against dt = {smallest} dt_crit with the \
             default skin, and wall time of the whole pull (bonding, relaxation, load)"
        ),
        &[&["dt", "dt (s)", "dt / dt_crit", "skin (mm)", "sigma_M error"][..], &PULL_HEADER[..]].concat(),
    );
    let mut chart =
        Chart::new(format!("Hourglass at {RATE:e} m/s: accuracy against cost"), "wall time (s)", "|sigma_M error| (%)");
    chart.x_log = true;
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut data = Vec::new();
    // Auto(f) steps are f times the critical step.
    let dt_crit =
        results.iter().find_map(|(s, _, p)| s.fraction.map(|f| p.time_step_s / f)).ok_or("no Auto step run")?;
    let builtin_ratio = spec.time_step / dt_crit;
    for (setting, s, p) in &results {
        let error = s / reference - 1.0;
        let skin_mm = setting.skin.map_or(0.1, |s| s) * d_max * 1e3;
        let dt_label = setting.fraction.map_or("Table 1 (built-in scene)".to_string(), |f| format!("{f} dt_crit"));
        let mut row = vec![
            dt_label.clone(),
            format!("{:.4e}", p.time_step_s),
            format!("{:.3}", p.time_step_s / dt_crit),
            format!("{skin_mm:.2}"),
            format!("{:+.3} %", 100.0 * error),
        ];
        row.extend(pull_row(setting.label(), p)?);
        table.row(row);
        let name = match setting.fraction {
            None => "Table 1's dt, default skin (built-in)".to_string(),
            Some(_) => format!("skin {skin_mm:.2} mm"),
        };
        match series.iter_mut().find(|(n, _)| *n == name) {
            Some((_, points)) => points.push((p.wall_s, 100.0 * error.abs())),
            None => series.push((name, vec![(p.wall_s, 100.0 * error.abs())])),
        }
        data.push(json!({"fraction": setting.fraction, "skin_m": skin_mm * 1e-3, "time_step_s": p.time_step_s,
            "sigma_m_kpa": s, "error": error, "wall_s": p.wall_s, "steps": p.steps}));
    }
    // Forces come only from touching pairs, bonds and walls whatever the candidate list holds
    // (docs/decisions.md, "Checkpoints"): the skin changes the cost, never the result.
    for &f in &fractions {
        let mut same = results.iter().filter(|(s, _, _)| s.fraction == Some(f)).map(|r| r.1);
        let Some(first) = same.next() else { continue };
        for s in same {
            tests.push(
                Test::relative(
                    format!("sigma_M at {f} dt_crit with another skin"),
                    "the default skin at the same step: the neighbour list only proposes candidates",
                    first,
                    s,
                    "kPa",
                    1e-9,
                )
                .against_engine(),
            );
        }
    }
    let builtin = &results[0];
    // The band: the packing's own scatter at this rate. A step error within it does not change
    // what a sample of this size tells; the other pour seeds' pulls are hourglass-rate's.
    let mut by_seed = vec![builtin.1];
    for &seed in &POUR_SEEDS[1..] {
        let spec = HourglassSpec { seed, ..spec.clone() };
        let p = shared_pull(ctx, &format!("seed{seed}-builtin"), &pull_scene(&spec, &*packing_of(ctx, &spec)?)?)?;
        by_seed.push(sigma(&p)?);
    }
    let (mean, sd) = mean_sd(&by_seed);
    let scatter = sd / mean;
    tests.push(
        Test::relative(
            format!("sigma_M at Table 1's dt ({builtin_ratio:.2} dt_crit), the built-in scene's setting"),
            format!(
                "dt = {smallest} dt_crit, default skin; band: the seed-to-seed scatter of sigma_M at {RATE:e} m/s \
                 (sd/mean over pour seeds {POUR_SEEDS:?}: {by_seed:.2?} kPa)"
            ),
            reference,
            builtin.1,
            "kPa",
            scatter,
        )
        .against_engine(),
    );
    for (name, points) in series {
        chart.series.push(Series::new(name, points, SeriesStyle::LineAndPoints));
    }
    let figure = ctx.figure(
        &chart,
        "speed_accuracy",
        format!("sigma_M error against wall time, hourglass at {RATE:e} m/s, by time step and neighbour skin"),
    )?;
    let finest_wall = results.iter().find(|(s, _, _)| s.fraction == Some(smallest)).map_or(0.0, |r| r.2.wall_s);
    Ok(Part {
        summary: format!(
            "at Table 1's dt ({builtin_ratio:.2} dt_crit) sigma_M is {:+.2} % off the {smallest} dt_crit value in {:.0} \
             s; the skin changes the cost only",
            100.0 * (builtin.1 / reference - 1.0),
            builtin.2.wall_s
        ),
        method: format!(
            "{} Pulled at {RATE:e} m/s from pour seed 1 with dt = Auto(f), f in {fractions:?} of the engine's \
             critical step (block Gershgorin bound after bonding, docs/decisions.md), and with Table 1's Fixed dt \
             = {:e} s, the built-in scene's setting; neighbour skins {} mm (the engine's default is a tenth of \
             the largest diameter). Error: sigma_M against the run at {smallest} dt_crit with the default skin; \
             wall time: the stepping of the whole pull as it ran (runs reused from an earlier invocation keep \
             their time; the machine's load varies).",
            describe(&spec),
            spec.time_step,
            skins.iter().map(|s| format!("{:.2}", s.unwrap_or(0.1) * d_max * 1e3)).collect::<Vec<_>>().join(", ")
        ),
        tests,
        tables: vec![table],
        figures: vec![figure],
        notes: vec![format!(
            "The built-in scene keeps Table 1's dt = {:e} s ({builtin_ratio:.2} times the conservative bound, \
             which the guard then checks against the exact limit; docs/decisions.md): it is the paper's setting, it runs stably, and its error against \
             the finest step, measured here at the fastest rate (where the dynamics are hardest to resolve), is \
             the first row of the table, for {:.0} s of wall time against {finest_wall:.0} s at {smallest} dt_crit. \
             The default skin is kept: the skin does not change the result, only the cost, shown in the table.",
            spec.time_step, builtin.2.wall_s
        )],
        data: json!(data),
    })
}
