//! The scene at another bond strength: the Bond stage's thresholds from C, the pull's velocity
//! and the Load end's travels scaled by C/C0 (the module documentation of
//! [`calibrate`](super) says why).

use grainbond_bond::ThresholdSpec;
use grainbond_scene::{LoadEnd, LoadMethod, MotionSpec, Scene, SceneError, Stage};

/// What of a scene the strength moves.
struct Parts {
    /// The Bond stage's material.
    material: String,
    /// Its strength (N) and mean diameter (m).
    strength: f64,
    d_mean: f64,
    /// The Assign stages that drive a group between the Bond stage and the Load stage.
    driven: Vec<usize>,
    /// The Load stage.
    load: usize,
}

/// The error refusing `field` of `scene`.
fn refuse(scene: &Scene, field: impl Into<String>, reason: impl Into<String>) -> SceneError {
    let file = match scene.source() {
        "" => format!("scene `{}`", scene.name),
        source => source.to_string(),
    };
    SceneError::Invalid { file, field: field.into(), reason: reason.into() }
}

/// The one stage of a kind (`Bond`, `Load`) that `pick` takes, with its index, or why the
/// scene has not one: the calibration searches the strength of one Bond stage's bonds and reads
/// sigma_M at the end of one Load stage.
fn one_stage<'a, T>(
    scene: &'a Scene,
    kind: &str,
    pick: impl Fn(&'a Stage) -> Option<&'a T>,
) -> Result<(usize, &'a T), SceneError> {
    let found: Vec<(usize, &T)> =
        scene.stages.iter().enumerate().filter_map(|(k, s)| pick(s).map(|t| (k, t))).collect();
    match found[..] {
        [one] => Ok(one),
        [] => Err(refuse(scene, "stages", format!("no {kind} stage: the calibration needs one"))),
        [(k, _), (j, _), ..] => Err(refuse(
            scene,
            "stages",
            format!("stages {k} and {j} are both {kind} stages: the calibration needs one"),
        )),
    }
}

/// Finds the parts, or says why the scene has none to calibrate: one Bond stage whose
/// material's thresholds follow one strength, one Load stage after it that gives sigma_M, and
/// its group driven by an Assign stage between the two.
fn parts(scene: &Scene) -> Result<Parts, SceneError> {
    let (bond, stage) = one_stage(scene, "Bond", |s| if let Stage::Bond(b) = s { Some(b) } else { None })?;
    let material = stage.material.clone();
    let field = format!("materials.{material}.bond");
    let bond_material = scene.materials.get(&material).and_then(|m| m.bond.as_ref());
    let bond_material = bond_material.ok_or_else(|| {
        refuse(scene, &field, format!("no bond, and the Bond stage (stages.{bond}) bonds with `{material}`"))
    })?;
    let (strength, d_mean) = match bond_material.thresholds {
        ThresholdSpec::FromStrength { strength, d_mean } => (strength, d_mean),
        ThresholdSpec::Explicit(t) => {
            return Err(refuse(
                scene,
                format!("{field}.thresholds"),
                format!(
                    "Explicit((c_n: {}, c_s: {}, c_r: {}, c_o: {})) thresholds do not follow one strength; the \
                     calibration searches C of FromStrength(strength: C, d_mean: D)",
                    t.c_n, t.c_s, t.c_r, t.c_o
                ),
            ));
        }
    };
    let (load, stage) = one_stage(scene, "Load", |s| if let Stage::Load(l) = s { Some(l) } else { None })?;
    if load < bond {
        return Err(refuse(scene, format!("stages.{load}"), "the Load stage comes before the Bond stage"));
    }
    if stage.section_diameter.is_none() {
        return Err(refuse(
            scene,
            format!("stages.{load}.section_diameter"),
            "not given: sigma_M is the force over the failure section of this diameter",
        ));
    }
    let driven: Vec<usize> = (bond + 1..load)
        .filter(|&k| matches!(&scene.stages[k], Stage::Assign(a) if matches!(a.motion, Some(MotionSpec::Driven(_)))))
        .collect();
    let pulls = |k: &usize| matches!(&scene.stages[*k], Stage::Assign(a) if a.group == stage.group);
    if !driven.iter().any(pulls) {
        return Err(refuse(
            scene,
            format!("stages.{load}.group"),
            format!(
                "`{}` is driven by no Assign stage between the Bond stage (stages.{bond}) and the Load stage: the \
                 calibration scales the pull's velocity with the strength",
                stage.group
            ),
        ));
    }
    Ok(Parts { material, strength, d_mean, driven, load })
}

/// The bond strength C (N) of the scene's Bond stage material, or why the scene cannot be
/// calibrated (see [`at_strength`]).
pub fn scene_strength(scene: &Scene) -> Result<f64, SceneError> {
    Ok(parts(scene)?.strength)
}

/// `scene` with the Bond stage material's strength `c` (N, its `d_mean` kept) and, scaled by
/// `c` over the scene's own strength, the `Driven` velocities of the Assign stages between
/// the Bond stage and the Load stage, the Load end's travels (`confirm_displacement` and
/// `max_displacement`, or the `Displacement`; a `Time` and `confirm_time` stay) and its
/// parting's speed, acceleration and travel. Refused, naming
/// the field, where the scene has not one Bond stage whose material's thresholds are
/// `FromStrength`, one Load stage after it with a `section_diameter`, and that stage's group
/// driven by one of those Assign stages; or where `c` is not a positive strength.
pub fn at_strength(scene: &Scene, c: f64) -> Result<Scene, SceneError> {
    let Parts { material, strength, d_mean, driven, load } = parts(scene)?;
    let field = format!("materials.{material}.bond.thresholds.strength");
    if !(c.is_finite() && c > 0.0) {
        return Err(refuse(scene, field, format!("{c} N is not a bond strength (accepted: finite and positive)")));
    }
    let scale = c / strength;
    let mut scaled = scene.clone();
    if let Some(bond) = scaled.materials.get_mut(&material).and_then(|m| m.bond.as_mut()) {
        bond.thresholds = ThresholdSpec::FromStrength { strength: c, d_mean };
    }
    for k in driven {
        if let Stage::Assign(assign) = &mut scaled.stages[k]
            && let Some(MotionSpec::Driven(v)) = &mut assign.motion
        {
            *v *= scale;
        }
    }
    if let Stage::Load(stage) = &mut scaled.stages[load] {
        match &mut stage.until {
            LoadEnd::Failure { confirm_displacement, max_displacement, parting, .. } => {
                *confirm_displacement *= scale;
                *max_displacement *= scale;
                // The parting's speed, acceleration and travel go with the pull's clock.
                if let Some(parting) = parting {
                    parting.speed *= scale;
                    parting.acceleration *= scale;
                    parting.max_travel *= scale;
                }
            }
            LoadEnd::Displacement(travel) => *travel *= scale,
            LoadEnd::Time(_) => {}
        }
        // A quasi-static pull's increments are travels too.
        if let LoadMethod::QuasiStatic(spec) = &mut stage.method {
            spec.max_increment *= scale;
            spec.min_increment *= scale;
        }
    }
    scaled.validate()?;
    Ok(scaled)
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbond_bond::Thresholds;
    use grainbond_scene::{HourglassSpec, Parting};

    fn hourglass() -> Scene {
        HourglassSpec::default().scene()
    }

    fn load_index(scene: &Scene) -> usize {
        scene.stages.iter().position(|s| matches!(s, Stage::Load(_))).unwrap()
    }

    fn refusal(scene: &Scene) -> (String, String) {
        match parts(scene).err().unwrap() {
            SceneError::Invalid { field, reason, .. } => (field, reason),
            other => panic!("{other}"),
        }
    }

    #[test]
    fn the_pull_and_its_travels_scale_with_the_strength() {
        let scene = hourglass();
        assert_eq!(scene_strength(&scene).unwrap(), 0.42);
        let scaled = at_strength(&scene, 2.1).unwrap();
        let scale = 2.1 / 0.42;
        let load = load_index(&scene);
        let Stage::Assign(pull) = &scaled.stages[load - 1] else { panic!("no pull before the Load stage") };
        assert_eq!(pull.motion, Some(MotionSpec::Driven(grainbond_geom::math::Vector::new(0.0, 0.0, 1e-3 * scale))));
        let Stage::Load(stage) = &scaled.stages[load] else { panic!() };
        let end = LoadEnd::Failure {
            drop_fraction: 0.25,
            confirm_displacement: 1e-5 * scale,
            confirm_time: 3e-3,
            max_displacement: 1e-3 * scale,
            parting: Some(Parting { speed: 0.1 * scale, acceleration: 9.81 * scale, max_travel: 5e-3 * scale }),
        };
        assert_eq!(stage.until, end);
        let bond = scaled.materials["glass"].bond.as_ref().unwrap();
        assert_eq!(bond.thresholds, ThresholdSpec::FromStrength { strength: 2.1, d_mean: 0.004 });
        // Everything else is the scene's own; at its own strength, the scene itself.
        let mut back = scaled.clone();
        back.stages[load - 1] = scene.stages[load - 1].clone();
        back.stages[load] = scene.stages[load].clone();
        back.materials = scene.materials.clone();
        assert_eq!(back, scene);
        assert_eq!(at_strength(&scene, 0.42).unwrap(), scene);
        let bad = at_strength(&scene, -1.0).unwrap_err().to_string();
        assert!(bad.ends_with("`materials.glass.bond.thresholds.strength`: -1 N is not a bond strength (accepted: finite and positive)"), "{bad}");
    }

    #[test]
    fn a_scene_without_one_strength_and_one_pull_is_refused() {
        let load = load_index(&hourglass());
        let mut explicit = hourglass();
        if let Some(bond) = explicit.materials.get_mut("glass").and_then(|m| m.bond.as_mut()) {
            bond.thresholds = ThresholdSpec::Explicit(Thresholds { c_n: 0.4, c_s: 0.2, c_r: 0.1, c_o: 0.1 });
        }
        let (field, reason) = refusal(&explicit);
        assert_eq!(field, "materials.glass.bond.thresholds");
        assert!(reason.contains("FromStrength(strength: C, d_mean: D)"), "{reason}");
        let mut sectionless = hourglass();
        if let Stage::Load(stage) = &mut sectionless.stages[load] {
            stage.section_diameter = None;
        }
        assert_eq!(refusal(&sectionless).0, format!("stages.{load}.section_diameter"));
        let mut unpulled = hourglass();
        if let Stage::Assign(assign) = &mut unpulled.stages[load - 1] {
            assign.motion = Some(MotionSpec::Fixed);
        }
        let (field, reason) = refusal(&unpulled);
        assert!(field == format!("stages.{load}.group") && reason.contains("`upper` is driven by no Assign stage"));
        let mut loadless = hourglass();
        loadless.stages.truncate(load);
        assert!(refusal(&loadless).1.starts_with("no Load stage"));
        let mut two_bonds = hourglass();
        two_bonds.stages.insert(load, two_bonds.stages[1].clone());
        assert!(refusal(&two_bonds).1.starts_with(&format!("stages 1 and {load} are both Bond stages")));
        let mut early = hourglass();
        let pull = early.stages.remove(load);
        early.stages.insert(0, pull);
        assert_eq!(refusal(&early), ("stages.0".into(), "the Load stage comes before the Bond stage".into()));
    }
}
