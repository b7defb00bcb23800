//! The Compress stage: a sample loaded between two plane walls, its stress-strain curve and what
//! it gives: the peak (strength), Young's modulus and Poisson's ratio of the initial slope
//! (`grainbond_scene::CompressStage`, docs/model.md section 6, "Compression tests").

use super::runner::Runner;
use super::{Progress, mismatched};
use crate::error::RunError;
use crate::world::World;
use grainbond_geom::Wall;
use grainbond_geom::math::Real;
use grainbond_scene::{CompressEnd, CompressStage, StressMeasure};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Strain between two stored points of the curve: a thousand points over a percent.
const CURVE_RESOLUTION: Real = 1e-5;
/// The part of the initial branch, as fractions of the peak stress, whose slope gives Young's
/// modulus and Poisson's ratio: above the seating of the first contacts, below the damage
/// that bends the curve towards the peak. The branch ends where the stress first passes the
/// upper fraction, so a curve that rises again after a first failure keeps its initial slope.
const ELASTIC_WINDOW: (Real, Real) = (0.1, 0.5);

/// The stress-strain curve of a Compress stage and the state of its end condition.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct CompressionCurve {
    /// Axial strain, compression positive, one point per `CURVE_RESOLUTION`.
    pub strain: Vec<Real>,
    /// The stress at those strains (Pa): axial, less the confinement if any.
    pub stress: Vec<Real>,
    /// The lateral strain (compression positive), where the stage names a lateral group.
    pub lateral_strain: Vec<Real>,
    /// The mean confinement at those strains (Pa), where the stage names confining walls.
    pub confinement: Vec<Real>,
    /// The peak stress of any step (Pa) and the strain at it.
    pub peak: (Real, Real),
    /// The strain where the stress last stood above the failure fraction of the peak.
    last_above: Real,
}

/// What a Compress stage found, as summary.json gives it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompressionResult {
    /// The loading wall.
    pub wall: String,
    /// The peak stress (Pa): axial, or deviator `q = sigma_1 - sigma_3` under confinement, or
    /// the diametral test's tensile strength `2 F / (pi D t)`.
    pub peak_stress_pa: Real,
    /// The axial strain at the peak.
    pub strain_at_peak: Real,
    /// The mean confinement at the peak (Pa), under confining walls.
    pub confinement_pa: Option<Real>,
    /// Young's modulus (Pa): the least-squares slope of the stress against strain over the
    /// initial branch, from the first point above 10 % of the peak to the last before the stress
    /// first passes 50 % of it; `None` with fewer than two points there.
    pub youngs_modulus_pa: Option<Real>,
    /// Poisson's ratio: minus the slope of the lateral against the axial strain over the same
    /// points, with a lateral group.
    pub poisson_ratio: Option<Real>,
    /// The stress at the end of the stage (Pa).
    pub final_stress_pa: Real,
    /// The axial strain at the end of the stage.
    pub final_strain: Real,
    /// Whether the end condition `Failure` was met (false: stopped at its strain limit).
    pub failed: bool,
}

impl CompressionResult {
    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        let optional = |x: Option<Real>| x.is_none_or(Real::is_finite);
        [self.peak_stress_pa, self.strain_at_peak, self.final_stress_pa, self.final_strain]
            .iter()
            .all(|x| x.is_finite())
            && optional(self.confinement_pa)
            && optional(self.youngs_modulus_pa)
            && optional(self.poisson_ratio)
    }

    /// The result in words, for the stage report and the closing lines.
    pub fn outcome(&self) -> String {
        let modulus = self.youngs_modulus_pa.map_or(String::new(), |e| format!(", E {:.4e} Pa", e));
        let poisson = self.poisson_ratio.map_or(String::new(), |nu| format!(", nu {nu:.3}"));
        let confinement = self.confinement_pa.map_or(String::new(), |c| format!(" at confinement {c:.4e} Pa"));
        format!(
            "peak {:.4e} Pa at strain {:.3e}{confinement}{modulus}{poisson}{}",
            self.peak_stress_pa,
            self.strain_at_peak,
            if self.failed { "" } else { " (no failure)" }
        )
    }
}

/// The least-squares slope of `y` against `x`; `None` with fewer than two distinct `x`.
fn slope(points: impl Iterator<Item = (Real, Real)> + Clone) -> Option<Real> {
    let n = points.clone().count() as Real;
    let (mx, my) = points.clone().fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let (sxy, sxx) = points.fold((0.0, 0.0), |(a, b), (x, y)| (a + (x - mx) * (y - my), b + (x - mx) * (x - mx)));
    (n >= 2.0 && sxx > 0.0).then(|| sxy / sxx)
}

impl CompressionCurve {
    /// True when every number of the curve is finite (a checkpoint's is checked).
    pub fn is_finite(&self) -> bool {
        let columns = [&self.strain, &self.stress, &self.lateral_strain, &self.confinement];
        columns.iter().all(|c| c.iter().all(|x| x.is_finite()))
            && [self.peak.0, self.peak.1, self.last_above].iter().all(|x| x.is_finite())
    }

    /// Adds a step's point, storing it once the strain moved on by the resolution.
    fn push(&mut self, strain: Real, stress: Real, lateral: Option<Real>, confinement: Option<Real>, drop: Real) {
        if stress > self.peak.0 || self.strain.is_empty() {
            self.peak = (stress, strain);
        }
        if stress >= drop * self.peak.0 {
            self.last_above = strain;
        }
        if self.strain.last().is_none_or(|&last| strain - last >= CURVE_RESOLUTION) {
            self.strain.push(strain);
            self.stress.push(stress);
            self.lateral_strain.extend(lateral);
            self.confinement.extend(confinement);
        }
    }

    /// Whether the stage is over at `strain`; the failure flag with it.
    fn finished(&self, until: &CompressEnd, strain: Real) -> Option<bool> {
        match *until {
            CompressEnd::Strain(limit) => (strain >= limit).then_some(false),
            CompressEnd::Failure { confirm_strain, max_strain, .. } => {
                let failed = self.peak.0 > 0.0 && strain - self.last_above >= confirm_strain;
                (failed || strain >= max_strain).then_some(failed)
            }
        }
    }

    /// The result of the curve ending at `(strain, stress)`.
    fn result(&self, wall: &str, failed: bool, last: (Real, Real)) -> CompressionResult {
        let (peak, at_peak) = self.peak;
        let rising = self.strain.iter().take_while(|&&e| e <= at_peak).count();
        let initial = self.stress.iter().take_while(|&&s| s <= ELASTIC_WINDOW.1 * peak).count();
        let window: Vec<usize> = (0..initial).filter(|&k| self.stress[k] >= ELASTIC_WINDOW.0 * peak).collect();
        let youngs_modulus_pa = slope(window.iter().map(|&k| (self.strain[k], self.stress[k])));
        let poisson_ratio = (self.lateral_strain.len() == self.strain.len())
            .then(|| slope(window.iter().map(|&k| (self.strain[k], self.lateral_strain[k]))).map(|s| -s))
            .flatten();
        let k_peak = rising.saturating_sub(1);
        let confinement_pa = self.confinement.get(k_peak).copied();
        CompressionResult {
            wall: wall.to_string(),
            peak_stress_pa: peak,
            strain_at_peak: at_peak,
            confinement_pa,
            youngs_modulus_pa,
            poisson_ratio,
            final_stress_pa: last.1,
            final_strain: last.0,
            failed,
        }
    }
}

/// The stage's stress, confinement and lateral strain now.
fn measure(world: &World, stage: &CompressStage) -> Option<(Real, Option<Real>, Option<Real>)> {
    let w = world.walls.iter().position(|w| w.name == stage.wall)?;
    let force = world.wall_normal_force(w);
    let axial = match &stage.stress {
        StressMeasure::Area(area) => force / world.wall_area(area)?,
        StressMeasure::Diametral { diameter, thickness } => 2.0 * force / (PI * diameter * thickness),
    };
    let confinement = if stage.confinement.is_empty() {
        None
    } else {
        let sum: Option<Real> = stage.confinement.iter().map(|(wall, area)| world.wall_stress(wall, area)).sum();
        Some(sum? / stage.confinement.len() as Real)
    };
    let lateral = match &stage.lateral {
        None => None,
        Some(group) => {
            let Wall::Plane(plane) = &world.walls[w].shape else { return None };
            let strain = world.group_strain(world.group(group)?)?;
            let n = plane.normal;
            Some(0.5 * (strain.trace() - (n.transpose() * strain * n)[0]))
        }
    };
    Some((axial - confinement.unwrap_or(0.0), confinement, lateral))
}

impl Runner<'_> {
    /// Runs (or continues) a Compress stage.
    pub(super) fn compress(
        &mut self,
        world: &mut World,
        stage: &CompressStage,
        name: &str,
    ) -> Result<String, RunError> {
        let failed =
            |reason: String| RunError::Stage { file: self.scene.source().into(), stage: name.to_string(), reason };
        if matches!(self.state.progress, Progress::Start) {
            world.refer_wall_strain();
            self.state.progress = Progress::Compress(CompressionCurve::default());
        }
        let drop = match stage.until {
            CompressEnd::Failure { drop_fraction, .. } => drop_fraction,
            CompressEnd::Strain(_) => 0.0,
        };
        let failure = loop {
            let strain = world.wall_strain(&stage.wall, &stage.opposite).ok_or_else(|| {
                failed(format!("the walls `{}` and `{}` are not both in the run", stage.wall, stage.opposite))
            })?;
            let (stress, confinement, lateral) = measure(world, stage).ok_or_else(|| {
                failed("a wall or group it names is gone, or the lateral group spans no volume".to_string())
            })?;
            let Progress::Compress(curve) = &mut self.state.progress else {
                return Err(mismatched(self.scene, name));
            };
            curve.push(strain, stress, lateral, confinement, drop);
            if let Some(failure) = curve.finished(&stage.until, strain) {
                break (failure, (strain, stress));
            }
            self.step(world)?;
        };
        let Progress::Compress(curve) = std::mem::take(&mut self.state.progress) else {
            return Err(mismatched(self.scene, name));
        };
        let result = curve.result(&stage.wall, failure.0, failure.1);
        let note = result.outcome();
        self.state.compression_curves.push(curve);
        self.state.compressions.push(result);
        Ok(note)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear rise to a peak and a drop: the modulus is the rise's slope, Poisson's ratio that
    /// of the lateral strain given, and the failure is confirmed only past the confirming strain.
    #[test]
    fn a_curve_gives_its_modulus_peak_and_failure() {
        let (modulus, nu) = (2.0e9, 0.25);
        let until = CompressEnd::Failure { drop_fraction: 0.5, confirm_strain: 1e-3, max_strain: 0.1 };
        let mut curve = CompressionCurve::default();
        let mut ended = None;
        for k in 0..2000 {
            let strain = k as Real * 1e-5;
            let stress = if strain <= 5e-3 { modulus * strain } else { 0.0 };
            curve.push(strain, stress, Some(-nu * strain), None, 0.5);
            if let Some(failed) = curve.finished(&until, strain) {
                ended = Some((failed, strain, stress));
                break;
            }
        }
        let (failed, strain, stress) = ended.expect("the stage ends");
        assert!(failed);
        assert!((strain - 6.01e-3).abs() < 2e-5, "confirmed 1e-3 past the last point above half the peak: {strain}");
        let result = curve.result("top", failed, (strain, stress));
        assert!((result.peak_stress_pa - modulus * 5e-3).abs() < 1e-3);
        assert!((result.youngs_modulus_pa.unwrap() / modulus - 1.0).abs() < 1e-9);
        assert!((result.poisson_ratio.unwrap() - nu).abs() < 1e-9);
    }
}
