//! `cross-code`: grainbond against LAMMPS 22Jul2025 (GRANULAR + BPM packages) on the same
//! samples, exported by `grainbond::export::lammps`: two bonded beads in pure tension and pure
//! shear (both profiles), and the built-in hourglass sample (`--full`), both codes under the
//! linear-sum criterion (bpm/rotational's break rule) and bpm/rotational's shear arm (grainbond's
//! midpoint contact point), a constant strength, the same packing,
//! bonds, time step, grips and pull rate. Both force curves go through grainbond's own
//! `LoadCurve` (peak, residual, failure rule), so F_M and sigma_M are read the same way.

use super::Context;
use super::hourglass::{self, QUASI_STATIC};
use super::result::{Findings, Table, Test, Verdict, quantity};
use crate::Result;
use crate::lammps_export::{self, Lammps, Pull, Run, Sample};
use grainbond::{LoadCurve, TractionResult, World, run_scene};
use grainbond_bond::Criterion;
use grainbond_geom::ContactPoint;
use grainbond_geom::math::Vector;
use grainbond_io::{Chart, Series, SeriesStyle};
use grainbond_scene::{Diameters, HourglassSpec, LoadEnd, Material, OutputSettings, Scene, Stage};
use serde_json::json;

/// Grip speed of every pull (m/s): the rate the hourglass checks take as quasi-static.
const V: f64 = QUASI_STATIC;
/// Time step of the two-bead pulls (s): single-bond's quick step, a 2e-5 N force step.
const PAIR_DT: f64 = 1e-7;
/// Bead radius of the two-bead pulls (m).
const A: f64 = 2e-3;
/// Tolerances: sigma_M and the peak force, the broken bonds, the single bond.
const TOL_SIGMA: f64 = 0.03;
const TOL_BROKEN: f64 = 0.10;
const TOL_BOND: f64 = 0.03;
/// Bead diameter of the equal-bead hourglass (m): the built-in sample's mean.
const EQUAL_D: f64 = 4e-3;
/// Travel of the curves kept for the figure and the table (m).
const CURVE_KEEP: f64 = 1e-4;

/// One code's pull, read by grainbond's `LoadCurve`.
pub(super) struct Side {
    pub(super) traction: TractionResult,
    /// Stored points (travel m, force N), up to `CURVE_KEEP`.
    curve: Vec<(f64, f64)>,
    broken_before: usize,
    /// Bonds broken in the load stage, to its end.
    broken_in_load: usize,
    /// Travel (m) at which each bond of the pull broke, over the whole run (LAMMPS runs on past
    /// the end of its load stage).
    broken_at: Vec<f64>,
    /// Slope of the rise (N/m), between a fifth and four fifths of the peak.
    pub(super) slope: Option<f64>,
    wall_s: f64,
}

impl Side {
    /// The grip travel (m) of the first bond break and the largest stored force (N) before it
    /// (the curve keeps a point every 10 nm of travel): the end of the elastic branch, before
    /// the fragments of the two codes may part ways. `None` before any break.
    pub(super) fn first_break(&self) -> Option<(f64, f64)> {
        let at = *self.breaks().first()?;
        let force = self.curve.iter().take_while(|p| p.0 < at).map(|p| p.1).reduce(f64::max)?;
        Some((at, force))
    }

    /// The grip travels (m) of the pull's bond breaks, in order.
    pub(super) fn breaks(&self) -> Vec<f64> {
        let mut at = self.broken_at.clone();
        at.sort_by(f64::total_cmp);
        at
    }
}

/// The hourglass material (Table 1, scaled stiffness) with bpm/rotational's bond: the
/// linear-sum criterion and the shear arm at half the bond (the midpoint contact point).
fn bpm_bond(spec: &mut HourglassSpec) {
    spec.bond.criterion = Criterion::LinearSum;
    spec.bond.contact_point = ContactPoint::Midpoint;
}

/// No checkpoints, plots or snapshots.
fn silent() -> OutputSettings {
    OutputSettings {
        vtk_interval: None,
        checkpoint_interval: None,
        final_checkpoint: false,
        plot: false,
        ..Default::default()
    }
}

/// Two touching 4 mm beads of the hourglass material, bonded, the lower held, the upper held
/// then driven along `direction` until the bond has failed.
pub(super) fn pair_scene(direction: Vector) -> Result<Scene> {
    let mut spec = HourglassSpec::default();
    bpm_bond(&mut spec);
    let material = Material {
        density: spec.density,
        contact: spec.contact.clone(),
        bond: Some(spec.bond.clone()),
        bond_strength_file: None,
    };
    let glass = ron::to_string(&material)?;
    let v = V * direction;
    let text = format!(
        r#"Scene(
    name: "cross-code bond pair",
    materials: {{ "glass": {glass} }},
    particles: [Explicit([
        (position: (0.0, 0.0, 0.0), radius: {A:e}, material: "glass"),
        (position: (0.0, 0.0, {:e}), radius: {A:e}, material: "glass"),
    ])],
    gravity: (0.0, 0.0, -9.81),
    time_step: Fixed({PAIR_DT:e}),
    record: (interval: 1.0, probes: []),
    stages: [
        Bond((material: "glass", tolerance: 1e-9)),
        Assign((group: "lower", select: Ids([0]), motion: Some(Fixed))),
        Assign((group: "upper", select: Ids([1]), motion: Some(Fixed))),
        Assign((group: "upper", select: Group("upper"), motion: Some(Driven(({:e}, {:e}, {:e}))))),
        Load((group: "upper", until: Failure(drop_fraction: 0.1, confirm_displacement: 2e-6, max_displacement: 1e-5))),
    ],
    output: (final_checkpoint: false, plot: false),
)"#,
        2.0 * A,
        v.x,
        v.y,
        v.z
    );
    Ok(Scene::from_ron(&text, "cross-code bond pair")?)
}

/// The world of `scene` where its bonds were made and both grips are held: the stages before
/// the first `Run` or driven assignment.
fn export_world(scene: &Scene) -> Result<World> {
    let mut head = scene.clone();
    let end = head
        .stages
        .iter()
        .position(|s| match s {
            Stage::Run(_) | Stage::Load(_) => true,
            Stage::Assign(a) => matches!(a.motion, Some(grainbond_scene::MotionSpec::Driven(_))),
            _ => false,
        })
        .ok_or("the scene never runs or drives a grip")?;
    head.stages.truncate(end);
    head.output = silent();
    Ok(run_scene(&head, None)?.world)
}

/// The `Failure` end of `scene`'s load stage, its section diameter.
fn load_end(scene: &Scene) -> Result<(LoadEnd, Option<f64>)> {
    scene
        .stages
        .iter()
        .find_map(|s| match s {
            Stage::Load(l) => Some((l.until.clone(), l.section_diameter)),
            _ => None,
        })
        .ok_or_else(|| "the scene has no load stage".into())
}

/// LAMMPS's points through grainbond's `LoadCurve`, stopped where grainbond's load stage would.
fn lammps_side(sample: &Sample, run: &Run, until: &LoadEnd, diameter: Option<f64>) -> Result<Side> {
    let drop = match until {
        LoadEnd::Failure { drop_fraction, .. } => Some(*drop_fraction),
        _ => None,
    };
    let mut curve = LoadCurve::default();
    let mut last = 0;
    for (k, p) in run.points.iter().enumerate() {
        let time = p.travel / V;
        curve.push(p.travel, time, p.force, drop);
        last = k;
        if curve.finished(until, p.travel, time) {
            break;
        }
    }
    let start = run.points.first().ok_or("LAMMPS gave no point")?.bonds;
    let traction = curve.result("driven", diameter, until, None);
    Ok(Side {
        slope: slope(&curve.displacement, &curve.force, &traction),
        curve: kept(&curve.displacement, &curve.force),
        traction,
        broken_before: sample.bonds.len().saturating_sub(start),
        broken_in_load: start.saturating_sub(run.points[last].bonds),
        broken_at: run
            .points
            .windows(2)
            .flat_map(|w| std::iter::repeat_n(w[1].travel, w[0].bonds.saturating_sub(w[1].bonds)))
            .collect(),
        wall_s: run.wall_s,
    })
}

fn kept(d: &[f64], f: &[f64]) -> Vec<(f64, f64)> {
    d.iter().zip(f).take_while(|(d, _)| **d <= CURVE_KEEP).map(|(d, f)| (*d, *f)).collect()
}

/// Least-squares slope of the force against travel before the peak, where the rise above the
/// first force lies between 20 % and 80 % of the peak's.
fn slope(d: &[f64], f: &[f64], t: &TractionResult) -> Option<f64> {
    let base = *f.first()?;
    let rise = t.peak_force_n - base;
    let points: Vec<(f64, f64)> = d
        .iter()
        .zip(f)
        .filter(|(x, y)| **x <= t.displacement_at_peak_m && (**y - base) >= 0.2 * rise && (**y - base) <= 0.8 * rise)
        .map(|(x, y)| (*x, *y))
        .collect();
    let n = points.len() as f64;
    if n < 3.0 {
        return None;
    }
    let (mx, my) = (points.iter().map(|p| p.0).sum::<f64>() / n, points.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The force of `curve` at travel `d`, linear between stored points.
fn force_at(curve: &[(f64, f64)], d: f64) -> Option<f64> {
    let k = curve.iter().position(|p| p.0 >= d)?;
    if k == 0 {
        return Some(curve[0].1);
    }
    let ((d0, f0), (d1, f1)) = (curve[k - 1], curve[k]);
    Some(f0 + (f1 - f0) * (d - d0) / (d1 - d0).max(f64::MIN_POSITIVE))
}

/// A pull of two bonded beads in both codes.
fn pair(ctx: &Context, lammps: &Lammps, name: &str, direction: Vector) -> Result<(Side, Side, Sample)> {
    pull_both(ctx, lammps, &format!("pair-{name}"), &pair_scene(direction)?, direction)
}

/// The pull of `scene` (bonds, then grips `lower` and `upper` held, then `upper` driven along
/// `direction` by a load stage) in both codes, LAMMPS's run in the folder `name`.
pub(super) fn pull_both(
    ctx: &Context,
    lammps: &Lammps,
    name: &str,
    scene: &Scene,
    direction: Vector,
) -> Result<(Side, Side, Sample)> {
    ctx.progress(format!("{name}: grainbond"));
    let (until, diameter) = load_end(scene)?;
    let world = export_world(scene)?;
    let margin = 1e-3;
    let sample = lammps_export::export(&world, &scene.materials["glass"].contact, ["lower", "upper"], margin)?;
    let outcome = run_scene(scene, None)?;
    let traction = outcome.summary.traction.first().ok_or("no load stage result")?.clone();
    let curve = outcome.curves.first().ok_or("no load curve")?;
    let broken: Vec<f64> =
        outcome.world.bonds.as_ref().map_or(Vec::new(), |b| b.broken.iter().map(|x| x.time * V).collect());
    let grainbond = Side {
        slope: slope(&curve.displacement, &curve.force, &traction),
        curve: kept(&curve.displacement, &curve.force),
        traction,
        broken_before: 0,
        broken_in_load: broken.len(),
        broken_at: broken,
        wall_s: outcome.summary.wall_time_s,
    };
    ctx.progress(format!("{name}: LAMMPS"));
    let steps = (max_travel(&until) / (V * sample.dt)).ceil() as u64 + 1;
    let pull = Pull { relax_steps: 0, steps, speed: V, direction: [direction.x, direction.y, direction.z] };
    let run = lammps.run(&sample, &pull, &ctx.out.join("runs").join(ctx.check_name()).join(name))?;
    Ok((grainbond, lammps_side(&sample, &run, &until, diameter)?, sample))
}

fn max_travel(until: &LoadEnd) -> f64 {
    match until {
        LoadEnd::Failure { max_displacement, .. } | LoadEnd::Displacement(max_displacement) => *max_displacement,
        LoadEnd::Time(t) => t * V,
    }
}

/// The hourglass of `diameters` in both codes: grainbond's pull of pour seed 1, and LAMMPS on the
/// world of that pull where its bonds were made. The built-in beads pull from the packing the
/// other hourglass checks share; other beads run their scene whole, pour included.
fn sample_pull(ctx: &Context, lammps: &Lammps, diameters: Diameters, label: &str) -> Result<Hourglass> {
    let mut spec = HourglassSpec { pull_velocity: V, diameters, ..HourglassSpec::default() };
    bpm_bond(&mut spec);
    let scene = if spec.diameters == HourglassSpec::default().diameters {
        hourglass::with_load_end(
            hourglass::pull_scene(&spec, &*hourglass::packing(ctx, &spec)?)?,
            hourglass::unparted_end(V),
        )
    } else {
        let mut whole = hourglass::with_load_end(spec.scene(), hourglass::unparted_end(V));
        whole.output = hourglass::quiet_output();
        whole
    };
    let (until, diameter) = load_end(&scene)?;
    let p = hourglass::shared_pull(ctx, &pull_label(label, &spec), &scene)?;
    let world = export_world(&scene)?;
    let material = scene.material_names().first().map(|s| s.to_string()).ok_or("no material")?;
    // A centimetre of box beyond the beads; the box grows with beads that fall off (boundary m).
    let sample = lammps_export::export(&world, &scene.materials[&material].contact, ["lower", "upper"], 1e-2)?;
    let relax_steps = ((p.load_start_s - world.time) / world.dt).round() as u64;
    let steps = (max_travel(&until) / (V * world.dt)).ceil() as u64 + 1;
    ctx.progress(format!(
        "hourglass ({label}) in LAMMPS: {} beads, {} bonds, {relax_steps} steps held, then {steps} pulling (about \
         half a minute)",
        sample.atoms,
        sample.bonds.len()
    ));
    let pull = Pull { relax_steps, steps, speed: V, direction: [0.0, 0.0, 1.0] };
    let run =
        lammps.run(&sample, &pull, &ctx.out.join("runs").join(ctx.check_name()).join(format!("hourglass-{label}")))?;
    let lammps = lammps_side(&sample, &run, &until, diameter)?;
    let (d, f): (Vec<f64>, Vec<f64>) = p.curve.iter().copied().unzip();
    let grainbond = Side {
        slope: slope(&d, &f, &p.traction),
        curve: p.curve.clone(),
        traction: p.traction.clone(),
        broken_before: p.broken_before_load,
        broken_in_load: (p.broken.total() as usize).saturating_sub(p.broken_before_load),
        broken_at: broken_travels(ctx, &scene, p.load_start_s)?,
        wall_s: p.wall_s,
    };
    Ok(Hourglass { grainbond, lammps, sample, pull, loop_s: run.loop_s, until, diameter })
}

/// The hourglass in both codes.
struct Hourglass {
    grainbond: Side,
    lammps: Side,
    sample: Sample,
    /// How LAMMPS pulled it.
    pull: Pull,
    /// LAMMPS's loop time (s).
    loop_s: f64,
    /// The load stage's end and section diameter.
    until: LoadEnd,
    diameter: Option<f64>,
}

/// Pull steps of the contact-stiffness probes: 17 um of travel, past every peak seen here.
const PROBE_STEPS: u64 = 3000;

/// LAMMPS's peak force on the export of `h` with the contacts' `Kn` at grainbond's smallest and
/// largest pair value: how much the one-`Kn` contact of gran/hooke/history can matter.
fn contact_probe(ctx: &Context, lammps: &Lammps, h: &Hourglass) -> Result<[f64; 2]> {
    let mut peaks = [0.0; 2];
    for (k, (name, kn)) in
        [("min", h.sample.contact.kn_range[0]), ("max", h.sample.contact.kn_range[1])].into_iter().enumerate()
    {
        ctx.progress(format!("hourglass in LAMMPS with the contact Kn = {kn:.4e} N/m ({name} of the pairs)"));
        let sample = h.sample.with_contact(h.sample.contact.with_kn(kn));
        let pull = Pull { steps: PROBE_STEPS, ..h.pull };
        let dir = ctx.out.join("runs").join(ctx.check_name()).join(format!("hourglass-kn-{name}"));
        let side = lammps_side(&sample, &lammps.run(&sample, &pull, &dir)?, &h.until, h.diameter)?;
        peaks[k] = side.traction.peak_force_n;
    }
    Ok(peaks)
}

/// The travels (m) at which the bonds of grainbond's pull of `scene` broke in its load stage,
/// from the `broken_bonds.csv` of its run folder (`hourglass::shared_pull`'s).
fn broken_travels(ctx: &Context, scene: &Scene, load_start: f64) -> Result<Vec<f64>> {
    let name = format!("{:016x}", super::cache::fnv1a(&serde_json::to_vec(scene)?));
    let path = ctx.out.join("runs").join("shared").join(name).join("broken_bonds.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let column = lines
        .next()
        .and_then(|h| h.split(',').position(|c| c == "time_s"))
        .ok_or_else(|| format!("{}: no time_s column", path.display()))?;
    let mut travels = Vec::new();
    for line in lines {
        let time: f64 = line
            .split(',')
            .nth(column)
            .and_then(|t| t.parse().ok())
            .ok_or_else(|| format!("{}: unreadable line `{line}`", path.display()))?;
        if time > load_start {
            travels.push((time - load_start) * V);
        }
    }
    Ok(travels)
}

/// Bonds of `s` broken by travel `d`.
/// grainbond's pull `g` against LAMMPS's `l` on one sample (`reference` names it): sigma_M, the
/// peak and the broken bonds, within their tolerances where `judged`, else measured.
fn compare_pulls(sample: &str, reference: &str, g: &Side, l: &Side, judged: bool) -> Result<Vec<Test>> {
    let test = |quantity: String, (expected, measured): (f64, f64), unit: &str, tolerance: f64| match judged {
        true => Test::relative(quantity, reference, expected, measured, unit, tolerance),
        false => Test::compare(quantity, reference, expected, measured, unit),
    };
    // Counted to the same travel, the end of the shorter load stage: the stages end by the
    // same rule on curves that ring differently after the failure, and bonds keep breaking
    // slowly in the fragments (both counts to each stage's own end are reported too).
    let common = g.traction.displacement_m.min(l.traction.displacement_m);
    Ok(vec![
        test(format!("{sample}: sigma_M"), (sigma(l)?, sigma(g)?), "kPa", TOL_SIGMA),
        test(format!("{sample}: peak force"), (l.traction.peak_force_n, g.traction.peak_force_n), "N", TOL_SIGMA),
        test(
            format!("{sample}: bonds broken in the pull, to {:.1} um of travel (the shorter load stage)", common * 1e6),
            (broken_by(l, common) as f64, broken_by(g, common) as f64),
            "",
            TOL_BROKEN,
        ),
        Test::compare(
            format!("{sample}: bonds broken in the pull, each to the end of its own load stage"),
            format!(
                "{reference} (grainbond's stage ended at {:.1} um, LAMMPS's at {:.1} um)",
                g.traction.displacement_m * 1e6,
                l.traction.displacement_m * 1e6
            ),
            l.broken_in_load as f64,
            g.broken_in_load as f64,
            "",
        ),
    ])
}

/// grainbond's pull of the built-in hourglass with bpm/rotational's break rule but its own
/// default contact point (the corrected radii): what the shear arm alone moves against LAMMPS.
fn corrected_radii_pull(ctx: &Context) -> Result<TractionResult> {
    let mut spec = HourglassSpec { pull_velocity: V, ..HourglassSpec::default() };
    bpm_bond(&mut spec);
    spec.bond.contact_point = ContactPoint::CorrectedRadii;
    let scene = hourglass::with_load_end(
        hourglass::pull_scene(&spec, &*hourglass::packing(ctx, &spec)?)?,
        hourglass::unparted_end(V),
    );
    Ok(hourglass::shared_pull(ctx, &pull_label("built-in", &spec), &scene)?.traction.clone())
}

/// The name a pull of `spec` is shared under: the sample, its seed, and the bond's criterion and
/// contact point, so that pulls of other bonds never share a run.
fn pull_label(sample: &str, spec: &HourglassSpec) -> String {
    let bond = &spec.bond;
    format!("{sample}-seed{}-{:?}-{:?}-{}", spec.seed, bond.criterion, bond.contact_point, hourglass::rate_label(V))
}

/// The pull's sigma_M (kPa).
fn sigma(s: &Side) -> Result<f64> {
    Ok(s.traction.sigma_m_kpa.ok_or("the load stage has no section diameter")?)
}

fn broken_by(s: &Side, d: f64) -> usize {
    s.broken_at.iter().filter(|x| **x <= d).count()
}

fn side_row(label: &str, s: &Side) -> Vec<String> {
    let t = &s.traction;
    vec![
        label.into(),
        format!("{:.4}", t.peak_force_n),
        format!("{:.4}", t.residual_force_n),
        format!("{:.4}", t.strength_force_n),
        t.sigma_m_kpa.map_or("-".into(), |x| format!("{x:.3}")),
        format!("{:.3}", t.displacement_at_peak_m * 1e6),
        s.slope.map_or("-".into(), |k| quantity(k, "N/m")),
        format!("{}", s.broken_before),
        format!("{}", s.broken_in_load),
        format!("{:.1}", t.displacement_m * 1e6),
        if t.failed { "yes".into() } else { "no (travel limit)".into() },
        format!("{:.1}", s.wall_s),
    ]
}

const SIDE_HEADER: [&str; 12] = [
    "run",
    "peak (N)",
    "residual (N)",
    "F_M (N)",
    "sigma_M (kPa)",
    "travel at peak (um)",
    "slope (20-80 % of the rise)",
    "bonds broken before the pull",
    "bonds broken in the pull",
    "travel (um)",
    "failure confirmed",
    "wall (s)",
];

/// Both curves and broken-bond counts: eight travels up to twice the later peak, six more to
/// the end of the longer load stage.
fn curve_table(caption: String, g: &Side, l: &Side) -> Table {
    let mut table = Table::new(
        caption,
        &["travel (um)", "grainbond F (N)", "LAMMPS F (N)", "difference", "grainbond broken", "LAMMPS broken"],
    );
    let near = 2.0 * g.traction.displacement_at_peak_m.max(l.traction.displacement_at_peak_m);
    let end = g.traction.displacement_m.max(l.traction.displacement_m).min(CURVE_KEEP).max(near);
    let travels = (0..=8).map(|k| near * k as f64 / 8.0).chain((1..=6).map(|k| near + (end - near) * k as f64 / 6.0));
    for d in travels {
        let (a, b) = (force_at(&g.curve, d), force_at(&l.curve, d));
        let cell = |x: Option<f64>| x.map_or("-".into(), |x| format!("{x:.4}"));
        let diff = match (a, b) {
            (Some(a), Some(b)) => format!("{:+.4} N", a - b),
            _ => "-".into(),
        };
        let count = |s: &Side| if d <= s.traction.displacement_m { format!("{}", broken_by(s, d)) } else { "-".into() };
        table.row(vec![format!("{:.2}", d * 1e6), cell(a), cell(b), diff, count(g), format!("{}", broken_by(l, d))]);
    }
    table
}

/// `s`'s curve to travel `until` (m), in microns.
fn series(name: &str, s: &Side, until: f64) -> Series {
    let points = s.curve.iter().take_while(|(d, _)| *d <= until).map(|(d, f)| (d * 1e6, *f)).collect();
    Series::new(name, points, SeriesStyle::Line)
}

/// The LAMMPS constants of an export, as ranges over the bonds.
fn mapping_table(sample: &Sample) -> Table {
    let c = &sample.contact;
    let k = &sample.bonds;
    let range = |f: fn(&lammps_export::BondCoefficients) -> f64| {
        let (lo, hi) = k.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
        format!("{} to {}", quantity(lo, ""), quantity(hi, ""))
    };
    let mut mapping = Table::new("The LAMMPS constants of the built-in sample's export", &["constant", "value"]);
    for (name, value) in [
        ("bond types (one a bond)", format!("{}", k.len())),
        ("Kr = k_n^b (N/m)", range(|b| b.kr)),
        ("Ks = k_s^b (N/m)", range(|b| b.ks)),
        ("Kb = a_ij a'_ij k_r^b (N m/rad)", range(|b| b.kb)),
        ("Kt = a_ij^2 k_o^b (N m/rad)", range(|b| b.kt)),
        ("Fcr, Fcs (N)", format!("{}, {}", range(|b| b.fcr), range(|b| b.fcs))),
        ("Tcb, Tct (N m)", format!("{}, {}", range(|b| b.tcb), range(|b| b.tct))),
        (
            "contact Kn = Kt (N/m): grainbond's at the mean bonded pair factor",
            format!("{}, {} (factor {} m)", quantity(c.kn, ""), quantity(c.kt, ""), quantity(c.pair_factor, "")),
        ),
        (
            "contact gamma_n (1/s) from e at the mean reduced mass, mu",
            format!("{} ({} kg), {}", quantity(c.gamma_n, ""), quantity(c.reduced_mass, ""), c.mu),
        ),
        ("grips: held, driven atoms", format!("{}, {}", sample.grips[0], sample.grips[1])),
    ] {
        mapping.row(vec![name.into(), value]);
    }
    mapping
}

pub(super) fn unavailable() -> Findings {
    Findings {
        title: "grainbond against LAMMPS".into(),
        summary: "LAMMPS is not installed: nothing compared".into(),
        method: String::new(),
        tests: vec![Test::holds(
            "LAMMPS available",
            "benches/lammps/run.sh installs LAMMPS 22Jul2025 (GRANULAR + BPM) into \
             ~/.cache/grainbond-peers/lammps-venv ($LAMMPS_VENV to use another venv)",
            "an lmp binary in the venv",
            "none found: run benches/lammps/run.sh 2 2 2 1 10 once to install it",
            false,
        )],
        tables: Vec::new(),
        figures: Vec::new(),
        notes: Vec::new(),
        data: serde_json::Value::Null,
    }
}

pub fn run(ctx: &Context) -> Result<Findings> {
    let Some(lammps) = Lammps::locate()? else {
        return Ok(unavailable());
    };
    let reference = |what: &str| {
        format!(
            "LAMMPS 22Jul2025 ({}) on the export: gran/hooke/history + bpm/rotational, linear sum, {what}",
            lammps.exe().display()
        )
    };
    // That LAMMPS is there is a precondition, not a verdict: only its absence is a test (FAIL).
    let mut tests = Vec::new();
    let mut tables = Vec::new();
    let mut figures = Vec::new();
    let mut data = serde_json::Map::new();

    let mut pairs = Table::new(
        format!("Two bonded 4 mm beads, lower held, upper driven at {V:e} m/s, dt = {PAIR_DT:e} s"),
        &SIDE_HEADER,
    );
    let mut chart = Chart::new("One bond, grainbond against LAMMPS", "grip travel (um)", "pulling force (N)");
    for (name, direction) in [("tension", Vector::z()), ("shear", Vector::x())] {
        let (g, l, sample) = pair(ctx, &lammps, name, direction)?;
        let what = format!("two beads in pure {name}, dt = {PAIR_DT:e} s, v = {V:e} m/s");
        tests.push(Test::relative(
            format!("{name}: break force F_M"),
            reference(&what),
            l.traction.strength_force_n,
            g.traction.strength_force_n,
            "N",
            TOL_BOND,
        ));
        if let (Some(kg), Some(kl)) = (g.slope, l.slope) {
            tests.push(Test::relative(
                format!("{name}: stiffness (slope of the rise)"),
                reference(&what),
                kl,
                kg,
                "N/m",
                TOL_BOND,
            ));
        }
        pairs.row(side_row(&format!("{name}, grainbond"), &g));
        pairs.row(side_row(&format!("{name}, LAMMPS"), &l));
        chart.series.push(series(&format!("{name}, grainbond"), &g, CURVE_KEEP));
        chart.series.push(series(&format!("{name}, LAMMPS"), &l, CURVE_KEEP));
        data.insert(
            name.into(),
            json!({"grainbond": g.traction, "lammps": l.traction, "bond": sample.bonds.first(),
            "slope_n_m": {"grainbond": g.slope, "lammps": l.slope}}),
        );
    }
    tables.push(pairs);
    figures.push(ctx.figure(&chart, "cross_code_bond", "One bond in tension and in shear, grainbond and LAMMPS")?);

    let mut notes = vec![
        "bpm/rotational's bonds are total-rotation springs (the relative orientation of the two beads, Wang & Mora \
         2009); grainbond's are incremental (xi += v dt, rotated into the present geometry). They agree to first order \
         in the rotations."
            .into(),
        "bpm/rotational puts the shear arm at half the bond length on both beads (Fsp = -Ks r theta/2, Ts = r Fs/2 \
         in bond_bpm_rotational.cpp); grainbond's default puts it at the corrected radii a'_i, a'_j (docs/model.md 2 \
         and 4), which differ for unequal beads. The bonds here take grainbond's `contact_point: Midpoint`, the same \
         arm (the export refuses any other); the built-in sample is also pulled with the default, to show what the \
         arm alone moves."
            .into(),
        "gran/hooke/history has one Kn, Kt and gamma_n: contacts get grainbond's values at the mean bonded pair, where \
         grainbond scales them pair by pair (k = 4 k a_i a_j/(a_i + a_j), gamma_n from e = 0.3 and the pair's mass). \
         Bonded pairs have no contact in either code; contacts act only between beads that touch anew or whose bond \
         broke."
            .into(),
    ];
    if ctx.full {
        let built_in = sample_pull(ctx, &lammps, HourglassSpec::default().diameters, "built-in")?;
        let (g, l, sample) = (&built_in.grainbond, &built_in.lammps, &built_in.sample);
        let what = format!(
            "the hourglass of pour seed 1 ({} beads of 3.2-4.8 mm, {} bonds, C = 0.42 N constant), v = {V:e} m/s, dt \
             = {:e} s, same F_M rule",
            sample.atoms,
            sample.bonds.len(),
            sample.dt
        );
        tests.extend(compare_pulls("hourglass", &reference(&what), g, l, true)?);
        let corrected = corrected_radii_pull(ctx)?;
        let with_default = format!("{what}; grainbond's bonds with their default contact point, the corrected radii");
        for (quantity, lammps_value, grainbond_value, unit) in [
            ("sigma_M", sigma(l)?, corrected.sigma_m_kpa.ok_or("the load stage has no section diameter")?, "kPa"),
            ("peak force", l.traction.peak_force_n, corrected.peak_force_n, "N"),
        ] {
            tests.push(Test::compare(
                format!("hourglass, grainbond's shear arm at the corrected radii: {quantity}"),
                reference(&with_default),
                lammps_value,
                grainbond_value,
                unit,
            ));
        }
        let [low, high] = contact_probe(ctx, &lammps, &built_in)?;
        for (name, peak, kn) in
            [("smallest", low, sample.contact.kn_range[0]), ("largest", high, sample.contact.kn_range[1])]
        {
            tests.push(Test::compare(
                format!("LAMMPS's peak force with the contact Kn at grainbond's {name} pair value, {kn:.4e} N/m"),
                format!("LAMMPS at the mean pair value {:.4e} N/m (the export's)", sample.contact.kn),
                l.traction.peak_force_n,
                peak,
                "N",
            ));
        }
        tests.push(Test::compare(
            "hourglass: travel at the peak",
            reference(&what),
            l.traction.displacement_at_peak_m,
            g.traction.displacement_at_peak_m,
            "m",
        ));
        // The same with equal beads, where the two contact points coincide.
        let equal = sample_pull(ctx, &lammps, Diameters::Constant(EQUAL_D), "equal-beads")?;
        let what_equal = format!(
            "the hourglass of {} equal {} mm beads (pour seed 1, {} bonds), otherwise the same",
            equal.sample.atoms,
            EQUAL_D * 1e3,
            equal.sample.bonds.len()
        );
        let (ge, le) = (&equal.grainbond, &equal.lammps);
        tests.extend(compare_pulls("equal beads", &reference(&what_equal), ge, le, false)?);
        let mut table = Table::new(format!("The hourglass, {what}; and with equal beads"), &SIDE_HEADER);
        table.row(side_row("grainbond", g));
        table.row(side_row(&format!("LAMMPS (loop {:.0} s)", built_in.loop_s), l));
        table.row(side_row("equal beads, grainbond", ge));
        table.row(side_row(&format!("equal beads, LAMMPS (loop {:.0} s)", equal.loop_s), le));
        tables.push(table);
        tables.push(curve_table("The hourglass's pulling force at the same travels".into(), g, l));
        tables.push(curve_table("The same with equal beads".into(), ge, le));
        tables.push(mapping_table(sample));
        for (stem, beads, g, l) in
            [("cross_code_hourglass", "3.2-4.8 mm beads", g, l), ("cross_code_equal_beads", "equal 4 mm beads", ge, le)]
        {
            // The peak and the failure; after it both curves ring about the residual.
            let until = 3.0 * g.traction.displacement_at_peak_m.max(l.traction.displacement_at_peak_m);
            let mut chart = Chart::new(
                format!("Hourglass traction test, {beads}: grainbond against LAMMPS"),
                "upper grip travel (um)",
                "pulling force F_z (N)",
            );
            chart.series.push(series("grainbond", g, until));
            chart.series.push(series("LAMMPS", l, until));
            figures.push(ctx.figure(
                &chart,
                stem,
                format!(
                    "Pulling force against grip travel to three times the later peak's travel, {beads}, pour seed 1, \
                     linear sum, {V:e} m/s, both codes"
                ),
            )?);
        }
        let part = |g: &Side, l: &Side| {
            let peak = g.traction.peak_force_n;
            g.curve
                .iter()
                .find(|(d, f)| force_at(&l.curve, *d).is_some_and(|x| (x - f).abs() > 0.01 * peak))
                .map(|p| p.0)
        };
        let um = |d: Option<f64>| d.map_or("nowhere".into(), |d| format!("at {:.2} um", d * 1e6));
        notes.push(format!(
            "With the same shear arm the built-in sample's peaks agree to {:+.2} % (with grainbond's default arm, the \
             corrected radii, {:+.2} %). The curves part by more than 1 % of the peak {} of travel, and already differ \
             at rest after the 10 ms relaxation ({:.4} N in grainbond, {:.4} N in LAMMPS). With equal beads, where \
             the two contact points coincide, the peaks agree to {:+.3} % and the curves part {}, after the first \
             bonds broke.",
            100.0 * (g.traction.peak_force_n / l.traction.peak_force_n - 1.0),
            100.0 * (corrected.peak_force_n / l.traction.peak_force_n - 1.0),
            um(part(g, l)),
            g.curve.first().map_or(f64::NAN, |p| p.1),
            l.curve.first().map_or(f64::NAN, |p| p.1),
            100.0 * (ge.traction.peak_force_n / le.traction.peak_force_n - 1.0),
            um(part(ge, le)),
        ));
        notes.push(format!(
            "The one-Kn contact of LAMMPS moves its peak little: by {:+.2} % and {:+.2} % when its \
             one Kn = Kt (and gamma_n with them) take grainbond's smallest and largest pair value, {:.4e} and \
             {:.4e} N/m, instead of the mean bonded pair's {:.4e} N/m.",
            100.0 * (low / l.traction.peak_force_n - 1.0),
            100.0 * (high / l.traction.peak_force_n - 1.0),
            sample.contact.kn_range[0],
            sample.contact.kn_range[1],
            sample.contact.kn,
        ));
        notes.push(format!(
            "sigma_M also takes the residual: the mean force after the failure, from where the force last stood above \
             a quarter of the peak's rise to the end of the load stage. After the failure the fragments move \
             differently in the two codes (with equal beads too), so the stages end at different travels ({:.1} um in \
             grainbond, {:.1} um in LAMMPS; equal beads {:.1} and {:.1} um) over different means ({:.3} and {:.3} N; \
             {:.3} and {:.3} N): sigma_M differs by {:+.2} % with equal beads, whose peaks agree. The broken bonds are \
             compared to the same travel for that reason; bonds keep breaking slowly in the fragments (LAMMPS, run on \
             to {:.0} um, ends at {} broken).",
            g.traction.displacement_m * 1e6,
            l.traction.displacement_m * 1e6,
            ge.traction.displacement_m * 1e6,
            le.traction.displacement_m * 1e6,
            g.traction.residual_force_n,
            l.traction.residual_force_n,
            ge.traction.residual_force_n,
            le.traction.residual_force_n,
            100.0 * (sigma(ge)? / sigma(le)? - 1.0),
            built_in.pull.steps as f64 * V * sample.dt * 1e6,
            l.broken_at.len(),
        ));
        for (name, h) in [("hourglass", &built_in), ("equal_beads", &equal)] {
            data.insert(
                name.into(),
                json!({"grainbond": h.grainbond.traction, "lammps": h.lammps.traction,
                "broken_before_and_in_pull": {"grainbond": [h.grainbond.broken_before, h.grainbond.broken_in_load],
                "lammps": [h.lammps.broken_before, h.lammps.broken_in_load]}, "contact": h.sample.contact,
                "bonds": h.sample.bonds.len(), "lammps_loop_s": h.loop_s}),
            );
        }
    } else {
        notes.push(
            "The hourglass comparison runs with `--full` (about three minutes: two pours, two grainbond pulls, two \
             LAMMPS runs)."
                .into(),
        );
    }
    let failed = tests.iter().filter(|t| t.verdict == Verdict::Fail).count();
    Ok(Findings {
        title: "grainbond against LAMMPS".into(),
        summary: format!("{} of {} cross-code quantities within tolerance", tests.len() - failed, tests.len()),
        method: format!(
            "The same samples in both codes. grainbond runs its scene; `grainbond::export::lammps` writes the world \
             where the bonds were made (both grips held) as a LAMMPS data file (atom_style bpm/sphere, one bond type \
             a bond) and `data/lammps/pull.in` holds the grips for the scene's relaxation, then moves the driven grip \
             at {V:e} m/s (fix move) with the same time step, printing the pulling force (-sum of the forces on the \
             grip + its weight) and the intact bonds every step. Both force curves go through grainbond's LoadCurve: \
             peak, residual, F_M = peak - residual, sigma_M = F_M/(pi/4 D^2), the load stage's failure rule. Mapping: \
             Kr = k_n^b, Ks = k_s^b, Kb = a_ij a'_ij k_r^b, Kt = a_ij^2 k_o^b, Fcr = C_n, Fcs = C_s, Tcb = C_r, \
             Tct = C_o, no damping, smooth no; bpm/rotational breaks when Fr/Fcr + |Fs|/Fcs + |Tb|/Tcb + |Tt|/Tct >= \
             1, grainbond's LinearSum; the shear arm half the bond on both beads, grainbond's contact_point \
             Midpoint. Tolerances: sigma_M and the peak {:.0} %, broken bonds {:.0} %, one bond \
             {:.0} %.",
            100.0 * TOL_SIGMA,
            100.0 * TOL_BROKEN,
            100.0 * TOL_BOND
        ),
        tests,
        tables,
        figures,
        notes,
        data: serde_json::Value::Object(data),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slope_of_a_ramp_is_its_stiffness() {
        let d: Vec<f64> = (0..100).map(|k| k as f64 * 1e-8).collect();
        let f: Vec<f64> = d.iter().map(|x| 1e-3 + 2e5 * x).collect();
        let t = TractionResult {
            group: "g".into(),
            method: String::new(),
            peak_force_n: *f.last().unwrap(),
            displacement_at_peak_m: *d.last().unwrap(),
            residual_force_n: 0.0,
            strength_force_n: 0.0,
            sigma_m_kpa: None,
            displacement_m: 1e-6,
            failed: false,
            inertial_number: None,
            hanging_weight_n: None,
        };
        assert!((slope(&d, &f, &t).unwrap() / 2e5 - 1.0).abs() < 1e-9);
        let curve: Vec<(f64, f64)> = d.iter().copied().zip(f.iter().copied()).collect();
        assert!((force_at(&curve, 0.5e-8).unwrap() - (1e-3 + 1e-3)).abs() < 1e-12);
        assert!(force_at(&curve, 1.0).is_none());
    }
}
