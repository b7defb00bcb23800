//! The force-displacement curve of a load stage and the sample strength it gives
//! (docs/model.md section 6): `F_M` = peak minus residual force, `sigma_M = F_M / (pi/4 D^2)`.

use grainbond_geom::math::Real;
use grainbond_scene::LoadEnd;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Displacement between two stored points of the curve (m): fine enough for a bond that
/// breaks after a micron, coarse enough for a millimetre of travel.
const CURVE_RESOLUTION: Real = 1e-8;

/// The force against displacement of a driven group, and the state of the end condition.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct LoadCurve {
    /// Stored displacements (m), one per `CURVE_RESOLUTION` of travel.
    pub displacement: Vec<Real>,
    /// The force along the drive direction at those displacements (N).
    pub force: Vec<Real>,
    /// Largest force of any step (N) and the displacement where it occurred (m).
    pub peak: (Real, Real),
    /// Force of the first step (N): what the grip carries before the sample is loaded, e.g.
    /// the weight of the grains hanging on it, which it carries again once the sample parted.
    #[serde(default)]
    baseline: Real,
    /// Displacement where the force last rose above the failure fraction of the peak (m).
    last_above: Real,
    /// Time into the stage when it did (s).
    #[serde(default)]
    last_above_time: Real,
    /// Displacement of the latest push, stored or not (m).
    travel: Real,
    /// Where the failure was confirmed and the parting began (m), when the stage parts the
    /// sample: from there the curve is recorded but its peak and failure stand.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    parting_from: Option<Real>,
}

/// The result of a load stage, as `summary.json` reports it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TractionResult {
    /// The driven group.
    pub group: String,
    /// How the group was moved, and why the result is quasi-static where it is (the pull's
    /// inertial number against the limit).
    #[serde(default)]
    pub method: String,
    /// Peak force along the drive direction (N).
    pub peak_force_n: Real,
    /// Displacement at the peak (m).
    pub displacement_at_peak_m: Real,
    /// Residual force (N): the weight the bonds hang on the group where the stage parted the
    /// sample; else the mean force since the force last stood above the failure fraction of
    /// the peak where the stage ended on failure, or over the last tenth of the travel.
    pub residual_force_n: Real,
    /// Sample strength `F_M = peak - residual` (N).
    pub strength_force_n: Real,
    /// `sigma_M = F_M / (pi/4 D^2)` (kPa), when the stage gives the section diameter.
    pub sigma_m_kpa: Option<Real>,
    /// Total travel of the stage (m).
    pub displacement_m: Real,
    /// Whether the end condition `Failure` was met (false: stopped at the travel limit before
    /// the failure was confirmed).
    pub failed: bool,
    /// The inertial number of a dynamic pull at its peak force (docs/model.md section 5, Mass
    /// scaling); none for a quasi-static one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertial_number: Option<Real>,
    /// At the stage's end, the weight of what the intact bonds hang on the group once no chain
    /// of them joins it to a held particle (N): the residual of a sample that has parted, but
    /// for contacts. None while bonds still join the grips (the residual then holds their load).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hanging_weight_n: Option<Real>,
}

impl TractionResult {
    /// True while every number of the result is finite (a result read from a file is checked).
    pub fn is_finite(&self) -> bool {
        let values = [self.peak_force_n, self.displacement_at_peak_m, self.residual_force_n, self.strength_force_n];
        let optional = self.sigma_m_kpa.iter().chain(&self.inertial_number).chain(&self.hanging_weight_n);
        values.iter().chain(&[self.displacement_m]).chain(optional).all(|x| x.is_finite())
    }
}

impl LoadCurve {
    /// True while every value of the curve is finite (a curve read from a file is checked).
    pub fn is_finite(&self) -> bool {
        let values = [self.peak.0, self.peak.1, self.baseline, self.last_above, self.last_above_time, self.travel];
        self.displacement.len() == self.force.len()
            && self
                .displacement
                .iter()
                .chain(&self.force)
                .chain(&values)
                .chain(&self.parting_from)
                .all(|x| x.is_finite())
    }

    /// Adds one step's force at one displacement, `time` into the stage.
    pub fn push(&mut self, displacement: Real, time: Real, force: Real, drop_fraction: Option<Real>) {
        if self.force.is_empty() {
            self.baseline = force;
        }
        self.travel = displacement;
        if self.parting_from.is_none() {
            if force > self.peak.0 || self.force.is_empty() {
                self.peak = (force, displacement);
            }
            let (rise, peak_rise) = (force - self.baseline, self.peak.0 - self.baseline);
            if drop_fraction.is_none_or(|f| rise >= f * peak_rise) {
                (self.last_above, self.last_above_time) = (displacement, time);
            }
        }
        let due = self.displacement.last().is_none_or(|&last| (displacement - last).abs() >= CURVE_RESOLUTION);
        if due {
            self.displacement.push(displacement);
            self.force.push(force);
        }
    }

    /// True once the stage's end condition holds at `displacement` and `time` into the stage
    /// (for a `Failure`, the failure confirmed or the travel at its limit; a parting comes after).
    pub fn finished(&self, until: &LoadEnd, displacement: Real, time: Real) -> bool {
        match *until {
            LoadEnd::Displacement(d) => displacement >= d,
            LoadEnd::Time(t) => time >= t,
            LoadEnd::Failure { max_displacement, .. } => {
                displacement >= max_displacement || self.failure_confirmed(until, displacement, time)
            }
        }
    }

    /// True once a `Failure` end's confirmation holds at `displacement` and `time` into the
    /// stage: the force's rise stayed below the failure fraction over the confirming travel and
    /// time.
    fn failure_confirmed(&self, until: &LoadEnd, displacement: Real, time: Real) -> bool {
        let LoadEnd::Failure { confirm_displacement, confirm_time, .. } = *until else { return false };
        self.peak.0 > self.baseline
            && displacement - self.last_above >= confirm_displacement
            && time - self.last_above_time >= confirm_time
    }

    /// The travel of the latest push (m).
    pub fn travel(&self) -> Real {
        self.travel
    }

    /// Freezes the peak and the failure where the parting begins, at the latest push.
    pub fn begin_parting(&mut self) {
        self.parting_from = Some(self.travel);
    }

    /// The travel at which the parting began (m), once it has.
    pub fn parting_from(&self) -> Option<Real> {
        self.parting_from
    }

    /// The stage's result, given the weight the bonds hang on the group where the stage parted
    /// the sample: that is the residual force then. Else the residual is the mean after the
    /// failure (over the travel since the force last stood above the failure fraction of the
    /// peak, up to the failure's confirmation) when the stage ended on failure, or the mean over
    /// the last tenth of the travel.
    pub fn result(
        &self,
        group: &str,
        section_diameter: Option<Real>,
        until: &LoadEnd,
        parted_weight: Option<Real>,
    ) -> TractionResult {
        // The stage's true travel, not the last stored point, which may lie short of it.
        let travel = self.travel;
        let failed = match *until {
            LoadEnd::Failure { max_displacement, .. } => self.parting_from.unwrap_or(travel) < max_displacement,
            _ => false,
        };
        let (from, to) =
            if failed { (self.last_above, self.parting_from.unwrap_or(travel)) } else { (0.9 * travel, travel) };
        let tail: Vec<Real> = self
            .displacement
            .iter()
            .zip(&self.force)
            .filter(|(d, _)| **d > from && **d <= to)
            .map(|(_, f)| *f)
            .collect();
        let mean = if tail.is_empty() { 0.0 } else { tail.iter().sum::<Real>() / tail.len() as Real };
        let residual = parted_weight.unwrap_or(mean);
        let strength = self.peak.0 - residual;
        TractionResult {
            group: group.to_string(),
            method: String::new(),
            peak_force_n: self.peak.0,
            displacement_at_peak_m: self.peak.1,
            residual_force_n: residual,
            strength_force_n: strength,
            sigma_m_kpa: section_diameter.map(|d| strength / (PI / 4.0 * d * d) / 1e3),
            displacement_m: travel,
            failed,
            inertial_number: None,
            hanging_weight_n: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_residual_and_failure_of_a_triangle_curve() {
        // A confirmation window much shorter than the travel before the drop: the residual
        // must come from after the drop only.
        let until = LoadEnd::Failure {
            drop_fraction: 0.2,
            confirm_displacement: 0.05e-6,
            confirm_time: 0.0,
            max_displacement: 1e-3,
            parting: None,
        };
        let result = triangle_pull(&until, 1e-2);
        assert!((result.peak_force_n - 10.0).abs() < 1e-6);
        assert!((result.displacement_at_peak_m - 1e-6).abs() < 2e-9);
        assert!((result.residual_force_n - 1.0).abs() < 1e-12);
        assert!(result.failed);
        assert!((result.displacement_m - 1.05e-6).abs() < 2e-8, "stops 0.05 um after the drop");
        let sigma = 9.0 / (PI / 4.0 * 0.03 * 0.03) / 1e3;
        assert!((result.sigma_m_kpa.unwrap() - sigma).abs() < 1e-9);
    }

    /// Pulls at `v` (m/s) on a curve that rises to 10 N at 1 um, drops to 1 N at once and
    /// stays there, until `until` holds.
    fn triangle_pull(until: &LoadEnd, v: Real) -> TractionResult {
        let mut curve = LoadCurve::default();
        let mut d = 0.0;
        while !curve.finished(until, d, d / v) {
            let f = if d <= 1e-6 { 10.0 * d / 1e-6 } else { 1.0 };
            curve.push(d, d / v, f, Some(0.2));
            d += 1e-9;
        }
        curve.result("top", Some(0.03), until, None)
    }

    #[test]
    fn a_parting_keeps_the_peak_and_takes_the_hanging_weight_as_the_residual() {
        let until = LoadEnd::Failure {
            drop_fraction: 0.2,
            confirm_displacement: 0.05e-6,
            confirm_time: 0.0,
            max_displacement: 1e-3,
            parting: Some(grainbond_scene::Parting { speed: 0.1, acceleration: 9.81, max_travel: 1e-3 }),
        };
        let mut curve = LoadCurve::default();
        let mut d = 0.0;
        while !curve.finished(&until, d, d / 1e-2) {
            let f = if d <= 1e-6 { 10.0 * d / 1e-6 } else { 1.0 };
            curve.push(d, d / 1e-2, f, Some(0.2));
            d += 1e-9;
        }
        curve.begin_parting();
        // The grip's jerk into the parting speed may pull harder than the peak: it is not the
        // sample's strength, and the failure stays where it was confirmed.
        for k in 0..100 {
            curve.push(d + k as Real * 1e-8, 0.0, if k == 10 { 30.0 } else { 0.8 }, Some(0.2));
        }
        let result = curve.result("top", Some(0.03), &until, Some(0.75));
        assert!((result.peak_force_n - 10.0).abs() < 1e-6 && result.failed);
        assert!((result.residual_force_n - 0.75).abs() < 1e-15);
        assert!((result.strength_force_n - 9.25).abs() < 1e-6);
        // Not parted: the mean over the failure's window, the parting's forces left out.
        let window = curve.result("top", Some(0.03), &until, None);
        assert!((window.residual_force_n - 1.0).abs() < 1e-12, "{}", window.residual_force_n);
    }

    #[test]
    fn the_confirmation_lasts_its_time_as_well_as_its_travel() {
        // At 1 cm/s, 0.1 ms of confirmation is 1 um of travel, twenty times the window's.
        let until = LoadEnd::Failure {
            drop_fraction: 0.2,
            confirm_displacement: 0.05e-6,
            confirm_time: 1e-4,
            max_displacement: 1e-3,
            parting: None,
        };
        let result = triangle_pull(&until, 1e-2);
        assert!(result.failed);
        assert!((result.displacement_m - 2e-6).abs() < 2e-8, "stops 1 um after the drop: {}", result.displacement_m);
        assert!((result.residual_force_n - 1.0).abs() < 1e-12);
    }

    #[test]
    fn failure_is_judged_above_the_load_at_rest() {
        // The grip carries 1 N at rest and again after the drop (the weight hanging on it):
        // 2.5 N is above a fifth of the 10 N peak, but its rise of 1.5 N is below a fifth of
        // the peak's rise of 9 N, so the sample has failed.
        let until = LoadEnd::Failure {
            drop_fraction: 0.2,
            confirm_displacement: 0.05e-6,
            confirm_time: 0.0,
            max_displacement: 1e-3,
            parting: None,
        };
        let mut curve = LoadCurve::default();
        let mut d = 0.0;
        while !curve.finished(&until, d, 0.0) {
            let f = if d <= 1e-6 { 1.0 + 9.0 * d / 1e-6 } else { 2.5 };
            curve.push(d, 0.0, f, Some(0.2));
            d += 1e-9;
        }
        let result = curve.result("top", None, &until, None);
        assert!(result.failed);
        assert!((result.residual_force_n - 2.5).abs() < 1e-12);
        assert!((result.strength_force_n - 7.5).abs() < 1e-6);
    }
}
