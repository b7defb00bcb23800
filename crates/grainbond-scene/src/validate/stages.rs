//! The checks of the stage sequence: each stage's values, and the groups, walls and materials
//! it names, as they stand at that point of the sequence.

use super::values::{
    DURATION, DURATION_OR_ZERO, GAP, LENGTH, MAX_BOND_GAP_DIAMETERS, MAX_GRAVITY, MAX_SPEED, Range, check_region,
    in_range, motion,
};
use super::{Checked, explain, fault};
use crate::scene::{
    AssignStage, HoldStage, LoadEnd, LoadMethod, LoadStage, MotionSpec, QuasiStaticSpec, Scene, Selection, SettleStage,
    Stage,
};
use grainbond_integrate::Damping;

impl Scene {
    /// Checks the stage sequence: each stage's values, and that every group, wall and bond
    /// material it names exists at that point of the sequence.
    pub(super) fn check_stages(&self) -> Checked {
        let mut walls: Vec<&str> = self.walls.keys().map(String::as_str).collect();
        let imported = self.imported_groups();
        let mut groups: Vec<(&str, bool)> = imported.iter().map(|(g, _)| (g.as_str(), false)).collect();
        for (k, stage) in self.stages.iter().enumerate() {
            let at = |kind: &str| format!("stages[{k}] ({kind})");
            match stage {
                Stage::Run(run) => in_range(&format!("{}.duration", at("Run")), run.duration, DURATION)?,
                Stage::Settle(settle) => check_settle(settle, &at("Settle"))?,
                Stage::Bond(bond) => {
                    let field = format!("{}.material", at("Bond"));
                    let material = self
                        .materials
                        .get(&bond.material)
                        .ok_or_else(|| fault(&field, format!("unknown material `{}`", bond.material)))?;
                    if material.bond.is_none() {
                        return Err(fault(field, format!("material `{}` has no `bond` properties", bond.material)));
                    }
                    let gap = Range::closed(0.0, MAX_BOND_GAP_DIAMETERS * self.largest_diameter(), "m");
                    in_range(&format!("{}.tolerance", at("Bond")), bond.tolerance, gap)
                        .map_err(|f| explain(f, "one diameter of the largest particle"))?;
                    self.check_bond_pairs(&bond.pairs, &format!("{}.pairs", at("Bond")))?;
                }
                Stage::Assign(assign) => {
                    self.check_assign(assign, &at("Assign"), &walls, &groups)?;
                    let driven = matches!(assign.motion, Some(MotionSpec::Driven(_)));
                    groups.retain(|(g, _)| *g != assign.group);
                    groups.push((&assign.group, driven));
                }
                Stage::Remove(remove) => {
                    for wall in &remove.walls {
                        if !walls.contains(&wall.as_str()) {
                            return Err(fault(
                                format!("{}.walls", at("Remove")),
                                format!("unknown or already removed wall `{wall}`"),
                            ));
                        }
                        walls.retain(|w| w != wall);
                    }
                }
                Stage::Load(load) => check_load(load, &at("Load"), &groups)?,
                Stage::Hold(hold) => check_hold(hold, &at("Hold"), &groups)?,
                Stage::WallMotion(motion) => self.check_wall_motion(motion, &at("WallMotion"), &walls)?,
                Stage::PlaceWall(place) => {
                    self.check_place_wall(place, &at("PlaceWall"), &walls)?;
                    self.check_selection(&place.against, &walls, &groups, &format!("{}.against", at("PlaceWall")))?;
                }
                Stage::Compress(compress) => self.check_compress(compress, &at("Compress"), &walls, &groups)?,
                Stage::Damping(damping) => check_damping(damping, &at("Damping"))?,
            }
        }
        Ok(())
    }

    /// An Assign stage, its fields under `at`, given the walls and groups at that point.
    fn check_assign(&self, assign: &AssignStage, at: &str, walls: &[&str], groups: &[(&str, bool)]) -> Checked {
        if assign.group.is_empty() {
            return Err(fault(format!("{at}.group"), "needs a name (got an empty one)"));
        }
        self.check_selection(&assign.select, walls, groups, &format!("{at}.select"))?;
        for excluded in &assign.exclude {
            if !groups.iter().any(|(g, _)| g == excluded) {
                return Err(fault(format!("{at}.exclude"), format!("no earlier stage assigns the group `{excluded}`")));
            }
        }
        match &assign.motion {
            Some(m) => motion(&format!("{at}.motion"), m),
            None => Ok(()),
        }
    }

    /// A selection, its fields under `field`, given the walls and groups at that point.
    fn check_selection(&self, selection: &Selection, walls: &[&str], groups: &[(&str, bool)], field: &str) -> Checked {
        match selection {
            Selection::Group(group) => match groups.iter().any(|(g, _)| g == group) {
                true => Ok(()),
                false => Err(fault(field, format!("no earlier stage assigns the group `{group}`"))),
            },
            Selection::All | Selection::Ids(_) => Ok(()),
            Selection::TouchingWall { wall, tolerance } => {
                if !walls.contains(&wall.as_str()) {
                    return Err(fault(field, format!("unknown or removed wall `{wall}`")));
                }
                in_range(&format!("{field}.tolerance"), *tolerance, GAP)
            }
            Selection::Region(region) => check_region(region, field),
            Selection::AllOf(parts) => parts
                .iter()
                .enumerate()
                .try_for_each(|(k, part)| self.check_selection(part, walls, groups, &format!("{field}.AllOf[{k}]"))),
        }
    }
}

/// A Settle stage, its fields under `at`.
fn check_settle(settle: &SettleStage, at: &str) -> Checked {
    let energy = settle.kinetic_energy_per_particle;
    if !(energy > 0.0 && energy.is_finite()) {
        return Err(fault(
            format!("{at}.kinetic_energy_per_particle"),
            format!("must be positive and finite (got {energy:?})"),
        ));
    }
    in_range(&format!("{at}.max_time"), settle.max_time, DURATION)?;
    in_range(&format!("{at}.min_time"), settle.min_time, Range::closed(0.0, settle.max_time, "s"))
        .map_err(|f| explain(f, "`max_time`"))
}

/// A Load stage, its fields under `at`, given the groups at that point.
fn check_load(load: &LoadStage, at: &str, groups: &[(&str, bool)]) -> Checked {
    check_driven(&load.group, at, groups)?;
    let until = format!("{at}.until");
    match load.until {
        LoadEnd::Displacement(d) => in_range(&format!("{until}.Displacement"), d, LENGTH)?,
        LoadEnd::Time(t) => in_range(&format!("{until}.Time"), t, DURATION)?,
        LoadEnd::Failure { drop_fraction, confirm_displacement, confirm_time, max_displacement, parting } => {
            let fraction = Range { lo: 0.0, hi: 1.0, open_lo: true, open_hi: true, unit: "" };
            in_range(&format!("{until}.drop_fraction"), drop_fraction, fraction)?;
            in_range(&format!("{until}.confirm_displacement"), confirm_displacement, LENGTH)?;
            in_range(&format!("{until}.confirm_time"), confirm_time, DURATION_OR_ZERO)?;
            in_range(&format!("{until}.max_displacement"), max_displacement, LENGTH)?;
            if let Some(parting) = parting {
                let at = format!("{until}.parting");
                in_range(&format!("{at}.speed"), parting.speed, Range::above(0.0, MAX_SPEED, "m/s"))?;
                in_range(&format!("{at}.acceleration"), parting.acceleration, Range::above(0.0, MAX_GRAVITY, "m/s^2"))?;
                in_range(&format!("{at}.max_travel"), parting.max_travel, LENGTH)?;
            }
        }
    }
    if let Some(d) = load.section_diameter {
        in_range(&format!("{at}.section_diameter"), d, LENGTH)?;
    }
    match load.method {
        LoadMethod::Explicit => Ok(()),
        LoadMethod::QuasiStatic(spec) => check_quasi_static(&spec, &format!("{at}.method.QuasiStatic")),
        LoadMethod::MassScaled(spec) => {
            let at = format!("{at}.method.MassScaled");
            in_range(&format!("{at}.time_step"), spec.time_step, Range::above(0.0, 1.0, "s"))?;
            in_range(&format!("{at}.max_inertial_number"), spec.max_inertial_number, Range::above(0.0, 1.0, ""))
        }
    }
}

/// The increments and tolerance of a quasi-static Load stage, its fields under `at`.
fn check_quasi_static(spec: &QuasiStaticSpec, at: &str) -> Checked {
    in_range(&format!("{at}.max_increment"), spec.max_increment, LENGTH)?;
    in_range(&format!("{at}.min_increment"), spec.min_increment, Range::above(0.0, spec.max_increment, "m"))
        .map_err(|f| explain(f, "`max_increment`"))?;
    in_range(&format!("{at}.tolerance"), spec.tolerance, Range::above(0.0, 1e-2, ""))?;
    let iterations = spec.max_iterations as f64;
    in_range(&format!("{at}.max_iterations"), iterations, Range::closed(1.0, 1e6, "iterations"))
}

/// The group a Load or Hold stage under `at` drives: assigned by an earlier stage, driven.
fn check_driven(group: &str, at: &str, groups: &[(&str, bool)]) -> Checked {
    let field = format!("{at}.group");
    match groups.iter().find(|(g, _)| *g == group) {
        None => Err(fault(field, format!("no earlier stage assigns the group `{group}`"))),
        Some((_, false)) => {
            Err(fault(field, format!("the group `{group}` must be given a Driven motion before it is loaded")))
        }
        Some((_, true)) => Ok(()),
    }
}

/// A Hold stage, its fields under `at`.
fn check_hold(hold: &HoldStage, at: &str, groups: &[(&str, bool)]) -> Checked {
    check_driven(&hold.group, at, groups)?;
    in_range(&format!("{at}.force"), hold.force, Range::above(0.0, 1e12, "N"))?;
    in_range(&format!("{at}.speed"), hold.speed, Range::above(0.0, 1e3, "m/s"))?;
    in_range(&format!("{at}.tolerance"), hold.tolerance, Range::above(0.0, 1.0, ""))?;
    in_range(&format!("{at}.max_time"), hold.max_time, DURATION)?;
    in_range(&format!("{at}.failure_displacement"), hold.failure_displacement, LENGTH)
}

/// A Damping stage, its fields under `at`: a local damping that takes the whole net force away
/// (or more) would stop every motion, a viscous one is bounded as a rate.
fn check_damping(damping: &Damping, at: &str) -> Checked {
    in_range(
        &format!("{at}.local"),
        damping.local,
        Range { lo: 0.0, hi: 1.0, open_lo: false, open_hi: true, unit: "" },
    )?;
    in_range(&format!("{at}.viscous"), damping.viscous, Range::closed(0.0, 1e9, "1/s"))
}
