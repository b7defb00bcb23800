//! Softening bonds in the hourglass: sigma_M, the peak and the post-peak against the fracture
//! energy, in units of `E_0 = C^2/(2 k_n^b)`, the elastic energy of a bond between two mean
//! beads at its tensile strength (4.3e-7 J for Table 1). Same packing, same quasi-static pull.

use super::outputs::{PostPeak, broken_damage, load_curve, post_peak, same_file};
use super::pull::{Pulled, pull};
use super::{Part, run_dir};
use crate::Result;
use crate::validate::Context;
use crate::validate::hourglass::{
    EXPERIMENT_KPA, POUR_SEEDS, Packing, QUASI_STATIC, QUASI_STATIC_TOLERANCE, describe, packing, pull_scene,
    with_load_end,
};
use crate::validate::math::mean_sd;
use crate::validate::result::Test;
use grainbond_bond::{Damage, FractureEnergy, Softening, SofteningBranch, ThresholdSpec};
use grainbond_scene::{HourglassSpec, Scene, failure_end};
use serde_json::json;

mod report;

/// The pull rate (m/s): the validation's quasi-static rate.
const RATE: f64 = QUASI_STATIC;
/// The travel limit (m): twenty times what the brittle sample needs to fail at `RATE` (about
/// 30 um), room for the longest softening branch run (at 50 E_0 a bond breaks after 100 um of
/// stretch in tension; at 20 E_0 the sample failed after 80 um).
pub const TRAVEL: f64 = 6e-4;
/// The failure rule's drop fraction (`failure_end`), for the post-peak travel.
const DROP: f64 = 0.25;

/// `G_f/E_0` of the runs besides `G_f = 0`.
fn ratios(full: bool) -> Vec<f64> {
    if full { vec![2.0, 5.0, 10.0, 20.0, 50.0] } else { vec![2.0, 5.0, 10.0, 20.0] }
}

/// The branches run (a pull takes a few seconds: both on either profile).
const BRANCHES: [SofteningBranch; 2] = [SofteningBranch::Linear, SofteningBranch::Exponential];

/// `E_0 = C_n^2/(2 k_n^b)` (J) of a bond between two beads of the mean diameter, whose normal
/// stiffness is `k_n d_mean` (scaled reading, docs/model.md section 4, Stiffness).
pub fn elastic_energy_at_strength(spec: &HourglassSpec) -> Result<f64> {
    let ThresholdSpec::FromStrength { strength, .. } = spec.bond.thresholds else {
        return Err("the hourglass's thresholds are no longer FromStrength".into());
    };
    Ok(strength * strength / (2.0 * spec.bond.k_n * spec.diameters.mean()))
}

/// The softening law of `G_f` (J) on `branch`.
pub fn softening(g_f: f64, branch: SofteningBranch) -> Damage {
    Damage::Softening(Softening { fracture_energy: FractureEnergy::PerBond(g_f), branch })
}

/// `spec`'s pull from `packing` with bonds of `damage`, ending on failure or after [`TRAVEL`].
pub fn scene(spec: &HourglassSpec, damage: Damage, packing: &Packing) -> Result<Scene> {
    let mut spec = spec.clone();
    spec.bond.damage = damage;
    Ok(with_load_end(pull_scene(&spec, packing)?, failure_end(TRAVEL, None)))
}

/// One pull and what the check reads from its files.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Run {
    pub seed: u64,
    pub label: String,
    /// `None` for the brittle bond.
    pub branch: Option<String>,
    /// `G_f/E_0`.
    pub ratio: f64,
    pub sigma_kpa: f64,
    pub pull: Pulled,
    pub post: PostPeak,
    /// The damage of the bonds broken in the load stage before they broke.
    pub damage: Vec<f64>,
    /// The force-travel curve of the load stage (m, N), from `series.csv`.
    #[serde(skip)]
    pub curve: Vec<(f64, f64)>,
}

fn run_one(ctx: &Context, seed: u64, label: String, branch: Option<String>, ratio: f64, scene: &Scene) -> Result<Run> {
    let p = pull(ctx, &label, scene)?;
    let dir = run_dir(ctx, &label);
    let curve = load_curve(&dir, "upper", p.load_start_s)?;
    let t = &p.traction;
    let post = post_peak(&curve, t.displacement_at_peak_m, t.residual_force_n, DROP);
    let damage = broken_damage(&dir, p.load_start_s)?;
    let sigma_kpa = t.sigma_m_kpa.ok_or("the load stage has no section diameter")?;
    Ok(Run { seed, label, branch, ratio, sigma_kpa, pull: p, post, damage, curve })
}

/// The brittle pull of `spec`'s packing: the reference of both studies.
pub fn brittle(ctx: &Context, spec: &HourglassSpec, packing: &Packing) -> Result<Run> {
    let label = format!("seed{}-brittle", spec.seed);
    run_one(ctx, spec.seed, label, None, 0.0, &scene(spec, Damage::Brittle, packing)?)
}

fn branch_name(branch: SofteningBranch) -> &'static str {
    match branch {
        SofteningBranch::Linear => "linear",
        SofteningBranch::Exponential => "exponential",
    }
}

pub fn run(ctx: &Context) -> Result<Part> {
    let seeds: Vec<u64> = if ctx.full { POUR_SEEDS.to_vec() } else { vec![POUR_SEEDS[0]] };
    let base = HourglassSpec { pull_velocity: RATE, ..HourglassSpec::default() };
    let e0 = elastic_energy_at_strength(&base)?;
    let ratios = ratios(ctx.full);
    let branches = BRANCHES;
    let mut tests = Vec::new();
    let mut runs = Vec::new();
    let mut limits = Vec::new();
    for &seed in &seeds {
        let spec = HourglassSpec { seed, ..base.clone() };
        let packing = packing(ctx, &spec)?;
        let brittle =
            run_one(ctx, seed, format!("seed{seed}-brittle"), None, 0.0, &scene(&spec, Damage::Brittle, &packing)?)?;
        let brittle_dir = run_dir(ctx, &brittle.label);
        runs.push(brittle);
        for &branch in &branches {
            let name = branch_name(branch);
            for &ratio in [0.0].iter().chain(&ratios) {
                let label = format!("seed{seed}-{name}-gf{ratio}e0");
                let scene = scene(&spec, softening(ratio * e0, branch), &packing)?;
                let r = run_one(ctx, seed, label, Some(name.into()), ratio, &scene)?;
                if ratio == 0.0 {
                    let dir = run_dir(ctx, &r.label);
                    let same = ["series.csv", "broken_bonds.csv"]
                        .iter()
                        .map(|f| Ok((*f, same_file(&brittle_dir, &dir, f)?)))
                        .collect::<Result<Vec<_>>>()?;
                    limits.push((seed, name, same));
                }
                runs.push(r);
            }
        }
    }
    for (seed, name, same) in &limits {
        let differ: Vec<&str> = same.iter().filter(|(_, s)| !s).map(|(f, _)| *f).collect();
        tests.push(
            Test::holds(
                format!("the brittle limit: G_f = 0 on the {name} branch, pour seed {seed}"),
                "docs/model.md 4, Damage: with G_f <= E_0 the branch has no length and the bond breaks on the yield \
                 surface, the brittle bond bit for bit; the brittle bond's pull of the same packing",
                "series.csv and broken_bonds.csv byte-identical to the brittle pull's",
                if differ.is_empty() {
                    "both byte-identical".to_string()
                } else {
                    format!("{} differ", differ.join(", "))
                },
                differ.is_empty(),
            )
            .against_engine(),
        );
    }
    let means = report::means(&runs, &seeds);
    for &branch in &branches {
        let name = branch_name(branch);
        let line: Vec<(f64, f64)> = means.iter().filter(|m| m.branch == name).map(|m| (m.ratio, m.sigma_kpa)).collect();
        let falls: Vec<String> = line
            .windows(2)
            .filter(|w| w[1].1 < w[0].1 * (1.0 - QUASI_STATIC_TOLERANCE))
            .map(|w| format!("{:.2} kPa at {} E_0 after {:.2} kPa at {} E_0", w[1].1, w[1].0, w[0].1, w[0].0))
            .collect();
        tests.push(Test::holds(
            format!("sigma_M does not fall as G_f rises ({name} branch, mean over pour seeds {seeds:?})"),
            format!(
                "docs/model.md 4, Damage: a larger G_f lengthens every bond's softening branch, so the force a bond \
                 carries at any stretch is at least that of a smaller G_f; each step may fall by no more than {} %, \
                 the spread of quasi-static pulls of one packing with only the rate changed (hourglass-rate's \
                 tolerance between 1e-3 m/s and its slowest rate)",
                100.0 * QUASI_STATIC_TOLERANCE
            ),
            format!("each value at least {} % of the one before", 100.0 * (1.0 - QUASI_STATIC_TOLERANCE)),
            format!(
                "{}{}",
                line.iter().map(|(r, s)| format!("{r} E_0: {s:.2} kPa")).collect::<Vec<_>>().join(", "),
                if falls.is_empty() { String::new() } else { format!("; falls: {}", falls.join("; ")) }
            ),
            falls.is_empty(),
        ));
    }
    let brittle = mean_sd(&runs.iter().filter(|r| r.branch.is_none()).map(|r| r.sigma_kpa).collect::<Vec<_>>()).0;
    let top = means.iter().filter(|m| m.branch == "linear").fold(None, |a: Option<&report::Mean>, m| match a {
        Some(a) if a.ratio >= m.ratio => Some(a),
        _ => Some(m),
    });
    let top = top.ok_or("no linear softening run")?;
    tests.push(Test::compare(
        format!("sigma_M with softening bonds, G_f = {} E_0 (linear branch)", top.ratio),
        "experiment, small device, d = 4 mm, 1 % paraffin: about 30 kPa (docs/model.md 7)",
        EXPERIMENT_KPA,
        top.sigma_kpa,
        "kPa",
    ));
    tests.push(Test::info(
        "does progressive damage narrow the gap to the experiment",
        "the experiment's 30 kPa against the brittle bond's sigma_M, same packing(s) and rate",
        "-",
        format!(
            "brittle {brittle:.2} kPa ({:.2} of 30 kPa), G_f = {} E_0 {:.2} kPa ({:.2} of 30 kPa): the gap {} from \
             {:.1} to {:.1} kPa",
            brittle / EXPERIMENT_KPA,
            top.ratio,
            top.sigma_kpa,
            top.sigma_kpa / EXPERIMENT_KPA,
            if top.sigma_kpa > brittle { "narrows" } else { "does not narrow" },
            EXPERIMENT_KPA - brittle,
            EXPERIMENT_KPA - top.sigma_kpa
        ),
    ));
    let (tables, figures) = report::tables_and_figures(ctx, &runs, &means, brittle, e0)?;
    Ok(Part {
        tests,
        tables,
        figures,
        notes: report::notes(e0),
        summary: format!(
            "softening: sigma_M {brittle:.2} kPa brittle, {:.2} kPa at G_f = {} E_0 ({:.2} of the experiment's 30 kPa)",
            top.sigma_kpa,
            top.ratio,
            top.sigma_kpa / EXPERIMENT_KPA
        ),
        method: format!(
            "**Softening.** {} Here pulled at {RATE:e} m/s (quasi-static, hourglass-rate) until the failure rule or \
             {} um of travel, with the brittle bond and with softening bonds (`Damage::Softening`, \
             `FractureEnergy::PerBond`) of G_f = 0 and G_f/E_0 = {ratios:?}, E_0 = C^2/(2 k_n d_mean) = {:.3e} J \
             the elastic energy of a bond between two mean beads at its tensile strength, on the {} branch(es); \
             pour seeds {seeds:?}. The post-peak travel runs from the peak to the last point where the force's \
             rise above its value at rest was at least {}% of the peak's (where the failure rule's confirmation \
             starts); the works are of the force above the residual, from `series.csv`. The same scene for a \
             full run: `cargo run --release -p grainbond -- run data/scenes/hourglass_softening.ron --out DIR` \
             (G_f = 2e-6 J, about 5 E_0, linear).",
            describe(&base),
            TRAVEL * 1e6,
            e0,
            branches.iter().map(|b| branch_name(*b)).collect::<Vec<_>>().join(" and "),
            100.0 * DROP
        ),
        data: json!({"e0_j": e0, "runs": runs, "means": means}),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_bond::BondMaterial;

    #[test]
    fn the_scene_file_is_the_hourglass_with_softening_bonds_at_the_quasi_static_rate() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/scenes/hourglass_softening.ron");
        let file = Scene::from_file(&path).unwrap();
        let defaults = HourglassSpec::default();
        let e0 = elastic_energy_at_strength(&defaults).unwrap();
        let g_f = 2e-6;
        assert!((g_f / e0 - 5.0).abs() < 0.5, "G_f = {} E_0", g_f / e0);
        let bond = BondMaterial { damage: softening(g_f, SofteningBranch::Linear), ..defaults.bond.clone() };
        let spec = HourglassSpec { pull_velocity: RATE, bond, ..defaults };
        let mut built = with_load_end(spec.scene(), failure_end(3e-4, None));
        built.name.clone_from(&file.name);
        built.description.clone_from(&file.description);
        assert_eq!(file, built, "data/scenes/hourglass_softening.ron");
    }
}
