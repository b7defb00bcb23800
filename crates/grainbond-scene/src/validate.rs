//! Checking a scene before it runs: every error names the field and the reason.

use crate::SceneError;
use crate::scene::{Diameters, LoadEnd, MotionSpec, ParticleSource, Probe, Region, Scene, Selection, Stage, TimeStep};
use grainbond_geom::math::{Real, Vector};

fn positive(value: Real) -> bool {
    value > 0.0 && value.is_finite()
}

fn finite(v: &Vector) -> bool {
    v.iter().all(|c| c.is_finite())
}

fn check(ok: bool, field: impl Into<String>, reason: impl Into<String>) -> Result<(), (String, String)> {
    if ok { Ok(()) } else { Err((field.into(), reason.into())) }
}

fn check_diameters(d: &Diameters, field: &str) -> Result<(), (String, String)> {
    match *d {
        Diameters::Constant(d) => check(positive(d), field, format!("the diameter must be positive (got {d})")),
        Diameters::Uniform(min, max) => check(
            positive(min) && positive(max) && min <= max,
            field,
            format!("diameters must satisfy 0 < min <= max (got {min}, {max})"),
        ),
    }
}

impl Scene {
    /// Checks every field; `file` names the scene in the error.
    pub fn validate(&self, file: &str) -> Result<(), SceneError> {
        self.check_fields().map_err(|(field, reason)| SceneError::Invalid { file: file.to_string(), field, reason })
    }

    fn check_fields(&self) -> Result<(), (String, String)> {
        check(!self.materials.is_empty(), "materials", "at least one material is needed")?;
        for (name, m) in &self.materials {
            check(
                positive(m.density),
                format!("materials.{name}.density"),
                format!("must be positive (got {})", m.density),
            )?;
            m.contact.validate().map_err(|r| (format!("materials.{name}.contact"), r))?;
            check(
                m.bond_strength_file.is_none() || m.bond.is_some(),
                format!("materials.{name}.bond_strength_file"),
                "needs the material's `bond` properties",
            )?;
        }
        let first = self.materials.values().next().map(|m| &m.contact);
        for (name, m) in &self.materials {
            let first = first.expect("materials are not empty");
            check(
                m.contact.stiffness == first.stiffness
                    && std::mem::discriminant(&m.contact.normal_damping)
                        == std::mem::discriminant(&first.normal_damping)
                    && m.contact.normal_law == first.normal_law,
                format!("materials.{name}.contact"),
                "all materials must share the stiffness reading, the normal damping kind and the normal law \
                 (mixed pairs average the constants)",
            )?;
        }
        check(!self.particles.is_empty(), "particles", "at least one particle source is needed")?;
        for (s, source) in self.particles.iter().enumerate() {
            let material = match source {
                ParticleSource::Explicit(list) => {
                    for (k, p) in list.iter().enumerate() {
                        let at = format!("particles[{s}][{k}]");
                        check(
                            positive(p.radius),
                            format!("{at}.radius"),
                            format!("must be positive (got {})", p.radius),
                        )?;
                        check(finite(&p.position), format!("{at}.position"), "must be finite")?;
                        check(finite(&p.velocity), format!("{at}.velocity"), "must be finite")?;
                        check(finite(&p.spin), format!("{at}.spin"), "must be finite")?;
                        self.material_index(&p.material, &format!("{at}.material"))
                            .map_err(|r| (format!("{at}.material"), r))?;
                    }
                    continue;
                }
                ParticleSource::Lattice(l) => {
                    check(
                        positive(l.radius),
                        format!("particles[{s}].radius"),
                        format!("must be positive (got {})", l.radius),
                    )?;
                    check(
                        positive(l.spacing),
                        format!("particles[{s}].spacing"),
                        format!("must be positive (got {})", l.spacing),
                    )?;
                    check(finite(&l.origin), format!("particles[{s}].origin"), "must be finite")?;
                    &l.material
                }
                ParticleSource::RandomBox(b) => {
                    check_diameters(&b.diameters, &format!("particles[{s}].diameters"))?;
                    check(
                        finite(&b.min) && finite(&b.max) && (b.max - b.min).min() > 0.0,
                        format!("particles[{s}].max"),
                        "the box needs max > min along every axis",
                    )?;
                    &b.material
                }
                ParticleSource::RandomAxisymmetric(a) => {
                    check_diameters(&a.diameters, &format!("particles[{s}].diameters"))?;
                    check(
                        a.profile.len() >= 2
                            && a.profile.windows(2).all(|w| w[1].0 > w[0].0)
                            && a.profile.iter().all(|(h, r)| h.is_finite() && *r > 0.0 && r.is_finite()),
                        format!("particles[{s}].profile"),
                        "needs at least two (height, radius) points with increasing heights and positive radii",
                    )?;
                    &a.material
                }
                ParticleSource::RandomCylinder(c) => {
                    check_diameters(&c.diameters, &format!("particles[{s}].diameters"))?;
                    check(
                        positive(c.radius),
                        format!("particles[{s}].radius"),
                        format!("must be positive (got {})", c.radius),
                    )?;
                    check(
                        positive(c.height),
                        format!("particles[{s}].height"),
                        format!("must be positive (got {})", c.height),
                    )?;
                    &c.material
                }
            };
            let field = format!("particles[{s}].material");
            self.material_index(material, &field).map_err(|r| (field, r))?;
        }
        for (name, wall) in &self.walls {
            wall.shape.validate().map_err(|r| (format!("walls.{name}.shape"), r))?;
            check(finite(&wall.velocity), format!("walls.{name}.velocity"), "must be finite")?;
            let field = format!("walls.{name}.material");
            self.material_index(&wall.material, &field).map_err(|r| (field, r))?;
        }
        check(finite(&self.gravity), "gravity", "must be finite")?;
        match self.time_step {
            TimeStep::Fixed(dt) => {
                check(positive(dt), "time_step", format!("the time step must be positive (got {dt})"))?
            }
            TimeStep::Auto(f) => check(
                positive(f),
                "time_step",
                format!("the fraction of the critical step must be positive (got {f})"),
            )?,
        }
        check(positive(self.dt_safety), "dt_safety", format!("must be positive (got {})", self.dt_safety))?;
        if let Some(skin) = self.neighbor.skin {
            check(positive(skin), "neighbor.skin", format!("must be positive (got {skin})"))?;
        }
        if let Some(domain) = &self.domain {
            check_region(domain, "domain".into())?;
        }
        check(
            self.record.interval >= 0.0 && self.record.interval.is_finite(),
            "record.interval",
            format!("must be zero or positive (got {})", self.record.interval),
        )?;
        for (k, probe) in self.record.probes.iter().enumerate() {
            if let Probe::WallForce(wall) = probe {
                check(self.walls.contains_key(wall), format!("record.probes[{k}]"), format!("unknown wall `{wall}`"))?;
            }
        }
        check(!self.stages.is_empty(), "stages", "at least one stage is needed")?;
        self.check_stages()?;
        for (k, probe) in self.record.probes.iter().enumerate() {
            if let Probe::GroupForce(group) | Probe::GroupDisplacement(group) = probe {
                let assigned = self.stages.iter().any(|s| matches!(s, Stage::Assign(a) if &a.group == group));
                check(assigned, format!("record.probes[{k}]"), format!("no stage assigns the group `{group}`"))?;
            }
        }
        if let Some(interval) = self.output.vtk_interval {
            check(positive(interval), "output.vtk_interval", format!("must be positive (got {interval})"))?;
        }
        if let Some(interval) = self.output.checkpoint_interval {
            check(positive(interval), "output.checkpoint_interval", format!("must be positive (got {interval})"))?;
        }
        Ok(())
    }
    /// Checks the stage sequence: each stage's values, and that every group, wall and bond
    /// material it names exists at that point of the sequence.
    fn check_stages(&self) -> Result<(), (String, String)> {
        let mut walls: Vec<&str> = self.walls.keys().map(String::as_str).collect();
        let mut groups: Vec<(&str, bool)> = Vec::new();
        for (k, stage) in self.stages.iter().enumerate() {
            let at = |kind: &str, field: &str| format!("stages[{k}] ({kind}){field}");
            match stage {
                Stage::Run(run) => check(
                    positive(run.duration),
                    at("Run", ".duration"),
                    format!("must be positive (got {})", run.duration),
                )?,
                Stage::Settle(settle) => {
                    check(
                        positive(settle.kinetic_energy_per_particle),
                        at("Settle", ".kinetic_energy_per_particle"),
                        "must be positive",
                    )?;
                    check(positive(settle.max_time), at("Settle", ".max_time"), "must be positive")?;
                    check(
                        settle.min_time >= 0.0 && settle.min_time <= settle.max_time,
                        at("Settle", ".min_time"),
                        "must lie between 0 and max_time",
                    )?;
                }
                Stage::Bond(bond) => {
                    let material = self
                        .materials
                        .get(&bond.material)
                        .ok_or_else(|| (at("Bond", ".material"), format!("unknown material `{}`", bond.material)))?;
                    let Some(properties) = &material.bond else {
                        return Err((
                            at("Bond", ".material"),
                            format!("material `{}` has no `bond` properties", bond.material),
                        ));
                    };
                    properties.validate().map_err(|r| (format!("materials.{}.bond", bond.material), r))?;
                    check(
                        bond.tolerance >= 0.0 && bond.tolerance.is_finite(),
                        at("Bond", ".tolerance"),
                        "must be zero or positive",
                    )?;
                }
                Stage::Assign(assign) => {
                    check(!assign.group.is_empty(), at("Assign", ".group"), "needs a name")?;
                    self.check_selection(&assign.select, &walls, &groups, &at("Assign", ".select"))?;
                    for excluded in &assign.exclude {
                        check(
                            groups.iter().any(|(g, _)| g == excluded),
                            at("Assign", ".exclude"),
                            format!("no earlier stage assigns the group `{excluded}`"),
                        )?;
                    }
                    let driven = matches!(assign.motion, Some(MotionSpec::Driven(_)));
                    groups.retain(|(g, _)| *g != assign.group);
                    groups.push((&assign.group, driven));
                }
                Stage::Remove(remove) => {
                    for wall in &remove.walls {
                        check(
                            walls.contains(&wall.as_str()),
                            at("Remove", ".walls"),
                            format!("unknown or already removed wall `{wall}`"),
                        )?;
                        walls.retain(|w| w != wall);
                    }
                }
                Stage::Load(load) => {
                    let group = groups.iter().find(|(g, _)| *g == load.group);
                    check(
                        group.is_some(),
                        at("Load", ".group"),
                        format!("no earlier stage assigns the group `{}`", load.group),
                    )?;
                    check(
                        group.is_some_and(|(_, driven)| *driven),
                        at("Load", ".group"),
                        format!("the group `{}` must be given a Driven motion before it is loaded", load.group),
                    )?;
                    let ok = match load.until {
                        LoadEnd::Displacement(d) => positive(d),
                        LoadEnd::Time(t) => positive(t),
                        LoadEnd::Failure { drop_fraction, confirm_displacement, confirm_time, max_displacement } => {
                            drop_fraction > 0.0
                                && drop_fraction < 1.0
                                && positive(confirm_displacement)
                                && confirm_time >= 0.0
                                && confirm_time.is_finite()
                                && positive(max_displacement)
                        }
                    };
                    check(
                        ok,
                        at("Load", ".until"),
                        "needs positive values (drop_fraction in (0, 1), confirm_time zero or positive)",
                    )?;
                    if let Some(d) = load.section_diameter {
                        check(positive(d), at("Load", ".section_diameter"), "must be positive")?;
                    }
                }
            }
        }
        Ok(())
    }

    fn check_selection(
        &self,
        selection: &Selection,
        walls: &[&str],
        groups: &[(&str, bool)],
        field: &str,
    ) -> Result<(), (String, String)> {
        match selection {
            Selection::Group(group) => check(
                groups.iter().any(|(g, _)| g == group),
                field,
                format!("no earlier stage assigns the group `{group}`"),
            ),
            Selection::All | Selection::Ids(_) => Ok(()),
            Selection::TouchingWall { wall, tolerance } => {
                check(walls.contains(&wall.as_str()), field, format!("unknown or removed wall `{wall}`"))?;
                check(*tolerance >= 0.0 && tolerance.is_finite(), field, "the tolerance must be zero or positive")
            }
            Selection::Region(region) => check_region(region, field.to_string()),
            Selection::AllOf(parts) => {
                parts.iter().try_for_each(|part| self.check_selection(part, walls, groups, field))
            }
        }
    }
}

/// A region's own constraints, reported against `field`.
fn check_region(region: &Region, field: String) -> Result<(), (String, String)> {
    match region {
        Region::Ball { radius, .. } => check(positive(*radius), field, "the radius must be positive"),
        Region::HalfSpace { normal, .. } => {
            check((normal.norm() - 1.0).abs() < 1e-9, field, "the normal must be a unit vector")
        }
        Region::Box { min, max } => check((max - min).min() >= 0.0, field, "the box needs max >= min along every axis"),
    }
}
