//! Checking a scene before it runs: every number finite and in its physical range, every name
//! known. Each refusal names the field, the bad value and the accepted range.
//!
//! The ranges are the constants below: wide enough for any granular experiment, narrow enough
//! that what the engine derives from them (masses, inertias, stiffnesses, time steps, grids,
//! step counts) stays finite and non-zero.

use crate::SceneError;
use crate::scene::{
    AssignStage, Diameters, LatticeSpec, LoadEnd, LoadStage, MotionSpec, ParticleSource, ParticleSpec, Probe,
    RandomAxisymmetricSpec, RandomBoxSpec, RandomCylinderSpec, Region, Scene, Selection, SettleStage, Stage, TimeStep,
};
use grainbond_contact::{ContactMaterial, NormalDamping};
use grainbond_geom::math::{Real, Vector};
use grainbond_geom::{InvalidParameter, UNIT_TOLERANCE};

/// A refused field, before the scene's source is added: its path and why.
pub(crate) struct Fault {
    /// The path of the field, e.g. `particles[0][3].radius`.
    pub(crate) field: String,
    /// Why its value is refused, with the value and the accepted range.
    pub(crate) reason: String,
}

/// The outcome of one check.
type Checked = Result<(), Fault>;

/// The refusal of `field` for `reason`.
fn fault(field: impl Into<String>, reason: impl Into<String>) -> Fault {
    Fault { field: field.into(), reason: reason.into() }
}

/// The refusal of a lower crate's parameter `error`, its field nested under `parent`.
fn nested(parent: String, error: InvalidParameter) -> Fault {
    fault(format!("{parent}.{}", error.field), format!("must be {} (got {})", error.accepted, error.value))
}

/// An interval of accepted values, with the unit the messages give it in.
#[derive(Clone, Copy)]
struct Range {
    /// Lower end.
    lo: Real,
    /// Upper end.
    hi: Real,
    /// Whether the lower end itself is refused.
    open_lo: bool,
    /// Whether the upper end itself is refused.
    open_hi: bool,
    /// The unit, e.g. `m`; empty for a pure number.
    unit: &'static str,
}

impl Range {
    /// `[lo, hi]`.
    const fn closed(lo: Real, hi: Real, unit: &'static str) -> Range {
        Range { lo, hi, open_lo: false, open_hi: false, unit }
    }

    /// `(lo, hi]`.
    const fn above(lo: Real, hi: Real, unit: &'static str) -> Range {
        Range { lo, hi, open_lo: true, open_hi: false, unit }
    }

    /// Whether `value` lies in the range (never for NaN).
    fn contains(&self, value: Real) -> bool {
        let above = if self.open_lo { value > self.lo } else { value >= self.lo };
        let below = if self.open_hi { value < self.hi } else { value <= self.hi };
        above && below
    }

    /// The range as the messages write it, e.g. `(0, 1e3] m`.
    fn describe(&self) -> String {
        let (open, close) = (if self.open_lo { '(' } else { '[' }, if self.open_hi { ')' } else { ']' });
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        format!("{open}{}, {}{close}{unit}", number(self.lo), number(self.hi))
    }
}

/// A bound of a range as the messages write it: plainly from 1e-3 to 1e4, with an exponent
/// beyond.
fn number(x: Real) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) { format!("{x}") } else { format!("{x:e}") }
}

/// The largest coordinate (m) of a particle's centre, a lattice's last sphere or a packing
/// region's corner, base or profile height: 1000 km, where `f64` still resolves 1e-10 m.
const MAX_COORDINATE: Real = 1e6;
/// Particle radii (m): a nanometre to a kilometre.
const RADIUS: Range = Range::closed(1e-9, 1e3, "m");
/// Sphere diameters of a generated packing (m): twice [`RADIUS`].
const DIAMETER: Range = Range::closed(2e-9, 2e3, "m");
/// Lengths (m): lattice spacings, packing regions' radii and heights, travels, diameters of a
/// failure section.
const LENGTH: Range = Range::above(0.0, 2e6, "m");
/// Gaps (m) within which a particle counts as touching a wall.
const GAP: Range = Range::closed(0.0, 2e6, "m");
/// The largest component of a velocity (m/s), a particle's, a driven group's or a wall's:
/// far beyond any granular flow (sound crosses glass at 5.6 km/s).
const MAX_SPEED: Real = 1e6;
/// The largest component of an angular velocity (rad/s).
const MAX_SPIN: Real = 1e9;
/// The largest component of gravity (m/s^2); a centrifuge reaches 1e5.
const MAX_GRAVITY: Real = 1e6;
/// Densities (kg/m^3), scaled densities included.
const DENSITY: Range = Range::closed(1e-6, 1e12, "kg/m^3");
/// A fixed time step (s).
const TIME_STEP: Range = Range::closed(1e-15, 1.0, "s");
/// A time step as a fraction of the critical one, and the largest such fraction accepted.
const STEP_FRACTION: Range = Range::closed(1e-6, 1e3, "");
/// Durations and intervals (s): up to about 30 years of simulated time.
const DURATION: Range = Range::above(0.0, 1e9, "s");
/// Durations that may be zero (s).
const DURATION_OR_ZERO: Range = Range::closed(0.0, 1e9, "s");
/// The Verlet skin, in diameters of the largest particle: a wider skin only lengthens the
/// pair list (to every pair of the packing, once it spans it).
const MAX_SKIN_DIAMETERS: Real = 10.0;
/// A bond stage's gap tolerance, in diameters of the largest particle: a bond spans at most a
/// gap of one diameter (beyond, it would join second neighbours and the pair list would grow
/// towards every pair).
const MAX_BOND_GAP_DIAMETERS: Real = 1.0;

/// A vector as the messages write it.
pub(crate) fn vector(v: &Vector) -> String {
    format!("({:?}, {:?}, {:?})", v.x, v.y, v.z)
}

/// `value` in `range`.
fn in_range(field: &str, value: Real, range: Range) -> Checked {
    match range.contains(value) {
        true => Ok(()),
        false => Err(fault(field, format!("must lie in {} (got {value:?})", range.describe()))),
    }
}

/// Every component of `v` finite and within `±max` (`unit`).
fn bounded(field: &str, v: &Vector, max: Real, unit: &str) -> Checked {
    match v.iter().all(|c| c.abs() <= max) {
        true => Ok(()),
        false => Err(fault(
            field,
            format!("must be finite, every component within ±{} {unit} (got {})", number(max), vector(v)),
        )),
    }
}

/// A point of the scene: every coordinate within [`MAX_COORDINATE`].
fn coordinates(field: &str, v: &Vector) -> Checked {
    bounded(field, v, MAX_COORDINATE, "m")
}

/// Every component of `v` finite.
fn finite(field: &str, v: &Vector) -> Checked {
    match v.iter().all(|c| c.is_finite()) {
        true => Ok(()),
        false => Err(fault(field, format!("must be finite (got {})", vector(v)))),
    }
}

/// `v` a unit vector (NaN fails: its length is compared with `<=`).
fn unit(field: &str, v: &Vector) -> Checked {
    let length = v.norm();
    match (length - 1.0).abs() <= UNIT_TOLERANCE {
        true => Ok(()),
        false => Err(fault(
            field,
            format!(
                "must be a unit vector, of length 1 within {} (got {}, of length {length:?})",
                number(UNIT_TOLERANCE),
                vector(v)
            ),
        )),
    }
}

/// A velocity a particle or group is driven at.
fn motion(field: &str, motion: &MotionSpec) -> Checked {
    match motion {
        MotionSpec::Driven(v) => bounded(&format!("{field}.Driven"), v, MAX_SPEED, "m/s"),
        MotionSpec::Free | MotionSpec::Fixed => Ok(()),
    }
}

/// The diameters of a generated packing.
fn check_diameters(d: &Diameters, field: &str) -> Checked {
    match *d {
        Diameters::Constant(d) => in_range(field, d, DIAMETER),
        Diameters::Uniform(min, max) => {
            in_range(&format!("{field}.min"), min, DIAMETER)?;
            in_range(&format!("{field}.max"), max, DIAMETER)?;
            match min <= max {
                true => Ok(()),
                false => Err(fault(field, format!("needs min <= max (got Uniform({min:?}, {max:?}))"))),
            }
        }
    }
}

/// A region's own constraints, reported against `field`.
fn check_region(region: &Region, field: &str) -> Checked {
    match region {
        Region::Ball { center, radius } => {
            finite(&format!("{field}.center"), center)?;
            match *radius > 0.0 && radius.is_finite() {
                true => Ok(()),
                false => Err(fault(format!("{field}.radius"), format!("must be positive and finite (got {radius:?})"))),
            }
        }
        Region::HalfSpace { point, normal } => {
            finite(&format!("{field}.point"), point)?;
            unit(&format!("{field}.normal"), normal)
        }
        Region::Box { min, max } => {
            finite(&format!("{field}.min"), min)?;
            finite(&format!("{field}.max"), max)?;
            match (0..3).all(|c| max[c] >= min[c]) {
                true => Ok(()),
                false => Err(fault(
                    field,
                    format!("the box needs max >= min along every axis (got min {}, max {})", vector(min), vector(max)),
                )),
            }
        }
    }
}

impl Scene {
    /// Checks every field; an error names the scene's [`source`](Self::source), the field,
    /// the bad value and the accepted range.
    pub fn validate(&self) -> Result<(), SceneError> {
        self.check_fields().map_err(|f| self.invalid(f.field, f.reason))
    }

    /// The index of a material, or why there is none.
    pub(crate) fn find_material(&self, name: &str) -> Result<usize, String> {
        self.materials
            .keys()
            .position(|k| k == name)
            .ok_or_else(|| format!("unknown material `{name}` (known: {})", self.material_names().join(", ")))
    }

    /// That `name`, given in `field`, is a material.
    fn known_material(&self, name: &str, field: &str) -> Checked {
        self.find_material(name).map(|_| ()).map_err(|reason| fault(field, reason))
    }

    /// Every check, in the order of the file's fields.
    fn check_fields(&self) -> Checked {
        self.check_materials()?;
        self.check_particles()?;
        self.check_walls()?;
        self.check_settings()?;
        if self.stages.is_empty() {
            return Err(fault("stages", "at least one stage is needed (got none)"));
        }
        self.check_stages()?;
        self.check_record()?;
        if let Some(interval) = self.output.vtk_interval {
            in_range("output.vtk_interval", interval, DURATION)?;
        }
        if let Some(interval) = self.output.checkpoint_interval {
            in_range("output.checkpoint_interval", interval, DURATION)?;
        }
        Ok(())
    }

    /// Every particle source, and their total count.
    fn check_particles(&self) -> Checked {
        if self.particles.is_empty() {
            return Err(fault("particles", "at least one particle source is needed (got none)"));
        }
        for (s, source) in self.particles.iter().enumerate() {
            self.check_source(source, &format!("particles[{s}]"))?;
        }
        match self.count_particles()? {
            0 => Err(fault("particles", "the sources give no particle (accepted: at least one)")),
            _ => Ok(()),
        }
    }

    /// Every wall: its shape, velocity and material.
    fn check_walls(&self) -> Checked {
        for (name, wall) in &self.walls {
            wall.shape.validate().map_err(|e| nested(format!("walls.{name}.shape"), e))?;
            bounded(&format!("walls.{name}.velocity"), &wall.velocity, MAX_SPEED, "m/s")?;
            self.known_material(&wall.material, &format!("walls.{name}.material"))?;
        }
        Ok(())
    }

    /// Gravity, the time step, the neighbour search and the domain.
    fn check_settings(&self) -> Checked {
        bounded("gravity", &self.gravity, MAX_GRAVITY, "m/s^2")?;
        match self.time_step {
            TimeStep::Fixed(dt) => in_range("time_step.Fixed", dt, TIME_STEP)?,
            TimeStep::Auto(f) => in_range("time_step.Auto", f, STEP_FRACTION)?,
        }
        in_range("dt_safety", self.dt_safety, STEP_FRACTION)?;
        if let Some(skin) = self.neighbor.skin {
            let range = Range::above(0.0, MAX_SKIN_DIAMETERS * self.largest_diameter(), "m");
            in_range("neighbor.skin", skin, range).map_err(|f| explain(f, "ten diameters of the largest particle"))?;
        }
        match &self.domain {
            Some(domain) => check_region(domain, "domain"),
            None => Ok(()),
        }
    }

    /// The record: its interval, and the walls and groups its probes name.
    fn check_record(&self) -> Checked {
        in_range("record.interval", self.record.interval, DURATION_OR_ZERO)?;
        for (k, probe) in self.record.probes.iter().enumerate() {
            let field = format!("record.probes[{k}]");
            match probe {
                Probe::WallForce(wall) if !self.walls.contains_key(wall) => {
                    return Err(fault(field, format!("unknown wall `{wall}`")));
                }
                Probe::GroupForce(group) | Probe::GroupDisplacement(group)
                    if !self.stages.iter().any(|s| matches!(s, Stage::Assign(a) if &a.group == group)) =>
                {
                    return Err(fault(field, format!("no stage assigns the group `{group}`")));
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The materials: density, contact and bond constants, and the constants all materials
    /// must share.
    fn check_materials(&self) -> Checked {
        let Some((first_name, first)) = self.materials.iter().next().map(|(name, m)| (name, &m.contact)) else {
            return Err(fault("materials", "at least one material is needed (got none)"));
        };
        for (name, m) in &self.materials {
            in_range(&format!("materials.{name}.density"), m.density, DENSITY)?;
            m.contact.validate().map_err(|e| nested(format!("materials.{name}.contact"), e))?;
            if let Some(bond) = &m.bond {
                bond.validate().map_err(|e| nested(format!("materials.{name}.bond"), e))?;
            }
            if m.bond_strength_file.is_some() && m.bond.is_none() {
                return Err(fault(
                    format!("materials.{name}.bond_strength_file"),
                    "needs the material's `bond` properties",
                ));
            }
            let shared = m.contact.stiffness == first.stiffness
                && std::mem::discriminant(&m.contact.normal_damping) == std::mem::discriminant(&first.normal_damping)
                && m.contact.normal_law == first.normal_law;
            if !shared {
                let kinds = |c: &ContactMaterial| {
                    let damping = match c.normal_damping {
                        NormalDamping::Restitution(_) => "Restitution",
                        NormalDamping::Coefficient(_) => "Coefficient",
                    };
                    format!("{:?}, {damping}, {:?}", c.stiffness, c.normal_law)
                };
                return Err(fault(
                    format!("materials.{name}.contact"),
                    format!(
                        "all materials must share the stiffness reading, the normal damping kind and the normal law \
                         (mixed pairs average the constants): got {}, where `{first_name}` has {}",
                        kinds(&m.contact),
                        kinds(first)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The diameter of the largest particle any source gives (m); 0 without particles.
    fn largest_diameter(&self) -> Real {
        let source = |s: &ParticleSource| match s {
            ParticleSource::Explicit(list) => 2.0 * list.iter().map(|p| p.radius).fold(0.0, Real::max),
            ParticleSource::Lattice(l) => 2.0 * l.radius,
            ParticleSource::RandomBox(b) => b.diameters.max(),
            ParticleSource::RandomCylinder(c) => c.diameters.max(),
            ParticleSource::RandomAxisymmetric(a) => a.diameters.max(),
        };
        self.particles.iter().map(source).fold(0.0, Real::max)
    }

    /// One particle source, its fields under `at` (`particles[2]`).
    fn check_source(&self, source: &ParticleSource, at: &str) -> Checked {
        let material = match source {
            ParticleSource::Explicit(list) => {
                for (k, p) in list.iter().enumerate() {
                    self.check_particle(p, &format!("{at}[{k}]"))?;
                }
                return Ok(());
            }
            ParticleSource::Lattice(l) => {
                check_lattice(l, at)?;
                &l.material
            }
            ParticleSource::RandomBox(b) => {
                check_box(b, at)?;
                &b.material
            }
            ParticleSource::RandomCylinder(c) => {
                check_cylinder(c, at)?;
                &c.material
            }
            ParticleSource::RandomAxisymmetric(a) => {
                check_axisymmetric(a, at)?;
                &a.material
            }
        };
        self.known_material(material, &format!("{at}.material"))
    }

    /// One particle given explicitly, its fields under `at` (`particles[0][3]`).
    fn check_particle(&self, p: &ParticleSpec, at: &str) -> Checked {
        coordinates(&format!("{at}.position"), &p.position)?;
        in_range(&format!("{at}.radius"), p.radius, RADIUS)?;
        bounded(&format!("{at}.velocity"), &p.velocity, MAX_SPEED, "m/s")?;
        bounded(&format!("{at}.spin"), &p.spin, MAX_SPIN, "rad/s")?;
        motion(&format!("{at}.motion"), &p.motion)?;
        self.known_material(&p.material, &format!("{at}.material"))
    }

    /// Checks the stage sequence: each stage's values, and that every group, wall and bond
    /// material it names exists at that point of the sequence.
    fn check_stages(&self) -> Checked {
        let mut walls: Vec<&str> = self.walls.keys().map(String::as_str).collect();
        let mut groups: Vec<(&str, bool)> = Vec::new();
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

/// Adds to a range refusal what the bound is.
fn explain(f: Fault, bound: &str) -> Fault {
    Fault { reason: format!("{}: at most {bound}", f.reason), ..f }
}

/// A lattice, its fields under `at`.
fn check_lattice(l: &LatticeSpec, at: &str) -> Checked {
    coordinates(&format!("{at}.origin"), &l.origin)?;
    in_range(&format!("{at}.spacing"), l.spacing, LENGTH)?;
    in_range(&format!("{at}.radius"), l.radius, RADIUS)?;
    let (nx, ny, nz) = l.counts;
    let step = |n: u32| n.saturating_sub(1) as Real;
    let steps = Vector::new(step(nx), step(ny), step(nz));
    let last = l.origin + steps * l.spacing;
    match last.iter().all(|c| c.abs() <= MAX_COORDINATE) {
        true => Ok(()),
        false => Err(fault(
            format!("{at}.counts"),
            format!(
                "the last sphere's centre, origin + (counts - 1) spacing, must be finite, every component within \
                 ±{} m (got {} for counts ({nx}, {ny}, {nz}))",
                number(MAX_COORDINATE),
                vector(&last)
            ),
        )),
    }
}

/// A random box, its fields under `at`.
fn check_box(b: &RandomBoxSpec, at: &str) -> Checked {
    check_diameters(&b.diameters, &format!("{at}.diameters"))?;
    coordinates(&format!("{at}.min"), &b.min)?;
    coordinates(&format!("{at}.max"), &b.max)?;
    match (0..3).all(|c| b.max[c] > b.min[c]) {
        true => Ok(()),
        false => Err(fault(
            format!("{at}.max"),
            format!("must exceed `min` along every axis (got min {}, max {})", vector(&b.min), vector(&b.max)),
        )),
    }
}

/// A random cylinder, its fields under `at`.
fn check_cylinder(c: &RandomCylinderSpec, at: &str) -> Checked {
    check_diameters(&c.diameters, &format!("{at}.diameters"))?;
    coordinates(&format!("{at}.base"), &c.base)?;
    in_range(&format!("{at}.radius"), c.radius, LENGTH)?;
    in_range(&format!("{at}.height"), c.height, LENGTH)?;
    coordinates(&format!("{at}.height"), &(c.base + Vector::new(c.radius, c.radius, c.height)))
        .map_err(|f| Fault { reason: format!("the cylinder's top corner {}", f.reason), ..f })
}

/// A random solid of revolution, its fields under `at`.
fn check_axisymmetric(a: &RandomAxisymmetricSpec, at: &str) -> Checked {
    check_diameters(&a.diameters, &format!("{at}.diameters"))?;
    coordinates(&format!("{at}.base"), &a.base)?;
    let field = format!("{at}.profile");
    if a.profile.len() < 2 {
        return Err(fault(field, format!("needs at least two (height, radius) points (got {})", a.profile.len())));
    }
    for (k, &(h, r)) in a.profile.iter().enumerate() {
        let height = Range::closed(-MAX_COORDINATE, MAX_COORDINATE, "m");
        in_range(&format!("{field}[{k}].height"), h, height)?;
        in_range(&format!("{field}[{k}].radius"), r, Range::above(0.0, MAX_COORDINATE, "m"))?;
        if k > 0 && h <= a.profile[k - 1].0 {
            return Err(fault(
                format!("{field}[{k}].height"),
                format!("heights must increase (got {:?} after {:?})", h, a.profile[k - 1].0),
            ));
        }
    }
    Ok(())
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
    let field = format!("{at}.group");
    match groups.iter().find(|(g, _)| *g == load.group) {
        None => return Err(fault(field, format!("no earlier stage assigns the group `{}`", load.group))),
        Some((_, false)) => {
            return Err(fault(
                field,
                format!("the group `{}` must be given a Driven motion before it is loaded", load.group),
            ));
        }
        Some((_, true)) => {}
    }
    let until = format!("{at}.until");
    match load.until {
        LoadEnd::Displacement(d) => in_range(&format!("{until}.Displacement"), d, LENGTH)?,
        LoadEnd::Time(t) => in_range(&format!("{until}.Time"), t, DURATION)?,
        LoadEnd::Failure { drop_fraction, confirm_displacement, confirm_time, max_displacement } => {
            let fraction = Range { lo: 0.0, hi: 1.0, open_lo: true, open_hi: true, unit: "" };
            in_range(&format!("{until}.drop_fraction"), drop_fraction, fraction)?;
            in_range(&format!("{until}.confirm_displacement"), confirm_displacement, LENGTH)?;
            in_range(&format!("{until}.confirm_time"), confirm_time, DURATION_OR_ZERO)?;
            in_range(&format!("{until}.max_displacement"), max_displacement, LENGTH)?;
        }
    }
    match load.section_diameter {
        Some(d) => in_range(&format!("{at}.section_diameter"), d, LENGTH),
        None => Ok(()),
    }
}
