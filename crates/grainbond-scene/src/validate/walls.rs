//! The checks of wall control: wall motions, servos, placements, compression stages and the
//! wall probes, each against the walls that take part at that point of the sequence.

use super::values::{DURATION, GAP, LENGTH, MAX_SPEED, Range, bounded, in_range};
use super::{Checked, fault};
use crate::scene::{
    CompressEnd, CompressStage, PlaceWallStage, Scene, ServoTarget, StressMeasure, WallArea, WallMotion,
    WallMotionStage,
};
use grainbond_geom::Wall;

/// Stresses (Pa): up to a thousand times the strength of steel.
const STRESS: Range = Range::above(0.0, 1e12, "Pa");
/// Forces (N).
const FORCE: Range = Range::above(0.0, 1e12, "N");
/// Areas (m^2).
const AREA: Range = Range::above(0.0, 1e12, "m^2");
/// A strain: a sample can be crushed to nothing at most.
const STRAIN: Range = Range::above(0.0, 1.0, "");
/// A fraction of a peak.
const FRACTION: Range = Range { lo: 0.0, hi: 1.0, open_lo: true, open_hi: true, unit: "" };

impl Scene {
    /// That `wall`, named in `field`, takes part at this point (`walls`) and is a plane.
    pub(super) fn check_plane(&self, wall: &str, walls: &[&str], field: &str) -> Checked {
        if !walls.contains(&wall) {
            return Err(fault(field, format!("unknown or removed wall `{wall}`")));
        }
        match self.walls.get(wall).map(|w| &w.shape) {
            Some(Wall::Plane(_)) => Ok(()),
            _ => Err(fault(field, format!("the wall `{wall}` must be a Plane (a platen or a box face)"))),
        }
    }

    /// A wall area, its fields under `field`.
    pub(super) fn check_area(&self, area: &WallArea, walls: &[&str], field: &str) -> Checked {
        match area {
            WallArea::Fixed(a) => in_range(&format!("{field}.Fixed"), *a, AREA),
            WallArea::Disc(d) => in_range(&format!("{field}.Disc"), *d, LENGTH),
            WallArea::Between(names) => {
                names.iter().try_for_each(|name| self.check_plane(name, walls, &format!("{field}.Between")))
            }
        }
    }

    /// A WallMotion stage, its fields under `at`.
    pub(super) fn check_wall_motion(&self, stage: &WallMotionStage, at: &str, walls: &[&str]) -> Checked {
        let field = format!("{at}.wall");
        if !walls.contains(&stage.wall.as_str()) {
            return Err(fault(field, format!("unknown or removed wall `{}`", stage.wall)));
        }
        let motion = format!("{at}.motion");
        match &stage.motion {
            WallMotion::Velocity(v) => bounded(&format!("{motion}.Velocity"), v, MAX_SPEED, "m/s"),
            WallMotion::Ramp { displacement, duration } => {
                bounded(&format!("{motion}.Ramp.displacement"), displacement, LENGTH.hi, "m")?;
                in_range(&format!("{motion}.Ramp.duration"), *duration, DURATION)?;
                // The ramp's velocity is held to the bounds of a `Velocity`.
                bounded(
                    &format!("{motion}.Ramp (displacement / duration)"),
                    &(displacement / *duration),
                    MAX_SPEED,
                    "m/s",
                )
            }
            WallMotion::Servo(servo) => {
                self.check_plane(&stage.wall, walls, &field)?;
                let servo_field = format!("{motion}.Servo");
                match &servo.target {
                    ServoTarget::Force(f) => in_range(&format!("{servo_field}.target.Force"), *f, FORCE)?,
                    ServoTarget::Stress { stress, area } => {
                        in_range(&format!("{servo_field}.target.Stress.stress"), *stress, STRESS)?;
                        self.check_area(area, walls, &format!("{servo_field}.target.Stress.area"))?;
                    }
                }
                in_range(&format!("{servo_field}.max_speed"), servo.max_speed, Range::above(0.0, MAX_SPEED, "m/s"))?;
                in_range(&format!("{servo_field}.gain"), servo.gain, Range::above(0.0, 1.0, ""))
            }
        }
    }

    /// A PlaceWall stage, its fields under `at` (its selection is checked by the caller).
    pub(super) fn check_place_wall(&self, stage: &PlaceWallStage, at: &str, walls: &[&str]) -> Checked {
        self.check_plane(&stage.wall, walls, &format!("{at}.wall"))?;
        in_range(&format!("{at}.gap"), stage.gap, GAP)
    }

    /// A Compress stage, its fields under `at`, given the walls and groups at that point.
    pub(super) fn check_compress(
        &self,
        stage: &CompressStage,
        at: &str,
        walls: &[&str],
        groups: &[(&str, bool)],
    ) -> Checked {
        self.check_plane(&stage.wall, walls, &format!("{at}.wall"))?;
        self.check_plane(&stage.opposite, walls, &format!("{at}.opposite"))?;
        if stage.wall == stage.opposite {
            return Err(fault(format!("{at}.opposite"), format!("must differ from `wall` (both `{}`)", stage.wall)));
        }
        match &stage.stress {
            StressMeasure::Area(area) => self.check_area(area, walls, &format!("{at}.stress.Area"))?,
            StressMeasure::Diametral { diameter, thickness } => {
                in_range(&format!("{at}.stress.Diametral.diameter"), *diameter, LENGTH)?;
                in_range(&format!("{at}.stress.Diametral.thickness"), *thickness, LENGTH)?;
            }
        }
        for (k, (wall, area)) in stage.confinement.iter().enumerate() {
            self.check_plane(wall, walls, &format!("{at}.confinement[{k}]"))?;
            self.check_area(area, walls, &format!("{at}.confinement[{k}]"))?;
        }
        if let Some(group) = &stage.lateral
            && !groups.iter().any(|(g, _)| g == group)
        {
            return Err(fault(format!("{at}.lateral"), format!("no earlier stage assigns the group `{group}`")));
        }
        let until = format!("{at}.until");
        match stage.until {
            CompressEnd::Strain(e) => in_range(&format!("{until}.Strain"), e, STRAIN),
            CompressEnd::Failure { drop_fraction, confirm_strain, max_strain } => {
                in_range(&format!("{until}.drop_fraction"), drop_fraction, FRACTION)?;
                in_range(&format!("{until}.confirm_strain"), confirm_strain, STRAIN)?;
                in_range(&format!("{until}.max_strain"), max_strain, STRAIN)
            }
        }
    }
}
