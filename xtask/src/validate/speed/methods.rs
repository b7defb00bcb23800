//! The frontier of the quasi-static methods on the hourglass (docs/model.md section 5): on each
//! pour seed, the sample bonded, gripped, freed of its walls and hung damped to rest (the start
//! every method shares; the quasi-static solver needs it at rest), then pulled by each method at
//! each of its settings. Error: sigma_M (mean over the seeds) against the explicit pull at
//! 1e-5 m/s; cost: the wall time of the pull's run (bonding, hang and load; the pour, shared by
//! all, left out). Each method's failure point is its first setting outside [`BAND`].

use super::super::Context;
use super::super::hourglass::{POUR_SEEDS, Pull, packing, pull, pull_scene, sigma, with_load_end};
use super::super::result::{Part, Table, Test};
use crate::Result;
use grainbond_io::{Chart, HLine, Series, SeriesStyle};
use grainbond_scene::{Damping, HourglassSpec, LoadEnd, LoadMethod, MassScalingSpec, QuasiStaticSpec, Stage, TimeStep};
use serde_json::json;

/// The band of sigma_M's error within which a method gives the converged answer.
pub const BAND: f64 = 0.02;
/// The reference: the slowest explicit pull (m/s).
const REFERENCE_RATE: f64 = 1e-5;
/// The travel the residual force is averaged over after the failure (m). The parted sample
/// stops breaking some 45 um past the peak (pour seed 3, explicitly and quasi-statically); a
/// 10 um window still holds the last bridges, which a dynamic avalanche and a sequence of
/// equilibria break along different paths (their residuals 0.95 and 1.19 N at 1e-5 m/s over
/// 10 um, 0.83 and 0.91 N over 100 um).
const CONFIRM: f64 = 1e-4;
/// Local damping of the hang, which brings every method's start to rest.
const HANG_DAMPING: f64 = 0.7;
/// The quasi-static increments' smallest travel (m): how far past its yield point a bond breaks.
const MIN_INCREMENT: f64 = 1e-10;

/// One way to pull the sample, with its setting.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Method {
    /// The dynamics at a pull rate (m/s).
    Explicit { rate: f64 },
    /// The dynamics under Cundall's local damping.
    Damped { rate: f64, local: f64 },
    /// The dynamics with the masses scaled by `factor`.
    MassScaled { rate: f64, factor: f64 },
    /// Equilibria under increments of travel of at most `max_increment` (m).
    QuasiStatic { max_increment: f64 },
}

impl Method {
    fn family(&self) -> &'static str {
        match self {
            Method::Explicit { .. } => "explicit",
            Method::Damped { .. } => "local damping",
            Method::MassScaled { .. } => "mass scaling",
            Method::QuasiStatic { .. } => "quasi-static",
        }
    }

    /// The setting, for the tables.
    fn setting(&self) -> String {
        match *self {
            Method::Explicit { rate } => format!("{rate:e} m/s"),
            Method::Damped { rate, local } => format!("{rate:e} m/s, alpha {local}"),
            Method::MassScaled { rate, factor } => format!("{rate:e} m/s, masses x {factor:e}"),
            Method::QuasiStatic { max_increment } => format!("increments <= {:.2} um", max_increment * 1e6),
        }
    }

    /// The run's folder name.
    fn label(&self) -> String {
        match *self {
            Method::Explicit { rate } => format!("explicit-v{rate:e}"),
            Method::Damped { rate, local } => format!("damped{local}-v{rate:e}"),
            Method::MassScaled { rate, factor } => format!("scaled{factor:e}-v{rate:e}"),
            Method::QuasiStatic { max_increment } => format!("quasi-static-{max_increment:e}"),
        }
    }

    /// The grip's speed (m/s): the quasi-static pull's only sets its records' clock.
    fn rate(&self) -> f64 {
        match *self {
            Method::Explicit { rate } | Method::Damped { rate, .. } | Method::MassScaled { rate, .. } => rate,
            Method::QuasiStatic { .. } => 1e-2,
        }
    }

    /// The explicit rate with the same inertia: a pull `sqrt(factor)` times faster.
    fn equivalent_rate(&self) -> Option<f64> {
        match *self {
            Method::MassScaled { rate, factor } => Some(rate * factor.sqrt()),
            _ => None,
        }
    }
}

/// The settings of each method, the most accurate first.
fn methods(full: bool) -> Vec<Method> {
    let rates: &[f64] =
        if full { &[1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1] } else { &[1e-5, 1e-4, 1e-3, 1e-2, 1e-1] };
    let mut all: Vec<Method> = rates.iter().map(|&rate| Method::Explicit { rate }).collect();
    all.extend([1e-3, 1e-2, 1e-1].map(|rate| Method::Damped { rate, local: 0.7 }));
    all.extend([1e2, 1e4].map(|factor| Method::MassScaled { rate: 1e-4, factor }));
    all.extend([1e-7, 3e-7, 1e-6].map(|max_increment| Method::QuasiStatic { max_increment }));
    all
}

/// The hourglass pull of `spec`'s seed from `packing` by `method`.
fn scene(
    spec: &HourglassSpec,
    packing: &super::super::hourglass::Packing,
    method: Method,
) -> Result<grainbond_scene::Scene> {
    let spec = HourglassSpec { pull_velocity: method.rate(), ..spec.clone() };
    let until = LoadEnd::Failure {
        drop_fraction: 0.25,
        confirm_displacement: CONFIRM,
        confirm_time: 3e-3,
        max_displacement: 1e-3,
    };
    let mut scene = with_load_end(pull_scene(&spec, packing)?, until);
    let TimeStep::Fixed(dt) = scene.time_step else {
        return Err("the hourglass scene's time step is not Fixed".into());
    };
    let hang = scene.stages.iter().position(|s| matches!(s, Stage::Run(_))).ok_or("the hourglass scene has no hang")?;
    let pull_damping = match method {
        Method::Damped { local, .. } => local,
        _ => 0.0,
    };
    scene.stages.insert(hang + 1, Stage::Damping(Damping { local: pull_damping, viscous: 0.0 }));
    scene.stages.insert(hang, Stage::Damping(Damping { local: HANG_DAMPING, viscous: 0.0 }));
    let load = scene.stages.iter_mut().find_map(|s| match s {
        Stage::Load(load) => Some(load),
        _ => None,
    });
    let load = load.ok_or("the hourglass scene has no Load stage")?;
    load.method = match method {
        Method::Explicit { .. } | Method::Damped { .. } => LoadMethod::Explicit,
        Method::MassScaled { factor, .. } => LoadMethod::MassScaled(MassScalingSpec {
            time_step: dt * factor.sqrt(),
            max_inertial_number: grainbond_scene::MAX_INERTIAL_NUMBER,
        }),
        Method::QuasiStatic { max_increment } => LoadMethod::QuasiStatic(QuasiStaticSpec {
            max_increment,
            min_increment: MIN_INCREMENT,
            tolerance: 1e-6,
            max_iterations: 1000,
        }),
    };
    scene.validate()?;
    Ok(scene)
}

/// A method's pulls over the seeds, and what they give.
struct Point {
    method: Method,
    pulls: Vec<Pull>,
    sigmas: Vec<f64>,
    /// Mean sigma_M over the seeds (kPa).
    mean: f64,
    /// Mean wall time of a pull (s).
    wall: f64,
}

pub fn run(ctx: &Context) -> Result<Part> {
    let base = HourglassSpec::default();
    let settings = methods(ctx.full);
    let mut by_seed: Vec<Vec<Pull>> = vec![Vec::new(); settings.len()];
    for &seed in &POUR_SEEDS {
        let spec = HourglassSpec { seed, ..base.clone() };
        let packing = packing(ctx, &spec)?;
        for (k, &method) in settings.iter().enumerate() {
            by_seed[k].push(pull(ctx, &format!("seed{seed}-{}", method.label()), &scene(&spec, &packing, method)?)?);
        }
    }
    let points: Vec<Point> = settings
        .iter()
        .zip(by_seed)
        .map(|(&method, pulls)| {
            let sigmas = pulls.iter().map(sigma).collect::<Result<Vec<f64>>>()?;
            let mean = sigmas.iter().sum::<f64>() / sigmas.len() as f64;
            let wall = pulls.iter().map(|p| p.wall_s).sum::<f64>() / pulls.len() as f64;
            Ok(Point { method, pulls, sigmas, mean, wall })
        })
        .collect::<Result<_>>()?;
    let reference =
        points.iter().find(|p| p.method == Method::Explicit { rate: REFERENCE_RATE }).ok_or("no reference pull")?;
    let error = |p: &Point| p.mean / reference.mean - 1.0;
    let seed_errors =
        |p: &Point| -> Vec<f64> { p.sigmas.iter().zip(&reference.sigmas).map(|(s, r)| s / r - 1.0).collect() };

    let mut table = Table::new(
        format!(
            "The hourglass's sigma_M by method (pour seeds {POUR_SEEDS:?}, each hung damped to rest), against the \
             explicit pull at {REFERENCE_RATE:e} m/s; wall time: the pull's run, a mean over the seeds"
        ),
        &[
            "method",
            "setting",
            "sigma_M per seed (kPa)",
            "mean (kPa)",
            "error of the mean",
            "largest seed error",
            "peak error (mean)",
            "wall time (s)",
            "steps (mean)",
            "inertial number",
        ],
    );
    let mut chart = Chart::new(
        "Hourglass: sigma_M error against cost, by method",
        "wall time of the pull (s)",
        "|sigma_M error| (%)",
    );
    chart.x_log = true;
    chart.hlines.push(HLine { label: format!("{} %", BAND * 100.0), y: BAND * 100.0 });
    let mut series: Vec<(&str, Vec<(f64, f64)>)> = Vec::new();
    let mut data = Vec::new();
    for p in &points {
        let e = error(p);
        let seeds = seed_errors(p);
        let worst = seeds.iter().cloned().fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a });
        let peak = |pulls: &[Pull]| pulls.iter().map(|q| q.traction.peak_force_n).sum::<f64>() / pulls.len() as f64;
        let peak_error = peak(&p.pulls) / peak(&reference.pulls) - 1.0;
        let steps = p.pulls.iter().map(|q| q.steps as f64).sum::<f64>() / p.pulls.len() as f64;
        let inertia: Vec<f64> = p.pulls.iter().filter_map(|q| q.traction.inertial_number).collect();
        let inertia_text = if inertia.is_empty() {
            "-".to_string()
        } else {
            format!("{:.1e}", inertia.iter().sum::<f64>() / inertia.len() as f64)
        };
        table.row(vec![
            p.method.family().into(),
            p.method.setting(),
            p.sigmas.iter().map(|s| format!("{s:.2}")).collect::<Vec<_>>().join(" / "),
            format!("{:.3}", p.mean),
            format!("{:+.2} %", 100.0 * e),
            format!("{:+.2} %", 100.0 * worst),
            format!("{:+.2} %", 100.0 * peak_error),
            format!("{:.1}", p.wall),
            format!("{steps:.0}"),
            inertia_text,
        ]);
        // The reference's own error is zero: it has no place on a log-free error axis either.
        if p.method != reference.method {
            let family = p.method.family();
            match series.iter_mut().find(|(n, _)| *n == family) {
                Some((_, s)) => s.push((p.wall, 100.0 * e.abs())),
                None => series.push((family, vec![(p.wall, 100.0 * e.abs())])),
            }
        }
        data.push(json!({"method": p.method.family(), "setting": p.method.setting(), "sigma_m_kpa": p.sigmas,
            "mean_kpa": p.mean, "error": e, "seed_errors": seeds, "peak_error": peak_error, "wall_s": p.wall,
            "steps": steps, "inertial_number": inertia}));
    }
    for (name, points) in series {
        chart.series.push(Series::new(name, points, SeriesStyle::LineAndPoints));
    }
    let figure = ctx.figure(
        &chart,
        "speed_accuracy_methods",
        format!("sigma_M error against the wall time of the pull, hourglass, pour seeds {POUR_SEEDS:?}, by method"),
    )?;

    // Where each method fails: its first setting, from the most accurate, outside the band;
    // and its cheapest one inside it.
    let families = ["explicit", "local damping", "mass scaling", "quasi-static"];
    let mut failures = Vec::new();
    let mut cheapest: Option<&Point> = None;
    for family in families {
        let members: Vec<&Point> = points.iter().filter(|p| p.method.family() == family).collect();
        let fails = members.iter().find(|p| error(p).abs() > BAND);
        let within = members.iter().filter(|p| error(p).abs() <= BAND).min_by(|a, b| a.wall.total_cmp(&b.wall));
        if let Some(w) = within
            && cheapest.is_none_or(|c| w.wall < c.wall)
        {
            cheapest = Some(w);
        }
        failures.push(match fails {
            Some(f) => format!(
                "{family} leaves the {}% band at {} ({:+.1} %)",
                BAND * 100.0,
                f.method.setting(),
                100.0 * error(f)
            ),
            None => format!("{family} stays within the {}% band at every setting tried", BAND * 100.0),
        });
    }
    let cheapest = cheapest.ok_or("no method within the band")?;

    let mut tests = Vec::new();
    let finest = points
        .iter()
        .find(|p| p.method == Method::QuasiStatic { max_increment: 1e-7 })
        .ok_or("no quasi-static pull")?;
    for (k, (&s, &r)) in finest.sigmas.iter().zip(&reference.sigmas).enumerate() {
        tests.push(
            Test::relative(
                format!("quasi-static sigma_M (increments <= 0.1 um), pour seed {}", POUR_SEEDS[k]),
                format!("the explicit pull at {REFERENCE_RATE:e} m/s from the same state, within 3 %"),
                r,
                s,
                "kPa",
                0.03,
            )
            .against_engine(),
        );
    }
    tests.push(Test::holds(
        "wall time of the quasi-static pull (increments <= 0.1 um)",
        format!("below the explicit pull's at {REFERENCE_RATE:e} m/s"),
        format!("< {:.0} s", reference.wall),
        format!("{:.0} s ({:.0} % of it)", finest.wall, 100.0 * finest.wall / reference.wall),
        finest.wall < reference.wall,
    ));
    // Mass scaling by s is the inertia of a pull sqrt(s) times faster: beside that pull.
    let mut equivalence = Vec::new();
    for p in points.iter().filter(|p| p.method.family() == "mass scaling") {
        let Some(rate) = p.method.equivalent_rate() else { continue };
        if let Some(q) = points.iter().find(|q| q.method == Method::Explicit { rate }) {
            equivalence.push(format!(
                "{}: {:.3} kPa in {:.1} s, against {:.3} kPa in {:.1} s explicitly at {rate:e} m/s",
                p.method.setting(),
                p.mean,
                p.wall,
                q.mean,
                q.wall
            ));
            tests.push(Test::compare(
                format!("sigma_M, {}", p.method.setting()),
                format!("the explicit pull at {rate:e} m/s, the same inertia"),
                q.mean,
                p.mean,
                "kPa",
            ));
        }
    }

    Ok(Part {
        summary: format!(
            "cheapest within {}% of sigma_M at {REFERENCE_RATE:e} m/s: {} ({}, {:+.2} %, {:.1} s against {:.0} s); {}",
            BAND * 100.0,
            cheapest.method.family(),
            cheapest.method.setting(),
            100.0 * error(cheapest),
            cheapest.wall,
            reference.wall,
            failures.join("; ")
        ),
        method: format!(
            "The frontier of the methods (docs/model.md section 5). On each of pour seeds {POUR_SEEDS:?} the \
             hourglass (Table 1) is bonded, gripped and freed of its walls, and hangs for 10 ms under local \
             damping {HANG_DAMPING}, so that every method starts from the same state at rest; then the upper \
             grip is pulled: explicitly at each rate; explicitly under local damping alpha = 0.7; with the masses \
             scaled (MassScaled, the time step times the square root of the factor); and quasi-statically \
             (increments of at most the given travel, {MIN_INCREMENT:e} m at least). Every pull ends {:.0} um \
             after the force last stood above a quarter of its peak's rise, the residual force the mean over that \
             travel (the parted sample stops breaking some 45 um past the peak). Error: the mean sigma_M over \
             the seeds against that of the explicit pull at {REFERENCE_RATE:e} m/s; cost: the wall time of the \
             pull's run (bonding, hang, load) as it ran (runs reused from an earlier invocation keep their \
             time; the machine's load varies); the pour, common to all, is left out.",
            CONFIRM * 1e6
        ),
        tests,
        tables: vec![table],
        figures: vec![figure],
        notes: [failures.clone(), equivalence].concat(),
        data: json!(data),
    })
}
