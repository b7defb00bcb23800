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
/// How the residual force after the failure is read: the travel it is averaged over (m), past
/// the force's last rise above a quarter of the peak's.
#[derive(Clone, Copy)]
struct Window {
    confirm: f64,
    /// The runs' folder suffix.
    suffix: &'static str,
    name: &'static str,
}

/// The scene's own window (`failure_end`), which the tests judge, and a ten times longer one:
/// the parted sample still breaks some 45 um past the peak (pour seed 3), so a 10 um window
/// holds the last bridges, which a dynamic avalanche and a sequence of equilibria break along
/// different paths.
const WINDOWS: [Window; 2] = [
    Window { confirm: 1e-5, suffix: "-window10um", name: "10 um (the scene's)" },
    Window { confirm: 1e-4, suffix: "", name: "100 um" },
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

impl Point {
    /// Mean over the seeds of a pull's number.
    fn mean_of(&self, f: impl Fn(&Pull) -> f64) -> f64 {
        self.pulls.iter().map(f).sum::<f64>() / self.pulls.len() as f64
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
            let mean = sigmas.iter().sum::<f64>() / sigmas.len() as f64;
            let wall = pulls.iter().map(|p| p.wall_s).sum::<f64>() / pulls.len() as f64;
            Ok(Point { method, pulls, sigmas, mean, wall })
        })
        .collect()
}

/// What the frontier of one window shows.
struct Frontier {
    table: Table,
    chart: Chart,
    /// Each method's failure point, in words.
    failures: Vec<String>,
    /// The cheapest setting within the band, in words.
    cheapest: String,
    data: serde_json::Value,
}

/// The frontier of `points` against their reference, the explicit pull at [`REFERENCE_RATE`].
fn frontier(points: &[Point], window: Window) -> Result<Frontier> {
    let reference = reference_of(points)?;
    let error = |p: &Point| p.mean / reference.mean - 1.0;
    let mut table = Table::new(
        format!(
            "The hourglass's sigma_M by method, the residual read over {} (pour seeds {POUR_SEEDS:?}, each hung \
             damped to rest), against the explicit pull at {REFERENCE_RATE:e} m/s; wall time: the pull's run, a \
             mean over the seeds",
            window.name
        ),
        &[
            "method",
            "setting",
            "sigma_M per seed (kPa)",
            "mean (kPa)",
            "error of the mean",
            "largest seed error",
            "peak error (mean)",
            "residual (N, mean)",
            "wall time (s)",
            "steps (mean)",
            "inertial number",
        ],
    );
    let mut chart = Chart::new(
        format!("Hourglass: sigma_M error against cost, by method (residual over {})", window.name),
        "wall time of the pull (s)",
        "|sigma_M error| (%)",
    );
    chart.x_log = true;
    chart.hlines.push(HLine { label: format!("{} %", BAND * 100.0), y: BAND * 100.0 });
    let mut series: Vec<(&str, Vec<(f64, f64)>)> = Vec::new();
    let mut data = Vec::new();
    for p in points {
        let e = error(p);
        let seeds: Vec<f64> = p.sigmas.iter().zip(&reference.sigmas).map(|(s, r)| s / r - 1.0).collect();
        let worst = seeds.iter().cloned().fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a });
        let peak_error = p.mean_of(|q| q.traction.peak_force_n) / reference.mean_of(|q| q.traction.peak_force_n) - 1.0;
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
            format!("{:.3}", p.mean),
            format!("{:+.2} %", 100.0 * e),
            format!("{:+.2} %", 100.0 * worst),
            format!("{:+.2} %", 100.0 * peak_error),
            format!("{residual:.3}"),
            format!("{:.1}", p.wall),
            format!("{steps:.0}"),
            inertia_text,
        ]);
        // The reference's own error is zero: no point of the chart.
        if p.method != reference.method {
            let family = p.method.family();
            match series.iter_mut().find(|(n, _)| *n == family) {
                Some((_, s)) => s.push((p.wall, 100.0 * e.abs())),
                None => series.push((family, vec![(p.wall, 100.0 * e.abs())])),
            }
        }
        data.push(json!({"method": p.method.family(), "setting": p.method.setting(), "sigma_m_kpa": p.sigmas,
            "mean_kpa": p.mean, "error": e, "seed_errors": seeds, "peak_error": peak_error, "residual_n": residual,
            "wall_s": p.wall, "steps": steps, "inertial_number": inertia}));
    }
    for (name, points) in series {
        chart.series.push(Series::new(name, points, SeriesStyle::LineAndPoints));
    }
    // Where each method fails: its first setting, from the most accurate, outside the band;
    // and the cheapest setting of any method inside it.
    let mut failures = Vec::new();
    let mut cheapest: Option<&Point> = None;
    for family in ["explicit", "local damping", "mass scaling", "quasi-static"] {
        let members: Vec<&Point> = points.iter().filter(|p| p.method.family() == family).collect();
        let within = members.iter().filter(|p| error(p).abs() <= BAND).min_by(|a, b| a.wall.total_cmp(&b.wall));
        if let Some(w) = within
            && cheapest.is_none_or(|c| w.wall < c.wall)
        {
            cheapest = Some(w);
        }
        failures.push(match members.iter().find(|p| error(p).abs() > BAND) {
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
    let cheapest = format!(
        "{} ({}, {:+.2} %, {:.1} s against {:.0} s)",
        cheapest.method.family(),
        cheapest.method.setting(),
        100.0 * error(cheapest),
        cheapest.wall,
        reference.wall
    );
    Ok(Frontier { table, chart, failures, cheapest, data: json!(data) })
}

fn reference_of(points: &[Point]) -> Result<&Point> {
    Ok(points.iter().find(|p| p.method == Method::Explicit { rate: REFERENCE_RATE }).ok_or("no reference pull")?)
}

pub fn run(ctx: &Context) -> Result<Part> {
    let settings = methods(ctx.full);
    let [judged, longer] = WINDOWS;
    let points = pulls(ctx, &settings, judged)?;
    let longer_points = pulls(ctx, &settings, longer)?;
    let (main, other) = (frontier(&points, judged)?, frontier(&longer_points, longer)?);
    let mut figures = Vec::new();
    for (f, stem, window) in
        [(&main, "speed_accuracy_methods", judged), (&other, "speed_accuracy_methods_100um", longer)]
    {
        figures.push(ctx.figure(
            &f.chart,
            stem,
            format!(
                "sigma_M error against the wall time of the pull, hourglass, pour seeds {POUR_SEEDS:?}, by method; \
                 the residual over {}",
                window.name
            ),
        )?);
    }

    let mut tests = Vec::new();
    let finest = |points: &[Point]| -> Result<usize> {
        Ok(points
            .iter()
            .position(|p| p.method == Method::QuasiStatic { max_increment: 1e-7 })
            .ok_or("no quasi-static pull")?)
    };
    for (points, window) in [(&points, judged), (&longer_points, longer)] {
        let (quasi, reference) = (&points[finest(points)?], reference_of(points)?);
        for (k, (&s, &r)) in quasi.sigmas.iter().zip(&reference.sigmas).enumerate() {
            let name = format!(
                "quasi-static sigma_M (increments <= 0.1 um), pour seed {}, residual over {}",
                POUR_SEEDS[k], window.name
            );
            let against = format!("the explicit pull at {REFERENCE_RATE:e} m/s from the same state, within 3 %");
            let test = Test::relative(name, against, r, s, "kPa", 0.03).against_engine();
            // The scene's reading is judged; the longer one is reported beside it.
            tests.push(if window.suffix == judged.suffix {
                test
            } else {
                Test::compare(test.quantity, test.reference, r, s, "kPa")
            });
        }
        tests.push(Test::holds(
            format!("wall time of the quasi-static pull (increments <= 0.1 um), residual over {}", window.name),
            format!("below the explicit pull's at {REFERENCE_RATE:e} m/s"),
            format!("< {:.0} s", reference.wall),
            format!("{:.0} s ({:.0} % of it)", quasi.wall, 100.0 * quasi.wall / reference.wall),
            quasi.wall < reference.wall,
        ));
    }
    // Mass scaling by s is the inertia of a pull sqrt(s) times faster: beside that pull.
    let mut equivalence = Vec::new();
    for p in points.iter().filter(|p| p.method.family() == "mass scaling") {
        let Some(rate) = p.method.equivalent_rate() else { continue };
        if let Some(q) = points.iter().find(|q| q.method == Method::Explicit { rate }) {
            equivalence.push(format!(
                "{}: {:.3} kPa in {:.1} s, against {:.3} kPa in {:.1} s explicitly at {rate:e} m/s (the same inertia)",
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
    let notes = [
        vec![format!("residual over {}: {}", judged.name, main.failures.join("; "))],
        vec![format!(
            "residual over {}: {}; cheapest within the band: {}",
            longer.name,
            other.failures.join("; "),
            other.cheapest
        )],
        equivalence,
    ]
    .concat();
    Ok(Part {
        summary: format!(
            "cheapest within {}% of sigma_M at {REFERENCE_RATE:e} m/s (residual over {}): {}; {}",
            BAND * 100.0,
            judged.name,
            main.cheapest,
            main.failures.join("; ")
        ),
        method: format!(
            "The frontier of the methods (docs/model.md section 5). On each of pour seeds {POUR_SEEDS:?} the \
             hourglass (Table 1) is bonded, gripped and freed of its walls, and hangs for 10 ms under local \
             damping {HANG_DAMPING}, so that every method starts from the same state at rest; then the upper \
             grip is pulled: explicitly at each rate; explicitly under local damping alpha = 0.7; with the masses \
             scaled (MassScaled, the time step times the square root of the factor); and quasi-statically \
             (increments of at most the given travel, {MIN_INCREMENT:e} m at least). Every pull ends once the \
             force has stood below a quarter of its peak's rise over 10 um of travel (the scene's reading, \
             judged) or over 100 um (reported), the residual force the mean over that travel. Error: the mean \
             sigma_M over the seeds against that of the explicit pull at {REFERENCE_RATE:e} m/s with the same \
             reading; cost: the wall time of the pull's run (bonding, hang, load) as it ran (runs reused from an \
             earlier invocation keep their time; the machine's load varies); the pour, common to all, is left out."
        ),
        tests,
        tables: vec![main.table, other.table],
        figures,
        notes,
        data: json!({"window_10um": main.data, "window_100um": other.data}),
    })
}
