//! Checking a scene before it runs: every error names the field and the reason.

use crate::SceneError;
use crate::scene::{Diameters, ParticleSource, Probe, Scene, Stage, TimeStep};
use grainbond_geom::math::{Real, Vector};

fn positive(value: Real) -> bool {
    value > 0.0 && value.is_finite()
}

fn finite(v: &Vector) -> bool {
    v.iter().all(|c| c.is_finite())
}

fn check(
    ok: bool,
    field: impl Into<String>,
    reason: impl Into<String>,
) -> Result<(), (String, String)> {
    if ok {
        Ok(())
    } else {
        Err((field.into(), reason.into()))
    }
}

fn check_diameters(d: &Diameters, field: &str) -> Result<(), (String, String)> {
    match *d {
        Diameters::Constant(d) => check(
            positive(d),
            field,
            format!("the diameter must be positive (got {d})"),
        ),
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
        self.check_fields()
            .map_err(|(field, reason)| SceneError::Invalid {
                file: file.to_string(),
                field,
                reason,
            })
    }

    fn check_fields(&self) -> Result<(), (String, String)> {
        check(
            !self.materials.is_empty(),
            "materials",
            "at least one material is needed",
        )?;
        for (name, m) in &self.materials {
            check(
                positive(m.density),
                format!("materials.{name}.density"),
                format!("must be positive (got {})", m.density),
            )?;
            m.contact
                .validate()
                .map_err(|r| (format!("materials.{name}.contact"), r))?;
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
        check(
            !self.particles.is_empty(),
            "particles",
            "at least one particle source is needed",
        )?;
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
                        check(
                            finite(&p.position),
                            format!("{at}.position"),
                            "must be finite",
                        )?;
                        check(
                            finite(&p.velocity),
                            format!("{at}.velocity"),
                            "must be finite",
                        )?;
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
                    check(
                        finite(&l.origin),
                        format!("particles[{s}].origin"),
                        "must be finite",
                    )?;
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
            self.material_index(material, &field)
                .map_err(|r| (field, r))?;
        }
        for (name, wall) in &self.walls {
            wall.shape
                .validate()
                .map_err(|r| (format!("walls.{name}.shape"), r))?;
            check(
                finite(&wall.velocity),
                format!("walls.{name}.velocity"),
                "must be finite",
            )?;
            let field = format!("walls.{name}.material");
            self.material_index(&wall.material, &field)
                .map_err(|r| (field, r))?;
        }
        check(finite(&self.gravity), "gravity", "must be finite")?;
        match self.time_step {
            TimeStep::Fixed(dt) => check(
                positive(dt),
                "time_step",
                format!("the time step must be positive (got {dt})"),
            )?,
            TimeStep::Auto(f) => check(
                positive(f),
                "time_step",
                format!("the fraction of the critical step must be positive (got {f})"),
            )?,
        }
        check(
            positive(self.dt_safety),
            "dt_safety",
            format!("must be positive (got {})", self.dt_safety),
        )?;
        if let Some(skin) = self.neighbor.skin {
            check(
                positive(skin),
                "neighbor.skin",
                format!("must be positive (got {skin})"),
            )?;
        }
        check(
            self.record.interval >= 0.0 && self.record.interval.is_finite(),
            "record.interval",
            format!("must be zero or positive (got {})", self.record.interval),
        )?;
        for (k, probe) in self.record.probes.iter().enumerate() {
            if let Probe::WallForce(wall) = probe {
                check(
                    self.walls.contains_key(wall),
                    format!("record.probes[{k}]"),
                    format!("unknown wall `{wall}`"),
                )?;
            }
        }
        check(
            !self.stages.is_empty(),
            "stages",
            "at least one stage is needed",
        )?;
        for (k, stage) in self.stages.iter().enumerate() {
            match stage {
                Stage::Run(run) => check(
                    positive(run.duration),
                    format!("stages[{k}] (Run).duration"),
                    format!("must be positive (got {})", run.duration),
                )?,
            }
        }
        Ok(())
    }
}
