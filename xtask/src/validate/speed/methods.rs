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
use grainbond_scene::{
    Damping, HOURGLASS_PARTING, HourglassSpec, LoadEnd, LoadMethod, MassScalingSpec, Parting, QuasiStaticSpec, Stage,
    TimeStep,
};
use serde_json::json;

/// The band of sigma_M's error within which a method gives the converged answer.
pub const BAND: f64 = 0.02;
/// The band of sigma_M within which the quasi-static solver must meet the reference on every
/// seed.
const SOLVER_BAND: f64 = 0.03;
/// The band of the peak force within which it must meet the reference on every seed.
const SOLVER_PEAK_BAND: f64 = 0.015;
/// The reference: the slowest explicit pull (m/s).
const REFERENCE_RATE: f64 = 1e-5;
/// How the residual force after the failure is read.
#[derive(Clone, Copy)]
struct Window {
    /// The travel over which the force's rise must stay below a quarter of the peak's (m).
    confirm: f64,
    /// How the failed sample is then pulled apart, the residual the weight the bonds hang on
    /// the grip; none: the residual is the mean force over `confirm`.
    parting: Option<Parting>,
    /// The runs' folder suffix.
    suffix: &'static str,
    name: &'static str,
    /// Its key in the check's numbers.
    key: &'static str,
}

/// The scene's reading (the parted sample's hanging weight), which the tests judge, and (with
/// `--full`) the mean force over the 10 um after the failure: the parted sample still breaks
/// bridges up to millimetres past the peak, so that window holds the last of them, which a
/// dynamic avalanche and a sequence of equilibria break along different paths.
const WINDOWS: [Window; 2] = [
    Window {
        confirm: 1e-5,
        parting: Some(HOURGLASS_PARTING),
        suffix: "-parted",
        name: "the weight the parted sample hangs (the scene's)",
        key: "parted",
    },
    Window {
        confirm: 1e-5,
        parting: None,
        suffix: "-window10um",
        name: "the mean force over 10 um after the failure",
        key: "window_10um",
    },
];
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

/// The hourglass pull of `spec`'s seed from `packing` by `method`, its residual read over `window`.
fn scene(
    spec: &HourglassSpec,
    packing: &super::super::hourglass::Packing,
    method: Method,
    window: Window,
) -> Result<grainbond_scene::Scene> {
    let spec = HourglassSpec { pull_velocity: method.rate(), ..spec.clone() };
    let until = LoadEnd::Failure {
        drop_fraction: 0.25,
        confirm_displacement: window.confirm,
        confirm_time: 3e-3,
        max_displacement: 1e-3,
        parting: window.parting,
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
        Method::MassScaled { factor, .. } => LoadMethod::MassScaled(MassScalingSpec::to_time_step(dt * factor.sqrt())),
        Method::QuasiStatic { max_increment } => {
            LoadMethod::QuasiStatic(QuasiStaticSpec::with_increments(max_increment, MIN_INCREMENT))
        }
    };
    scene.validate()?;
    Ok(scene)
}

/// The built-in scene of `spec`'s seed from `packing`: its own end of the pull, the parting
/// included.
fn builtin_scene(spec: &HourglassSpec, packing: &super::super::hourglass::Packing) -> Result<grainbond_scene::Scene> {
    let own = spec.scene().stages.into_iter().find_map(|s| match s {
        Stage::Load(load) => Some(load.until),
        _ => None,
    });
    Ok(with_load_end(pull_scene(spec, packing)?, own.ok_or("the hourglass scene has no Load stage")?))
}

/// A method's pulls over the seeds, and what they give.
struct Point {
    method: Method,
    pulls: Vec<Pull>,
    /// sigma_M of each seed's pull (kPa).
    sigmas: Vec<f64>,
}

impl Point {
    /// Mean over the seeds of a pull's number.
    fn mean_of(&self, f: impl Fn(&Pull) -> f64) -> f64 {
        self.pulls.iter().map(f).sum::<f64>() / self.pulls.len() as f64
    }

    /// Mean sigma_M over the seeds (kPa).
    fn mean(&self) -> f64 {
        self.sigmas.iter().sum::<f64>() / self.sigmas.len() as f64
    }

    /// Mean wall time of a pull (s).
    fn wall(&self) -> f64 {
        self.mean_of(|q| q.wall_s)
    }
}

/// Every method's pulls, their residuals read over `window`.
fn pulls(ctx: &Context, settings: &[Method], window: Window) -> Result<Vec<Point>> {
    let base = HourglassSpec::default();
    let mut by_seed: Vec<Vec<Pull>> = vec![Vec::new(); settings.len()];
    for &seed in &POUR_SEEDS {
        let spec = HourglassSpec { seed, ..base.clone() };
        let packing = packing(ctx, &spec)?;
        for (k, &method) in settings.iter().enumerate() {
            let label = format!("seed{seed}-{}{}", method.label(), window.suffix);
            by_seed[k].push(pull(ctx, &label, &scene(&spec, &packing, method, window)?)?);
        }
    }
    settings
        .iter()
        .zip(by_seed)
        .map(|(&method, pulls)| {
            let sigmas = pulls.iter().map(sigma).collect::<Result<Vec<f64>>>()?;
            Ok(Point { method, pulls, sigmas })
        })
        .collect()
}

/// What a frontier charts: the sample strength, or the peak force it is read from (which the
/// residual force after the failure does not move).
#[derive(Clone, Copy, PartialEq)]
enum Metric {
    Sigma,
    Peak,
}

impl Metric {
    fn name(&self) -> &'static str {
        match self {
            Metric::Sigma => "sigma_M",
            Metric::Peak => "peak force",
        }
    }

    /// The mean over the seeds.
    fn of(&self, p: &Point) -> f64 {
        match self {
            Metric::Sigma => p.mean(),
            Metric::Peak => p.mean_of(|q| q.traction.peak_force_n),
        }
    }
}

/// The table of `points`, their residual read over `window`, against the explicit pull at
/// [`REFERENCE_RATE`].
fn table(points: &[Point], window: Window) -> Result<(Table, serde_json::Value)> {
    let reference = reference_of(points)?;
    let mut table = Table::new(
        format!(
            "The hourglass by method, the residual: {} (pour seeds {POUR_SEEDS:?}, each hung damped to \
             rest), against the explicit pull at {REFERENCE_RATE:e} m/s; wall time: the pull's run, a mean over \
             the seeds",
            window.name
        ),
        &[
            "method",
            "setting",
            "sigma_M per seed (kPa)",
            "mean (kPa)",
            "sigma_M error",
            "largest seed error",
            "peak error",
            "residual (N)",
            "wall time (s)",
            "steps",
            "inertial number",
        ],
    );
    let mut data = Vec::new();
    for p in points {
        let e = Metric::Sigma.of(p) / Metric::Sigma.of(reference) - 1.0;
        let peak_error = Metric::Peak.of(p) / Metric::Peak.of(reference) - 1.0;
        let seeds: Vec<f64> = p.sigmas.iter().zip(&reference.sigmas).map(|(s, r)| s / r - 1.0).collect();
        let worst = seeds.iter().cloned().fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a });
        let residual = p.mean_of(|q| q.traction.residual_force_n);
        let steps = p.mean_of(|q| q.steps as f64);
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
            format!("{:.3}", p.mean()),
            format!("{:+.2} %", 100.0 * e),
            format!("{:+.2} %", 100.0 * worst),
            format!("{:+.2} %", 100.0 * peak_error),
            format!("{residual:.3}"),
            format!("{:.1}", p.wall()),
            format!("{steps:.0}"),
            inertia_text,
        ]);
        data.push(json!({"method": p.method.family(), "setting": p.method.setting(), "sigma_m_kpa": p.sigmas,
            "mean_kpa": p.mean(), "error": e, "seed_errors": seeds, "peak_error": peak_error, "residual_n": residual,
            "wall_s": p.wall(), "steps": steps, "inertial_number": inertia}));
    }
    Ok((table, json!(data)))
}

/// What one frontier shows: its chart, each method's failure point and the cheapest setting
/// within [`BAND`], in words.
struct Frontier {
    chart: Chart,
    failures: Vec<String>,
    cheapest: String,
}

/// The frontier of `metric` over `points` (residual read over `window`).
fn frontier(points: &[Point], window: Window, metric: Metric) -> Result<Frontier> {
    let reference = reference_of(points)?;
    let error = |p: &Point| metric.of(p) / metric.of(reference) - 1.0;
    let reading = if metric == Metric::Sigma { format!(" (residual: {})", window.name) } else { String::new() };
    let mut chart = Chart::new(
        format!("Hourglass: {} error against cost, by method{reading}", metric.name()),
        "wall time of the pull (s)",
        format!("|{} error| (%)", metric.name()),
    );
    chart.x_log = true;
    chart.hlines.push(HLine { label: format!("{} %", BAND * 100.0), y: BAND * 100.0 });
    let mut series: Vec<(&str, Vec<(f64, f64)>)> = Vec::new();
    // The reference's own error is zero: no point of the chart.
    for p in points.iter().filter(|p| p.method != reference.method) {
        let point = (p.wall(), 100.0 * error(p).abs());
        match series.iter_mut().find(|(n, _)| *n == p.method.family()) {
            Some((_, s)) => s.push(point),
            None => series.push((p.method.family(), vec![point])),
        }
    }
    for (name, points) in series {
        chart.series.push(Series::new(name, points, SeriesStyle::LineAndPoints));
    }
    // Where each method fails: its first setting, from the most accurate, outside the band;
    // and the cheapest setting of any method inside it, the reference aside.
    let mut failures = Vec::new();
    let mut cheapest: Option<&Point> = None;
    for family in ["explicit", "local damping", "mass scaling", "quasi-static"] {
        let members: Vec<&Point> =
            points.iter().filter(|p| p.method.family() == family && p.method != reference.method).collect();
        let within = members.iter().filter(|p| error(p).abs() <= BAND).min_by(|a, b| a.wall().total_cmp(&b.wall()));
        if let Some(w) = within
            && cheapest.is_none_or(|c| w.wall() < c.wall())
        {
            cheapest = Some(w);
        }
        failures.push(match members.iter().find(|p| error(p).abs() > BAND) {
            Some(f) => format!("{family} leaves it at {} ({:+.1} %)", f.method.setting(), 100.0 * error(f)),
            None => format!("{family} stays within it at every setting tried"),
        });
    }
    let cheapest = match cheapest {
        Some(c) => format!(
            "{} ({}, {:+.2} %, {:.1} s against {:.0} s)",
            c.method.family(),
            c.method.setting(),
            100.0 * error(c),
            c.wall(),
            reference.wall()
        ),
        None => "none but the reference".into(),
    };
    Ok(Frontier { chart, failures, cheapest })
}

/// The quasi-static setting the tests judge: the cheapest whose sigma_M and peak force lie
/// within [`SOLVER_BAND`] and [`SOLVER_PEAK_BAND`] of the reference's on every seed; the finest
/// where none does (the tests then fail on it).
fn solver_setting<'a>(points: &'a [Point], reference: &Point) -> Result<&'a Point> {
    let solver: Vec<&Point> = points.iter().filter(|p| p.method.family() == "quasi-static").collect();
    let near = |a: &[f64], b: &[f64], band: f64| a.iter().zip(b).all(|(x, y)| (x / y - 1.0).abs() <= band);
    let peaks = |p: &Point| p.pulls.iter().map(|q| q.traction.peak_force_n).collect::<Vec<_>>();
    let within = |p: &&&Point| {
        near(&p.sigmas, &reference.sigmas, SOLVER_BAND) && near(&peaks(p), &peaks(reference), SOLVER_PEAK_BAND)
    };
    let cheapest = solver.iter().filter(within).min_by(|a, b| a.wall().total_cmp(&b.wall()));
    Ok(*cheapest.or(solver.first()).ok_or("no quasi-static pull")?)
}

fn reference_of(points: &[Point]) -> Result<&Point> {
    Ok(points.iter().find(|p| p.method == Method::Explicit { rate: REFERENCE_RATE }).ok_or("no reference pull")?)
}

pub fn run(ctx: &Context) -> Result<Part> {
    let settings = methods(ctx.full);
    let windows = if ctx.full { &WINDOWS[..] } else { &WINDOWS[..1] };
    let readings = windows.iter().map(|&w| Ok((w, pulls(ctx, &settings, w)?))).collect::<Result<Vec<_>>>()?;
    let (judged, points) = (readings[0].0, &readings[0].1);
    let mut frontiers = Vec::new();
    for (window, points) in &readings {
        let judging = window.key == judged.key;
        let stem = if judging { "speed_accuracy_methods" } else { "speed_accuracy_methods_10um" };
        frontiers.push((stem, frontier(points, *window, Metric::Sigma)?, *window, Metric::Sigma));
        if judging {
            // The peak comes before the failure is confirmed: it does not depend on the window.
            let peak = frontier(points, *window, Metric::Peak)?;
            frontiers.push(("speed_accuracy_methods_peak", peak, *window, Metric::Peak));
        }
    }
    let mut figures = Vec::new();
    let mut notes = Vec::new();
    for (stem, f, window, metric) in &frontiers {
        let reading = if *metric == Metric::Sigma { format!("; the residual: {}", window.name) } else { String::new() };
        let caption = format!(
            "{} error against the wall time of the pull, hourglass, pour seeds {POUR_SEEDS:?}, by method{reading}",
            metric.name()
        );
        figures.push(ctx.figure(&f.chart, stem, caption)?);
        notes.push(format!(
            "{}{reading}, the {}% band: {}; cheapest within it: {}",
            metric.name(),
            BAND * 100.0,
            f.failures.join("; "),
            f.cheapest
        ));
    }

    let mut tests = Vec::new();
    for (window, points) in &readings {
        let is_judged = window.key == judged.key;
        let reference = reference_of(points)?;
        let quasi = solver_setting(points, reference)?;
        let setting = quasi.method.setting();
        for (k, (&s, &r)) in quasi.sigmas.iter().zip(&reference.sigmas).enumerate() {
            let name =
                format!("quasi-static sigma_M ({setting}), pour seed {}, residual: {}", POUR_SEEDS[k], window.name);
            let against = format!(
                "the explicit pull at {REFERENCE_RATE:e} m/s from the same state, within {} %",
                SOLVER_BAND * 100.0
            );
            // The scene's reading is judged; the other is reported beside it.
            tests.push(if is_judged {
                Test::relative(name, against, r, s, "kPa", SOLVER_BAND).against_engine()
            } else {
                Test::compare(name, against, r, s, "kPa")
            });
        }
        let (name, against) = (
            format!("wall time of the quasi-static pull ({setting}), residual: {}", window.name),
            format!("below the explicit pull's at {REFERENCE_RATE:e} m/s"),
        );
        let (expected, measured) = (
            format!("< {:.0} s", reference.wall()),
            format!("{:.0} s ({:.0} % of it)", quasi.wall(), 100.0 * quasi.wall() / reference.wall()),
        );
        tests.push(if is_judged {
            Test::holds(name, against, expected, measured, quasi.wall() < reference.wall())
        } else {
            Test::info(name, against, expected, measured)
        });
        // The peak comes before the failure: it does not depend on the reading, judged once.
        if is_judged {
            for (k, (q, r)) in quasi.pulls.iter().zip(&reference.pulls).enumerate() {
                tests.push(
                    Test::relative(
                        format!("quasi-static peak force ({setting}), pour seed {}", POUR_SEEDS[k]),
                        format!(
                            "the explicit pull at {REFERENCE_RATE:e} m/s from the same state, within {} %",
                            SOLVER_PEAK_BAND * 100.0
                        ),
                        r.traction.peak_force_n,
                        q.traction.peak_force_n,
                        "N",
                        SOLVER_PEAK_BAND,
                    )
                    .against_engine(),
                );
            }
        }
    }
    // Mass scaling by s is the inertia of a pull sqrt(s) times faster: beside that pull.
    for p in points.iter().filter(|p| p.method.family() == "mass scaling") {
        let Some(rate) = p.method.equivalent_rate() else { continue };
        if let Some(q) = points.iter().find(|q| q.method == Method::Explicit { rate }) {
            notes.push(format!(
                "{}: peak {:.3} N, sigma_M {:.3} kPa in {:.1} s, against {:.3} N, {:.3} kPa in {:.1} s explicitly at \
                 {rate:e} m/s (the same inertia)",
                p.method.setting(),
                Metric::Peak.of(p),
                p.mean(),
                p.wall(),
                Metric::Peak.of(q),
                q.mean(),
                q.wall()
            ));
            tests.push(Test::compare(
                format!("peak force, {}", p.method.setting()),
                format!("the explicit pull at {rate:e} m/s, the same inertia"),
                Metric::Peak.of(q),
                Metric::Peak.of(p),
                "N",
            ));
        }
    }
    // The main job: the built-in scene as it is (its own pull, rate and parting, its hang not
    // damped), on each seed, against the reference's sigma_M.
    let (builtin, reference) = (HourglassSpec::default(), reference_of(points)?);
    for (k, &seed) in POUR_SEEDS.iter().enumerate() {
        let spec = HourglassSpec { seed, ..builtin.clone() };
        let q = pull(ctx, &format!("seed{seed}-main-job"), &builtin_scene(&spec, &*packing(ctx, &spec)?)?)?;
        tests.push(
            Test::relative(
                format!("the built-in scene's sigma_M ({}), pour seed {seed}", q.traction.method),
                format!(
                    "the explicit pull at {REFERENCE_RATE:e} m/s from rest, within {} % (its pull took {:.1} s)",
                    BAND * 100.0,
                    q.wall_s
                ),
                reference.sigmas[k],
                sigma(&q)?,
                "kPa",
                BAND,
            )
            .against_engine(),
        );
    }
    let (mut tables, mut data) = (Vec::new(), json!({}));
    for (window, points) in &readings {
        let (t, d) = table(points, *window)?;
        tables.push(t);
        data[window.key] = d;
    }
    Ok(Part {
        summary: format!(
            "within {}% of the explicit {REFERENCE_RATE:e} m/s pull, cheapest for sigma_M (residual: {}): {}; \
             for the peak force: {}",
            BAND * 100.0,
            judged.name,
            frontiers[0].1.cheapest,
            frontiers[1].1.cheapest
        ),
        method: format!(
            "The frontier of the methods (docs/model.md section 5). On each of pour seeds {POUR_SEEDS:?} the \
             hourglass (Table 1) is bonded, gripped and freed of its walls, and hangs for 10 ms under local \
             damping {HANG_DAMPING}, so that every method starts from the same state at rest; then the upper \
             grip is pulled: explicitly at each rate; explicitly under local damping alpha = 0.7; with the masses \
             scaled (MassScaled, the time step times the square root of the factor); and quasi-statically \
             (increments of at most the given travel, {MIN_INCREMENT:e} m at least). Every pull fails once the \
             force has stood below a quarter of its peak's rise over 10 um of travel; then the grip accelerates \
             at one g to 0.1 m/s until no bond joins it to the lower grip, and the residual force is the weight \
             the bonds hang on it (the scene's reading, judged; `--full` reports beside it the pull that ends at \
             the failure, its residual the mean force over the 10 um). The built-in scene (its own pull, its hang \
             undamped) is pulled from each seed too, and judged against the reference. Error: the mean \
             over the seeds of sigma_M, and of the peak force, against those of the explicit pull at \
             {REFERENCE_RATE:e} m/s with the same reading; cost: the wall time of the pull's run (bonding, hang, \
             load) as it ran (runs reused from an earlier invocation keep their time; the machine's load \
             varies); the pour, common to all, is left out."
        ),
        tests,
        tables,
        figures,
        notes,
        data,
    })
}
